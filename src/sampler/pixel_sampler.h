#pragma once
// The random numbers of camera paths: for each pixel, sample index and dimension (the d-th number
// a path asks for), a value in [0, 1), by one of pbrt-v4's sampler types:
//  - independent: uniform random numbers (a PCG32 stream per pixel and sample);
//  - stratified: each dimension's samples jittered in spp strata (2D requests in an x × y grid),
//    the strata visited in a per-pixel, per-dimension random order;
//  - sobol: the first two dimensions of Sobol's (0, 2)-sequence for every pair of dimensions,
//    Owen-scrambled with a seed per pixel and dimension, the sample order permuted per dimension
//    ("padded" Sobol points, as pbrt-v4's PaddedSobolSampler): stratified at every power-of-two
//    sample count. The permutation matters: without it every dimension would be a scramble of the
//    same van der Corput points, and two dimensions would pair their strata one to one.
// Every value depends only on (seed, pixel, sample index, dimension): never on threads.
#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>

#include "util/random.h"

namespace prism {

enum class SamplerType { independent, stratified, sobol };

// Owen scrambling of a 32-bit binary fraction by a hash of the reversed bits (Burley 2020,
// "Practical Hash-based Owen Scrambling", JCGT 9(4), after Laine and Karras 2011): each bit is
// flipped by a function of the bits above it, a nested uniform scramble.
std::uint32_t owen_scramble(std::uint32_t v, std::uint32_t seed);
// Sample i of Sobol's sequence in dimension 0 (van der Corput) or 1, as a 32-bit fraction.
std::uint32_t sobol_sample(std::uint32_t i, int dimension);
// Element i of a pseudo-random permutation of [0, n) chosen by seed (a bijection on the next
// power of two, walked until it lands below n).
std::uint32_t permutation_element(std::uint32_t i, std::uint32_t n, std::uint64_t seed);

// What the scene's Sampler says (scene builder: build_sampler).
struct SamplerSettings {
  SamplerType type = SamplerType::sobol;
  std::uint64_t seed = 0;          // the Sampler's "seed", mixed with the integrator's
  int strata_x = 4, strata_y = 4;  // stratified: strata per pixel (x × y is its sample count)
  bool jitter = true;              // stratified: jitter inside strata (else their centres)
};

class PixelSampler {
 public:
  using Settings = SamplerSettings;
  // samples_per_pixel: how many samples each pixel gets (the Sobol points are permuted within
  // blocks of the next power of two).
  PixelSampler(const Settings& settings, std::uint64_t integrator_seed, int samples_per_pixel)
      : settings_(settings), rng_(0), block_(std::bit_ceil(std::uint32_t(std::max(samples_per_pixel, 1)))) {
    settings_.seed = hash_indices(settings.seed, integrator_seed);
  }

  // Begins sample `index` of pixel (x, y): the next request is dimension 0.
  void start(int x, int y, std::uint64_t index);
  float uniform();
  std::array<float, 2> uniform2();

 private:
  std::uint64_t dimension_hash() const { return hash_indices(pixel_, std::uint64_t(dimension_), settings_.seed); }
  // The Sobol point index that sample index_ uses in the dimension with hash h.
  std::uint32_t sobol_index(std::uint64_t h) const {
    const std::uint64_t base = index_ - index_ % block_;
    return std::uint32_t(base + permutation_element(std::uint32_t(index_ % block_), block_, h >> 17));
  }
  Settings settings_;
  Rng rng_;  // independent sampling, and the stratified sampler's jitter
  std::uint32_t block_;
  std::uint64_t pixel_ = 0, index_ = 0;
  int dimension_ = 0;
};

}  // namespace prism
