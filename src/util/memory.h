#pragma once
// Refusing work that cannot fit: a size is checked against the machine's physical memory before
// anything is allocated, so that a huge resolution or photon count is a clear error, not an
// out-of-memory kill halfway through.
#include <cstdint>
#include <string>

namespace prism {

std::uint64_t physical_memory_bytes();
// Throws InputError "WHAT needs N GiB of memory; this machine has M GiB" when bytes exceed the
// physical memory.
void check_fits_in_memory(std::uint64_t bytes, const std::string& what);
// a·b, or UINT64_MAX when that overflows (so that the check above fails cleanly).
constexpr std::uint64_t saturating_product(std::uint64_t a, std::uint64_t b) {
  return a != 0 && b > UINT64_MAX / a ? UINT64_MAX : a * b;
}

}  // namespace prism
