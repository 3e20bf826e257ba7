#include "util/compressed_file.h"

#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <fstream>
#include <limits>

#include "util/error.h"

namespace prism {
namespace {

std::string size_text(std::uint64_t bytes) {
  if (bytes >= (std::uint64_t(1) << 30) && bytes % (std::uint64_t(1) << 30) == 0) return fmt::format("{} GiB", bytes >> 30);
  if (bytes >= (std::uint64_t(1) << 20) && bytes % (std::uint64_t(1) << 20) == 0) return fmt::format("{} MiB", bytes >> 20);
  return fmt::format("{} bytes", bytes);
}

}  // namespace

bool is_gzip(std::string_view bytes) {
  return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f && static_cast<unsigned char>(bytes[1]) == 0x8b;
}

std::string gunzip(std::string_view bytes, const std::string& file, std::uint64_t max_bytes) {
  const FileLocation where{file};
  if (!is_gzip(bytes)) throw InputError(where, "not gzip data (no gzip header)");
  z_stream z{};
  if (inflateInit2(&z, 16 + MAX_WBITS) != Z_OK) throw InputError(where, "cannot start zlib's decompression");
  struct End {
    z_stream* z;
    ~End() { inflateEnd(z); }
  } end{&z};
  std::string out;
  char buffer[1 << 16];
  std::size_t consumed = 0;
  for (;;) {
    // zlib counts in 32-bit units: feed at most 1 GiB at a time.
    if (z.avail_in == 0 && consumed < bytes.size()) {
      const std::size_t n = std::min<std::size_t>(bytes.size() - consumed, std::size_t(1) << 30);
      z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data() + consumed));
      z.avail_in = uInt(n);
      consumed += n;
    }
    z.next_out = reinterpret_cast<Bytef*>(buffer);
    z.avail_out = sizeof buffer;
    const int status = inflate(&z, Z_NO_FLUSH);
    const std::size_t produced = sizeof buffer - z.avail_out;
    if (out.size() + produced > max_bytes)
      throw InputError(where, fmt::format("gzip data decompresses to more than {}", size_text(max_bytes)));
    out.append(buffer, produced);
    if (status == Z_STREAM_END) {
      // Another member may follow (gzip files can be concatenated).
      const std::size_t rest = z.avail_in + (bytes.size() - consumed);
      if (rest == 0) return out;
      const std::string_view next = bytes.substr(bytes.size() - rest);
      if (!is_gzip(next)) throw InputError(where, fmt::format("{} bytes after the end of the gzip data", rest));
      if (inflateReset(&z) != Z_OK) throw InputError(where, "cannot restart zlib's decompression");
      continue;
    }
    if (status == Z_OK) continue;
    if (status == Z_BUF_ERROR && z.avail_in == 0 && consumed == bytes.size())
      throw InputError(where, "truncated gzip data (the file ends inside the compressed stream)");
    if (status == Z_BUF_ERROR) continue;  // no progress possible with this output space: go on
    throw InputError(where, fmt::format("corrupt gzip data ({})", z.msg ? z.msg : "zlib error " + std::to_string(status)));
  }
}

std::optional<std::string> read_maybe_compressed_file(const std::filesystem::path& path, std::uint64_t max_bytes) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  if (ec || !in) return std::nullopt;
  std::string bytes(std::size_t(size), '\0');
  if (!in.read(bytes.data(), std::streamsize(size))) return std::nullopt;
  const bool named_gz = path.extension() == ".gz";
  if (named_gz || is_gzip(bytes)) return gunzip(bytes, path.string(), max_bytes);
  return bytes;
}

}  // namespace prism
