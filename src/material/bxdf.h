#pragma once
// What every BxDF shares: the transport mode, the sample record and the interface each BxDF
// implements (a BxDF is a material's scattering at one hit, at a path's wavelengths W, in the
// local shading frame, n = +z; see material.h for the Bsdf that wraps it).
//
// The sampling contract, stated once:
//  - Directions wo and wi are in the local shading frame and both point away from the surface.
//  - sample() returns f and pdf such that f·|cos θi| / pdf is the path-throughput weight.
//    For a specular lobe, f is the delta's weight divided by |cos θi| and pdf is the
//    probability of having chosen that lobe (so f·|cos θi|/pdf is again the weight).
//  - nullopt means failure: the path is absorbed or there is no valid direction.
//  - f() and pdf() describe the non-delta part only, so both are zero for specular-only BxDFs.
//  - specular_f_cos(wo, wi) is f·|cos θi| of the delta lobe that takes wo to wi (zero for
//    non-delta BxDFs): with the lobe's probability it re-weights a specular sample taken earlier,
//    at other wavelengths (eye chains, evaluated at photon wavelengths).
//
// Each BxDF provides: flags(), direction_independent() (f is the same for every
// (wo, wi) on one side: the photon kernel reuses it across visible points), f(), pdf(),
// sample(), specular_f_cos().
#include <array>
#include <cmath>
#include <optional>

#include "geometry/vector.h"
#include "spectrum/sampled_spectrum.h"
#include "spectrum/spectrum.h"

namespace prism {

// Which quantity a path carries: radiance (camera paths) or importance (light and photon
// paths). The BSDF of refraction is not symmetric: radiance is scaled by 1/η² on crossing an
// interface (pbrt-v4 Sec. 9.5.2), importance is not.
enum class TransportMode { radiance, importance };

// The kind of a BxDF's lobes: diffuse, glossy (non-delta, not diffuse), or specular (delta only).
enum class BxdfFlags { diffuse, glossy, specular };

template <typename W>
struct BsdfSample {
  Vector3 wi;
  SpectrumOf<W> f;
  float pdf = 0.0f;
  bool specular = false;
  // A refraction's relative index η_t/η_i at the hero wavelength (1 for anything else): the
  // eye path's Russian roulette undoes the 1/η² that radiance gains through an interface.
  float eta = 1.0f;
};

namespace bxdf {
inline constexpr float kInvPi = 0.318309886183790671538f;
inline float abs_cos_theta(const Vector3& w) { return std::abs(w.z); }
inline bool same_hemisphere(const Vector3& a, const Vector3& b) { return a.z * b.z > 0.0f; }
}  // namespace bxdf

}  // namespace prism
