// libFuzzer target: gzip decompression (see fuzz_support.h), bounded at 1 MiB of output so that
// the fuzzer also drives the "decompresses to more than" path without exhausting memory.
#include "fuzz_support.h"
#include "util/compressed_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  prism::fuzz::expect_read_or_input_error(
      [&] { prism::gunzip(prism::fuzz::as_text(data, size), "fuzz.gz", std::uint64_t(1) << 20); });
  return 0;
}
