// libFuzzer target: the scene parser (see fuzz_support.h).
#include "fuzz_support.h"
#include "scene/parser.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  prism::fuzz::expect_read_or_input_error(
      [&] { prism::parse_scene_string(std::string(prism::fuzz::as_text(data, size)), "/nonexistent/fuzz.pbrt"); });
  return 0;
}
