#pragma once
// Deterministic random numbers: a PCG32 generator (O'Neill 2014) whose stream is chosen by
// hashing (seed, pass, index), so that results never depend on which thread did the work.
#include <cstdint>

namespace prism {

// SplitMix64's finaliser (Steele et al. 2014): a bijective 64-bit mix.
constexpr std::uint64_t mix_bits(std::uint64_t v) {
  v ^= v >> 30;
  v *= 0xbf58476d1ce4e5b9ULL;
  v ^= v >> 27;
  v *= 0x94d049bb133111ebULL;
  v ^= v >> 31;
  return v;
}

constexpr std::uint64_t hash_indices(std::uint64_t a, std::uint64_t b = 0, std::uint64_t c = 0) {
  return mix_bits(a ^ mix_bits((b + 0x9e3779b97f4a7c15ULL) ^ mix_bits(c + 0x632be59bd9b4e019ULL)));
}

class Rng {
 public:
  explicit Rng(std::uint64_t stream, std::uint64_t seed = 0x853c49e6748fea9bULL) {
    state_ = 0u;
    increment_ = (stream << 1u) | 1u;
    next_u32();
    state_ += seed;
    next_u32();
  }
  std::uint32_t next_u32() {
    const std::uint64_t old = state_;
    state_ = old * 0x5851f42d4c957f2dULL + increment_;
    const auto xorshifted = std::uint32_t(((old >> 18u) ^ old) >> 27u);
    const auto rot = std::uint32_t(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((~rot + 1u) & 31u));
  }
  // Uniform in [0, 1).
  float uniform() { return float(next_u32() >> 8) * 0x1p-24f; }

 private:
  std::uint64_t state_, increment_;
};

}  // namespace prism
