#include "material/material.h"

#include "geometry/sampling.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

#include "material/fresnel.h"

namespace prism {
namespace {

constexpr float kInvPi = std::numbers::inv_pi_v<float>;

float abs_cos_theta(const Vector3& w) { return std::abs(w.z); }
bool same_hemisphere(const Vector3& a, const Vector3& b) { return a.z * b.z > 0.0f; }

// --- Lambertian -----------------------------------------------------------------------------

template <typename W>
SpectrumOf<W> diffuse_f(const DiffuseMaterial& m, const W& wavelengths) {
  SpectrumOf<W> f = m.reflectance.sample(wavelengths);
  for (int i = 0; i < W::size; ++i) f[i] = std::clamp(f[i], 0.0f, 1.0f) * kInvPi;
  return f;
}

template <typename W>
SpectrumOf<W> evaluate_bsdf(const DiffuseMaterial& m, const Vector3& wo, const Vector3& wi,
                                 const W& wavelengths, TransportMode) {
  if (!same_hemisphere(wo, wi)) return SpectrumOf<W>(0.0f);
  return diffuse_f(m, wavelengths);
}

float pdf_bsdf(const DiffuseMaterial&, const Vector3& wo, const Vector3& wi) {
  return same_hemisphere(wo, wi) ? abs_cos_theta(wi) * kInvPi : 0.0f;
}

template <typename W>
std::optional<BsdfSample<W>> sample_bsdf(const DiffuseMaterial& m, const Vector3& wo, float, std::array<float, 2> u,
                                         W& wavelengths, TransportMode) {
  if (wo.z == 0.0f) return std::nullopt;
  Vector3 wi = sample_cosine_hemisphere(u);
  if (wo.z < 0.0f) wi.z = -wi.z;  // reflect on wo's side
  const float pdf = abs_cos_theta(wi) * kInvPi;
  if (pdf == 0.0f) return std::nullopt;
  return BsdfSample<W>{wi, diffuse_f(m, wavelengths), pdf, false};
}

// --- Rough conductor (Torrance–Sparrow with GGX) --------------------------------------------
//
// Both sides of the surface behave alike: a direction pair below the surface is mirrored to
// the upper hemisphere (z → −z, which maps the distribution onto itself), evaluated there, and
// a sampled wi mirrored back.

Vector3 flip_z(const Vector3& w, bool flip) { return flip ? Vector3{w.x, w.y, -w.z} : w; }

TrowbridgeReitz distribution_of(const ConductorMaterial& m) { return {m.alpha_x, m.alpha_y}; }

// Walter et al. 2007, the reflection term of their BSDF: f = D(wm) F(wo·wm) G(wo, wi) / (4 cos θo cos θi)
// with wm the half vector, here with the conductor's exact per-wavelength F. wo, wi in the upper
// hemisphere, wm = normalize(wo + wi).
template <typename W>
SpectrumOf<W> torrance_sparrow_f(const ConductorMaterial& m, const TrowbridgeReitz& distribution,
                                      const Vector3& wo, const Vector3& wi, const Vector3& wm,
                                      const W& wavelengths) {
  const float cos_o = wo.z, cos_i = wi.z;
  const float dg = distribution.ndf(wm) * distribution.g(wo, wi) / (4.0f * cos_o * cos_i);
  SpectrumOf<W> f(0.0f);
  if (!(dg > 0.0f)) return f;
  const float cos_h = std::abs(dot(wo, wm));
  const SpectrumOf<W> eta = m.eta.sample(wavelengths), k = m.k.sample(wavelengths);
  for (int i = 0; i < W::size; ++i) f[i] = fresnel_conductor(cos_h, {eta[i], k[i]}) * dg;
  return f;
}

// The half vector of an upper-hemisphere pair, or nullopt if it is degenerate.
std::optional<Vector3> half_vector(const Vector3& wo, const Vector3& wi) {
  const Vector3 h = wo + wi;
  const float len2 = length_squared(h);
  if (!(len2 > 0.0f)) return std::nullopt;
  return h / std::sqrt(len2);
}

template <typename W>
SpectrumOf<W> evaluate_bsdf(const ConductorMaterial& m, const Vector3& wo, const Vector3& wi,
                                 const W& wavelengths, TransportMode) {
  if (!m.rough() || !same_hemisphere(wo, wi)) return SpectrumOf<W>(0.0f);
  const bool flip = wo.z < 0.0f;
  const Vector3 o = flip_z(wo, flip), i = flip_z(wi, flip);
  const auto wm = half_vector(o, i);
  if (!wm) return SpectrumOf<W>(0.0f);
  return torrance_sparrow_f(m, distribution_of(m), o, i, *wm, wavelengths);
}

// The Jacobian of reflection about the half vector is dωm/dωi = 1/(4|wo·wm|) (Walter et al.
// 2007), so pdf(wi) = D_wo(wm) / (4 |wo·wm|). Directions sample() would
// reflect below the surface are failures, so pdf() integrates to less than one over wi.
float conductor_pdf(const TrowbridgeReitz& distribution, const Vector3& wo, const Vector3& wm) {
  const float cos_h = std::abs(dot(wo, wm));
  if (!(cos_h > 0.0f)) return 0.0f;
  return distribution.visible_ndf(wo, wm) / (4.0f * cos_h);
}

float pdf_bsdf(const ConductorMaterial& m, const Vector3& wo, const Vector3& wi) {
  if (!m.rough() || !same_hemisphere(wo, wi)) return 0.0f;
  const bool flip = wo.z < 0.0f;
  const Vector3 o = flip_z(wo, flip), i = flip_z(wi, flip);
  const auto wm = half_vector(o, i);
  if (!wm) return 0.0f;
  return conductor_pdf(distribution_of(m), o, *wm);
}

// A visible normal is drawn and wo reflected about it; f·cos θi/pdf = F·G/G1(wo) (Heitz 2018). f and pdf are computed from the half vector of (wo, wi), exactly as evaluate() and
// pdf() compute them, so that MIS sees the same numbers either way.
template <typename W>
std::optional<BsdfSample<W>> sample_rough_conductor(const ConductorMaterial& m, const Vector3& wo,
                                                    std::array<float, 2> u,
                                                    const W& wavelengths) {
  if (wo.z == 0.0f) return std::nullopt;
  const bool flip = wo.z < 0.0f;
  const Vector3 o = flip_z(wo, flip);
  const TrowbridgeReitz distribution = distribution_of(m);
  const Vector3 wm_sampled = distribution.sample_visible_normal(o, u);
  const Vector3 i = reflect(o, wm_sampled);
  if (!(i.z > 0.0f)) return std::nullopt;  // reflected below the surface: the path is absorbed
  const auto wm = half_vector(o, i);
  if (!wm) return std::nullopt;
  const float pdf = conductor_pdf(distribution, o, *wm);
  if (!(pdf > 0.0f) || !std::isfinite(pdf)) return std::nullopt;
  return BsdfSample<W>{flip_z(i, flip), torrance_sparrow_f(m, distribution, o, i, *wm, wavelengths), pdf, false};
}

// --- Smooth conductor -----------------------------------------------------------------------

template <typename W>
std::optional<BsdfSample<W>> sample_bsdf(const ConductorMaterial& m, const Vector3& wo, float, std::array<float, 2> u,
                                         W& wavelengths, TransportMode) {
  if (m.rough()) return sample_rough_conductor(m, wo, u, wavelengths);
  if (wo.z == 0.0f) return std::nullopt;
  const Vector3 wi{-wo.x, -wo.y, wo.z};  // mirror about n = +z
  const SpectrumOf<W> eta = m.eta.sample(wavelengths), k = m.k.sample(wavelengths);
  const float cos_theta = abs_cos_theta(wi);
  SpectrumOf<W> f;
  for (int i = 0; i < W::size; ++i) f[i] = fresnel_conductor(cos_theta, {eta[i], k[i]}) / cos_theta;
  return BsdfSample<W>{wi, f, 1.0f, true};
}

// --- Smooth dielectric ----------------------------------------------------------------------

// pbrt-v4 Sec. 9.5.1: reflection or transmission chosen with probability R or T of the hero
// wavelength; each wavelength's f is its own R or T over |cos θi|, so f·|cos|/pdf = R_λ/R_0 or
// T_λ/T_0 (times 1/η² for transmitted radiance, Sec. 9.5.2).
template <typename W>
std::optional<BsdfSample<W>> sample_bsdf(const DielectricMaterial& m, const Vector3& wo, float u_lobe,
                                         std::array<float, 2>, W& wavelengths,
                                         TransportMode mode) {
  if (wo.z == 0.0f) return std::nullopt;
  // The dispersion hook: wavelengths refract apart, so only the hero wavelength goes on.
  const bool dispersive = m.dispersive();
  if (dispersive && !wavelengths.secondaries_terminated()) wavelengths.keep_only_first();
  const int n_active = dispersive ? 1 : W::size;  // wavelengths that get a non-zero f

  const SpectrumOf<W> eta = m.eta.sample(wavelengths);
  const float cos_o = wo.z;
  const float p_reflect = fresnel_dielectric(cos_o, eta[0]);  // R_0; T_0 = 1 − R_0

  SpectrumOf<W> f(0.0f);
  if (u_lobe < p_reflect) {
    const Vector3 wi{-wo.x, -wo.y, wo.z};
    const float cos_i = abs_cos_theta(wi);
    for (int i = 0; i < n_active; ++i) f[i] = fresnel_dielectric(cos_o, eta[i]) / cos_i;
    return BsdfSample<W>{wi, f, p_reflect, true};
  }
  const auto wi = refract(wo, Vector3{0.0f, 0.0f, 1.0f}, eta[0], nullptr);  // λ0's direction
  if (!wi || wi->z == 0.0f) return std::nullopt;
  const float cos_i = abs_cos_theta(*wi);
  for (int i = 0; i < n_active; ++i) {
    f[i] = (1.0f - fresnel_dielectric(cos_o, eta[i])) / cos_i;
    if (mode == TransportMode::radiance) {
      const float eta_rel = cos_o > 0.0f ? eta[i] : 1.0f / eta[i];  // relative to wo's side
      f[i] /= eta_rel * eta_rel;
    }
  }
  return BsdfSample<W>{*wi, f, 1.0f - p_reflect, true};
}

// Specular-only materials: no non-delta part.
template <typename W, typename M>
SpectrumOf<W> evaluate_bsdf(const M&, const Vector3&, const Vector3&, const W&,
                                 TransportMode) {
  return SpectrumOf<W>(0.0f);
}
template <typename M>
float pdf_bsdf(const M&, const Vector3&, const Vector3&) {
  return 0.0f;
}

}  // namespace

float roughness_to_alpha(float roughness) { return std::sqrt(std::max(roughness, 0.0f)); }

// Heitz 2014 (anisotropic GGX): D(wm) = 1 / (π αx αy cos⁴θm (1 + tan²θm (cos²φm/αx² + sin²φm/αy²))²).
// For a unit wm, cos⁴θm (1 + tan²θm (…))² = (x²/αx² + y²/αy² + z²)², which avoids tan θ.
float TrowbridgeReitz::ndf(const Vector3& wm) const {
  if (!(wm.z > 0.0f)) return 0.0f;
  const float x = wm.x / alpha_x, y = wm.y / alpha_y;
  const float e = x * x + y * y + wm.z * wm.z;
  return kInvPi / (alpha_x * alpha_y * e * e);
}

// Heitz 2014: Λ(w) = (−1 + √(1 + α(φ)² tan²θ)) / 2 with α(φ)² tan²θ = (αx² x² + αy² y²) / z².
// Written as a / (2 (1 + √(1 + a))), equal to it, which does not cancel for small a.
float TrowbridgeReitz::lambda(const Vector3& w) const {
  const float z2 = w.z * w.z;
  if (!(z2 > 0.0f)) return std::numeric_limits<float>::infinity();
  const float a = (alpha_x * alpha_x * w.x * w.x + alpha_y * alpha_y * w.y * w.y) / z2;
  if (!std::isfinite(a)) return std::numeric_limits<float>::infinity();
  return a / (2.0f * (1.0f + std::sqrt(1.0f + a)));
}

// Heitz 2014: D_w(wm) = G1(w) max(0, w·wm) D(wm) / cos θ.
float TrowbridgeReitz::visible_ndf(const Vector3& w, const Vector3& wm) const {
  const float cos_theta = std::abs(w.z);
  if (!(cos_theta > 0.0f)) return 0.0f;
  const float cos_m = dot(w, wm);
  if (!(cos_m > 0.0f)) return 0.0f;
  return g1(w) * cos_m * ndf(wm) / cos_theta;
}

// Heitz 2018, "Sampling the GGX Distribution of Visible Normals": stretch w into the configuration where the distribution is the hemisphere (α = 1), sample a
// point on the projected hemisphere as seen from the stretched w — a disk, of which the half
// behind the horizon is foreshortened by (1 + cos θ)/2 — lift it onto the hemisphere, and
// unstretch the normal.
Vector3 TrowbridgeReitz::sample_visible_normal(const Vector3& w, std::array<float, 2> u) const {
  const Vector3 wh = normalize(Vector3{alpha_x * w.x, alpha_y * w.y, w.z});
  // An orthonormal basis (t1, t2, wh); t1 is horizontal.
  const float len2 = wh.x * wh.x + wh.y * wh.y;
  const Vector3 t1 = len2 > 0.0f ? Vector3{-wh.y, wh.x, 0.0f} / std::sqrt(len2) : Vector3{1.0f, 0.0f, 0.0f};
  const Vector3 t2 = cross(wh, t1);
  // A uniform point on the unit disk (polar), its t2 coordinate remapped onto the visible part.
  const float r = std::sqrt(u[0]), phi = 2.0f * std::numbers::pi_v<float> * u[1];
  const float p1 = r * std::cos(phi);
  float p2 = r * std::sin(phi);
  const float s = 0.5f * (1.0f + wh.z);
  p2 = (1.0f - s) * std::sqrt(std::max(0.0f, 1.0f - p1 * p1)) + s * p2;
  // Onto the hemisphere around wh, then back to the ellipsoid's normal.
  const Vector3 nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0f, 1.0f - p1 * p1 - p2 * p2)) * wh;
  return normalize(Vector3{alpha_x * nh.x, alpha_y * nh.y, std::max(0.0f, nh.z)});
}

template <typename W>
SpectrumOf<W> evaluate(const Material& material, const Vector3& wo, const Vector3& wi,
                            const W& wavelengths, TransportMode mode) {
  return std::visit([&](const auto& m) { return evaluate_bsdf<W>(m, wo, wi, wavelengths, mode); }, material);
}

template <typename W>
float pdf(const Material& material, const Vector3& wo, const Vector3& wi, const W&) {
  return std::visit([&](const auto& m) { return pdf_bsdf(m, wo, wi); }, material);
}

template <typename W>
std::optional<BsdfSample<W>> sample(const Material& material, const Vector3& wo, float u_lobe, std::array<float, 2> u,
                                    W& wavelengths, TransportMode mode) {
  return std::visit([&](const auto& m) { return sample_bsdf<W>(m, wo, u_lobe, u, wavelengths, mode); }, material);
}

bool is_glossy(const Material& material) {
  const auto* conductor = std::get_if<ConductorMaterial>(&material);
  return conductor && conductor->rough();
}

bool is_specular(const Material& material) {
  if (std::holds_alternative<DiffuseMaterial>(material)) return false;
  if (const auto* conductor = std::get_if<ConductorMaterial>(&material)) return !conductor->rough();
  return true;
}

#define PRISM_MATERIAL_INSTANTIATE(W)                                                                                   \
  template SpectrumOf<W> evaluate<W>(const Material&, const Vector3&, const Vector3&, const W&, TransportMode); \
  template float pdf<W>(const Material&, const Vector3&, const Vector3&, const W&);                 \
  template std::optional<BsdfSample<W>> sample<W>(const Material&, const Vector3&, float, std::array<float, 2>, W&, \
                                                TransportMode);
PRISM_MATERIAL_INSTANTIATE(SampledWavelengths<1>)
PRISM_MATERIAL_INSTANTIATE(SampledWavelengths<4>)
PRISM_MATERIAL_INSTANTIATE(SampledWavelengths<8>)
PRISM_MATERIAL_INSTANTIATE(SampledWavelengths<16>)
PRISM_MATERIAL_INSTANTIATE(SampledWavelengths<32>)
PRISM_MATERIAL_INSTANTIATE(RgbChannels)
#undef PRISM_MATERIAL_INSTANTIATE

}  // namespace prism
