// libFuzzer target: the spectrum file readers, CGATS (.sp, .cmf) and CSV (see fuzz_support.h).
#include "fuzz_support.h"
#include "spectrum/spectrum_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = prism::fuzz::scratch_file(prism::fuzz::as_text(data, size), ".sp");
  prism::fuzz::expect_read_or_input_error([&] { prism::read_spectrum_file(path); });
  return 0;
}
