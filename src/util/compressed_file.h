#pragma once
// Reading input files that may be gzip-compressed (pbrt-v4 reads ".pbrt.gz" scenes and
// ".ply.gz" meshes), through zlib. Decompression is bounded: a file that inflates beyond the
// limit (a gzip bomb) is an error before the memory is taken, as is corrupt or truncated data.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace prism {

// Whether bytes begin with the gzip magic number (RFC 1952: 1f 8b).
bool is_gzip(std::string_view bytes);

// The decompressed contents of gzip data (one or more members, RFC 1952). Throws InputError
// naming `file`: "decompresses to more than N GiB" when the output would exceed max_bytes, or
// what zlib found wrong (corrupt, truncated).
std::string gunzip(std::string_view bytes, const std::string& file, std::uint64_t max_bytes);

// A file's contents, decompressed when its name ends in ".gz" or it starts with the gzip magic.
// nullopt when it cannot be opened; InputError (naming the file) for bad gzip data or a file
// named .gz that is not gzip.
std::optional<std::string> read_maybe_compressed_file(const std::filesystem::path& path, std::uint64_t max_bytes);

// Default bound on a decompressed input file.
inline constexpr std::uint64_t kMaxDecompressedBytes = std::uint64_t(4) << 30;

}  // namespace prism
