// The film refuses what would spoil it or cannot fit, and atomic writes clean up after killed ones.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <limits>

#include "film/film.h"
#include "film/image_io.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "../spectrum/test_support.h"

namespace prism {
namespace {

// One NaN or infinite sample would make the pixel's sum NaN for good: it counts as a zero sample.
TEST(Film, NonFiniteSamplesCountAsZeroAndAreCounted) {
  Film film(2, 1, SpectralBuckets{4, 400.0f, 800.0f});
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  film.add_xyz(0, 0, {1.0f, 2.0f, 3.0f});
  film.add_xyz(0, 0, {nan, 0.0f, 0.0f});
  film.add_xyz(0, 0, {0.0f, inf, 0.0f});
  film.add_spectral(0, 0, 1, nan);
  film.add_spectral(0, 0, 1, 4.0f);
  EXPECT_FLOAT_EQ(film.mean(0, 0).x, 1.0f / 3.0f);
  EXPECT_FLOAT_EQ(film.mean(0, 0).y, 2.0f / 3.0f);
  EXPECT_EQ(film.nonfinite_samples(), 3u);
  EXPECT_TRUE(std::isfinite(film.to_spectral_image().channels[1][0]));
  EXPECT_FALSE(film.empty());
  EXPECT_TRUE(Film(3, 3).empty());
}

// A size is checked before anything is allocated: no 65536² image is built to validate 65536².
TEST(Film, SizesAreCheckedBeforeAllocating) {
  EXPECT_THROW(Film(0, 4), InputError);
  EXPECT_THROW(Film(65537, 4), InputError);
  try {
    Film(65536, 65536, SpectralBuckets{1000, 360.0f, 830.0f});  // 17 TB
    FAIL() << "a 65536² film with 1000 buckets accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("GiB of memory"), std::string::npos) << e.what();
  }
}

// A killed write leaves a temporary named so that a reader can tell (".NAME.XXXXXXXX.tmp"); the
// next write of the same file removes those older than ten minutes, and keeps the others.
TEST(AtomicFile, StaleTemporariesAreRemoved) {
  const prism::testing::TemporaryFile scratch("unused", "");
  const auto target = scratch.folder() / "image.png";
  const auto stale = scratch.folder() / ".image.png.0badf00d.tmp", fresh = scratch.folder() / ".image.png.12345678.tmp";
  std::ofstream(stale) << "killed";
  std::ofstream(fresh) << "being written";
  std::filesystem::last_write_time(stale, std::filesystem::file_time_type::clock::now() - std::chrono::hours(1));
  write_text_atomically(target, "done");
  EXPECT_FALSE(std::filesystem::exists(stale));
  EXPECT_TRUE(std::filesystem::exists(fresh));
  std::ifstream in(target);
  std::string text;
  in >> text;
  EXPECT_EQ(text, "done");
}

}  // namespace
}  // namespace prism
