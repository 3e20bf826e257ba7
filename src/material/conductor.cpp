#include "material/conductor.h"

#include <cmath>

#include "material/fresnel.h"
#include "spectrum/transports.h"

namespace prism {
namespace {

using bxdf::abs_cos_theta;
using bxdf::same_hemisphere;

// Both sides of the surface behave alike: a direction pair below the surface is mirrored to the
// upper hemisphere (z → −z, which maps the distribution onto itself), evaluated there, and a
// sampled wi mirrored back.
Vector3 flip_z(const Vector3& w, bool flip) { return flip ? Vector3{w.x, w.y, -w.z} : w; }

// Walter et al. 2007, the reflection term of their BSDF: f = D(wm) F(wo·wm) G(wo, wi) / (4 cos θo cos θi)
// with wm the half vector, here with the conductor's exact per-wavelength F. wo, wi in the upper
// hemisphere, wm = normalize(wo + wi).
template <typename W>
SpectrumOf<W> torrance_sparrow_f(const ConductorBxdf<W>& c, const TrowbridgeReitz& distribution, const Vector3& wo,
                                 const Vector3& wi, const Vector3& wm) {
  const float cos_o = wo.z, cos_i = wi.z;
  const float dg = distribution.ndf(wm) * distribution.g(wo, wi) / (4.0f * cos_o * cos_i);
  SpectrumOf<W> f(0.0f);
  if (!(dg > 0.0f)) return f;
  const float cos_h = std::abs(dot(wo, wm));
  for (int i = 0; i < W::size; ++i) f[i] = fresnel_conductor(cos_h, {c.eta[i], c.k[i]}) * dg;
  return f;
}

// The half vector of an upper-hemisphere pair, or nullopt if it is degenerate.
std::optional<Vector3> half_vector(const Vector3& wo, const Vector3& wi) {
  const Vector3 h = wo + wi;
  const float len2 = length_squared(h);
  if (!(len2 > 0.0f)) return std::nullopt;
  return h / std::sqrt(len2);
}

// The Jacobian of reflection about the half vector is dωm/dωi = 1/(4|wo·wm|) (Walter et al.
// 2007), so pdf(wi) = D_wo(wm) / (4 |wo·wm|). Directions sample() would reflect below the
// surface are failures, so pdf() integrates to less than one over wi.
float conductor_pdf(const TrowbridgeReitz& distribution, const Vector3& wo, const Vector3& wm) {
  const float cos_h = std::abs(dot(wo, wm));
  if (!(cos_h > 0.0f)) return 0.0f;
  return distribution.visible_ndf(wo, wm) / (4.0f * cos_h);
}

}  // namespace

template <typename W>
SpectrumOf<W> ConductorBxdf<W>::f(const Vector3& wo, const Vector3& wi, TransportMode) const {
  if (!rough || !same_hemisphere(wo, wi)) return SpectrumOf<W>(0.0f);
  const bool flip = wo.z < 0.0f;
  const Vector3 o = flip_z(wo, flip), i = flip_z(wi, flip);
  const auto wm = half_vector(o, i);
  if (!wm) return SpectrumOf<W>(0.0f);
  return torrance_sparrow_f(*this, TrowbridgeReitz(alpha_x, alpha_y), o, i, *wm);
}

template <typename W>
float ConductorBxdf<W>::pdf(const Vector3& wo, const Vector3& wi) const {
  if (!rough || !same_hemisphere(wo, wi)) return 0.0f;
  const bool flip = wo.z < 0.0f;
  const Vector3 o = flip_z(wo, flip), i = flip_z(wi, flip);
  const auto wm = half_vector(o, i);
  if (!wm) return 0.0f;
  return conductor_pdf(TrowbridgeReitz(alpha_x, alpha_y), o, *wm);
}

// Smooth: the mirror, f·|cos|/pdf = F. Rough: a visible normal is drawn and wo reflected about
// it; f·cos θi/pdf = F·G/G1(wo) (Heitz 2018). f and pdf are computed from the half vector of
// (wo, wi), exactly as f() and pdf() compute them, so that MIS sees the same numbers either way.
template <typename W>
std::optional<BsdfSample<W>> ConductorBxdf<W>::sample(const Vector3& wo, float, std::array<float, 2> u, W&,
                                                      TransportMode mode) const {
  if (wo.z == 0.0f) return std::nullopt;
  if (!rough) {
    const Vector3 wi{-wo.x, -wo.y, wo.z};  // mirror about n = +z
    return BsdfSample<W>{wi, specular_f_cos(wo, wi, mode) / abs_cos_theta(wi), 1.0f, true};
  }
  const bool flip = wo.z < 0.0f;
  const Vector3 o = flip_z(wo, flip);
  const TrowbridgeReitz distribution(alpha_x, alpha_y);
  const Vector3 wm_sampled = distribution.sample_visible_normal(o, u);
  const Vector3 i = reflect(o, wm_sampled);
  if (!(i.z > 0.0f)) return std::nullopt;  // reflected below the surface: the path is absorbed
  const auto wm = half_vector(o, i);
  if (!wm) return std::nullopt;
  const float pdf = conductor_pdf(distribution, o, *wm);
  if (!(pdf > 0.0f) || !std::isfinite(pdf)) return std::nullopt;
  return BsdfSample<W>{flip_z(i, flip), torrance_sparrow_f(*this, distribution, o, i, *wm), pdf, false};
}

template <typename W>
SpectrumOf<W> ConductorBxdf<W>::specular_f_cos(const Vector3& wo, const Vector3&, TransportMode) const {
  SpectrumOf<W> F(0.0f);
  if (rough) return F;
  const float cos_theta = abs_cos_theta(wo);
  for (int i = 0; i < W::size; ++i) F[i] = fresnel_conductor(cos_theta, {eta[i], k[i]});
  return F;
}

#define PRISM_CONDUCTOR(W) template struct ConductorBxdf<W>;
PRISM_FOR_EACH_TRANSPORT(PRISM_CONDUCTOR)

}  // namespace prism
