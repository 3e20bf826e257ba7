// Inputs the fuzzers of tests/fuzz/ found a failure with, one folder per reader: each must now be
// read or rejected with InputError (under the sanitizer build, without a report).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "scene/obj.h"
#include "scene/parser.h"
#include "scene/ply.h"
#include "spectrum/spectrum_io.h"
#include "util/error.h"

namespace prism {
namespace {

const std::filesystem::path kRegressions = PRISM_TEST_DATA_DIR "/../fuzz/regressions";

template <typename Read>
int read_each(const std::string& reader, Read&& read) {
  int count = 0;
  if (!std::filesystem::exists(kRegressions / reader)) return 0;
  for (const auto& entry : std::filesystem::directory_iterator(kRegressions / reader)) {
    ++count;
    try {
      read(entry.path());
    } catch (const InputError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << entry.path() << ": " << e.what();
    }
  }
  return count;
}

std::string bytes_of(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(FuzzRegressions, EveryInputIsReadOrRejected) {
  int count = read_each("obj", [](const auto& p) { read_obj(p); });
  count += read_each("ply", [](const auto& p) { read_ply_bytes(bytes_of(p), p.string()); });
  count += read_each("spectrum", [](const auto& p) { read_spectrum_file(p); });
  count += read_each("parser", [](const auto& p) { parse_scene_string(bytes_of(p), "/nonexistent/fuzz.pbrt"); });
  EXPECT_GE(count, 1);
}

}  // namespace
}  // namespace prism
