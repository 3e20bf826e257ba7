#pragma once
// Perlin's improved gradient noise (K. Perlin, "Improving Noise", SIGGRAPH 2002) and the
// fractal sums built on it (Perlin 1985; pbrt-v4 Sec. 10.6): the basis of the "fbm", "wrinkled",
// "windy", "marble" and "dots" textures. Noise is zero at integer lattice points and lies in
// about [−1, 1].
#include "geometry/vector.h"

namespace prism {

float perlin_noise(float x, float y, float z = 0.5f);
inline float perlin_noise(const Point3& p) { return perlin_noise(p.x, p.y, p.z); }

// Σᵢ ωⁱ · noise(λⁱ p), i < octaves, λ = 1.99 (pbrt-v4's lacunarity; not 2, to keep octaves'
// lattices apart). pbrt-v4 drops octaves finer than the ray's footprint; prism point-samples
// textures, so every octave is summed.
float fractional_brownian_motion(const Point3& p, float omega, int octaves);
// As above with |noise|, plus the 0.2·ω^octaves pbrt-v4 adds for the octaves it leaves out.
float turbulence(const Point3& p, float omega, int octaves);

}  // namespace prism
