// libFuzzer entry point for the scene parser: any input must either parse or throw InputError.
// Any other exception, a crash or a sanitizer report is a finding.
//   clang++ -std=c++20 -g -O1 -fsanitize=fuzzer,address -Isrc tests/fuzz/parser_fuzzer.cpp <sources> -lfmt
//   ./parser_fuzzer -max_total_time=300 corpus/
// Crashing inputs go to tests/scene/data/fuzz_regressions/ (parsed by parser_test.cpp).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "scene/parser.h"
#include "util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    prism::parse_scene_string(std::string_view(reinterpret_cast<const char*>(data), size), "/nonexistent/fuzz.pbrt");
  } catch (const prism::InputError&) {
  }
  return 0;
}
