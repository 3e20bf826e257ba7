// libFuzzer target: the PLY reader, ASCII and binary (see fuzz_support.h).
#include "fuzz_support.h"
#include "scene/ply.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  prism::fuzz::expect_read_or_input_error([&] { prism::read_ply_bytes(prism::fuzz::as_text(data, size), "fuzz.ply"); });
  return 0;
}
