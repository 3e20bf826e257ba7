// Checkpoint files: what is written is read back as it was, and every truncation or flipped byte
// is refused with an InputError naming the file — never read as a state, never a crash.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "../spectrum/test_support.h"
#include "integrator/checkpoint.h"
#include "util/error.h"

namespace prism {
namespace {

Checkpoint example() {
  Checkpoint c;
  c.header.scene_hash = 0x0123456789abcdefull;
  c.header.settings_hash = 42;
  c.header.integrator = "sppm";
  c.header.pass_kind = PassKind::sequential;
  c.header.pass_begin = 0, c.header.pass_end = 3, c.header.passes_planned = 8;
  c.state.save("sppm.initial_radius", 0.25f);
  c.state.save("film.pixels", std::vector<double>{1.0, 2.0, 3.0, 4.0});
  return c;
}

TEST(CheckpointFile, RoundTrips) {
  const prism::testing::TemporaryFile file("a.ckpt", encode_checkpoint(example()));
  const Checkpoint c = read_checkpoint(file.path());
  EXPECT_EQ(c.header.prism_version, prism_version());
  EXPECT_EQ(c.header.scene_hash, example().header.scene_hash);
  EXPECT_EQ(c.header.settings_hash, 42u);
  EXPECT_EQ(c.header.integrator, "sppm");
  EXPECT_EQ(c.header.pass_kind, PassKind::sequential);
  EXPECT_EQ(c.header.pass_end, 3);
  EXPECT_EQ(c.header.passes_planned, 8);
  EXPECT_EQ(c.state.sections(), example().state.sections());
  float r = 0.0f;
  c.state.restore("sppm.initial_radius", r);
  EXPECT_EQ(r, 0.25f);
  std::vector<double> wrong_size(3);
  EXPECT_THROW(c.state.restore("film.pixels", wrong_size), InputError);
  EXPECT_THROW(c.state.restore("film.missing", r), InputError);
}

TEST(CheckpointFile, EveryTruncationAndFlippedByteIsRefused) {
  const std::string bytes = encode_checkpoint(example());
  const prism::testing::TemporaryFile file("b.ckpt", "");
  const auto refused = [&](const std::string& contents) {
    std::ofstream(file.path(), std::ios::binary | std::ios::trunc) << contents;
    try {
      read_checkpoint(file.path());
    } catch (const InputError& e) {
      return std::string(e.what()).rfind(file.path().string() + ": ", 0) == 0;
    }
    return false;
  };
  for (std::size_t n = 0; n < bytes.size(); ++n) EXPECT_TRUE(refused(bytes.substr(0, n))) << n << " bytes";
  EXPECT_TRUE(refused(bytes + "x"));
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::string flipped = bytes;
    flipped[i] = char(flipped[i] ^ 0x01);
    EXPECT_TRUE(refused(flipped)) << "byte " << i;
  }
  EXPECT_FALSE(refused(bytes));  // (the unchanged file is read)
}

}  // namespace
}  // namespace prism
