// libFuzzer target: the OBJ reader (tinyobjloader and prism's indexing; see fuzz_support.h).
#include "fuzz_support.h"
#include "scene/obj.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = prism::fuzz::scratch_file(prism::fuzz::as_text(data, size), ".obj");
  prism::fuzz::expect_read_or_input_error([&] { prism::read_obj(path); });
  return 0;
}
