// libFuzzer entry point for the scene parser (and, for inputs starting with "ply", the PLY
// reader): any input must either parse or throw InputError. Any other exception, a crash or a
// sanitizer report is a finding.
//   clang++ -std=c++20 -g -O1 -fsanitize=fuzzer,address -Isrc tests/fuzz/parser_fuzzer.cpp <sources> -lfmt
//   ./parser_fuzzer -max_total_time=300 corpus/
// Crashing inputs go to tests/scene/data/fuzz_regressions/ (parsed by parser_test.cpp).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "scene/parser.h"
#include "scene/ply.h"
#include "util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    if (text.substr(0, 3) == "ply")
      prism::read_ply_bytes(text, "fuzz.ply");
    else
      prism::parse_scene_string(text, "/nonexistent/fuzz.pbrt");
  } catch (const prism::InputError&) {
  }
  return 0;
}
