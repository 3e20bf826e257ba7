#include "material/material.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "material/fresnel.h"

namespace prism {
namespace {

constexpr float kInvPi = std::numbers::inv_pi_v<float>;

float abs_cos_theta(const Vector3& w) { return std::abs(w.z); }
bool same_hemisphere(const Vector3& a, const Vector3& b) { return a.z * b.z > 0.0f; }

// Shirley & Chiu 1997, "A Low Distortion Map Between Disk and Square": the concentric map of
// [0,1)² onto the unit disk, area preserving.
std::array<float, 2> sample_uniform_disk_concentric(std::array<float, 2> u) {
  const float ux = 2.0f * u[0] - 1.0f, uy = 2.0f * u[1] - 1.0f;
  if (ux == 0.0f && uy == 0.0f) return {0.0f, 0.0f};
  constexpr float kPiOver4 = std::numbers::pi_v<float> / 4.0f;
  float r, theta;
  if (std::abs(ux) > std::abs(uy)) {
    r = ux;
    theta = kPiOver4 * (uy / ux);
  } else {
    r = uy;
    theta = 2.0f * kPiOver4 - kPiOver4 * (ux / uy);
  }
  return {r * std::cos(theta), r * std::sin(theta)};
}

// Malley's method: a uniform disk point lifted to the hemisphere is cosine distributed,
// pdf = cos θ / π (pbrt-v4 Sec. A.5.3).
Vector3 sample_cosine_hemisphere(std::array<float, 2> u) {
  const auto d = sample_uniform_disk_concentric(u);
  const float z = std::sqrt(std::max(0.0f, 1.0f - d[0] * d[0] - d[1] * d[1]));
  return {d[0], d[1], z};
}

// --- Lambertian -----------------------------------------------------------------------------

template <int N>
SampledSpectrum<N> diffuse_f(const DiffuseMaterial& m, const SampledWavelengths<N>& wavelengths) {
  SampledSpectrum<N> f = m.reflectance.sample(wavelengths);
  for (int i = 0; i < N; ++i) f[i] = std::clamp(f[i], 0.0f, 1.0f) * kInvPi;
  return f;
}

template <int N>
SampledSpectrum<N> evaluate_bsdf(const DiffuseMaterial& m, const Vector3& wo, const Vector3& wi,
                                 const SampledWavelengths<N>& wavelengths, TransportMode) {
  if (!same_hemisphere(wo, wi)) return SampledSpectrum<N>(0.0f);
  return diffuse_f(m, wavelengths);
}

float pdf_bsdf(const DiffuseMaterial&, const Vector3& wo, const Vector3& wi) {
  return same_hemisphere(wo, wi) ? abs_cos_theta(wi) * kInvPi : 0.0f;
}

template <int N>
std::optional<BsdfSample<N>> sample_bsdf(const DiffuseMaterial& m, const Vector3& wo, float, std::array<float, 2> u,
                                         SampledWavelengths<N>& wavelengths, TransportMode) {
  if (wo.z == 0.0f) return std::nullopt;
  Vector3 wi = sample_cosine_hemisphere(u);
  if (wo.z < 0.0f) wi.z = -wi.z;  // reflect on wo's side
  const float pdf = abs_cos_theta(wi) * kInvPi;
  if (pdf == 0.0f) return std::nullopt;
  return BsdfSample<N>{wi, diffuse_f(m, wavelengths), pdf, false};
}

// --- Smooth conductor -----------------------------------------------------------------------

template <int N>
std::optional<BsdfSample<N>> sample_bsdf(const ConductorMaterial& m, const Vector3& wo, float, std::array<float, 2>,
                                         SampledWavelengths<N>& wavelengths, TransportMode) {
  if (wo.z == 0.0f) return std::nullopt;
  const Vector3 wi{-wo.x, -wo.y, wo.z};  // mirror about n = +z
  const SampledSpectrum<N> eta = m.eta.sample(wavelengths), k = m.k.sample(wavelengths);
  const float cos_theta = abs_cos_theta(wi);
  SampledSpectrum<N> f;
  for (int i = 0; i < N; ++i) f[i] = fresnel_conductor(cos_theta, {eta[i], k[i]}) / cos_theta;
  return BsdfSample<N>{wi, f, 1.0f, true};
}

// --- Smooth dielectric ----------------------------------------------------------------------

// pbrt-v4 Sec. 9.5.1: reflection or transmission chosen with probability R or T of the hero
// wavelength; each wavelength's f is its own R or T over |cos θi|, so f·|cos|/pdf = R_λ/R_0 or
// T_λ/T_0 (times 1/η² for transmitted radiance, Sec. 9.5.2).
template <int N>
std::optional<BsdfSample<N>> sample_bsdf(const DielectricMaterial& m, const Vector3& wo, float u_lobe,
                                         std::array<float, 2>, SampledWavelengths<N>& wavelengths,
                                         TransportMode mode) {
  if (wo.z == 0.0f) return std::nullopt;
  // The dispersion hook: wavelengths refract apart, so only the hero wavelength goes on.
  const bool dispersive = m.dispersive();
  if (dispersive && !wavelengths.secondaries_terminated()) wavelengths.keep_only_first();
  const int n_active = dispersive ? 1 : N;  // wavelengths that get a non-zero f

  const SampledSpectrum<N> eta = m.eta.sample(wavelengths);
  const float cos_o = wo.z;
  const float p_reflect = fresnel_dielectric(cos_o, eta[0]);  // R_0; T_0 = 1 − R_0

  SampledSpectrum<N> f(0.0f);
  if (u_lobe < p_reflect) {
    const Vector3 wi{-wo.x, -wo.y, wo.z};
    const float cos_i = abs_cos_theta(wi);
    for (int i = 0; i < n_active; ++i) f[i] = fresnel_dielectric(cos_o, eta[i]) / cos_i;
    return BsdfSample<N>{wi, f, p_reflect, true};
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
  return BsdfSample<N>{*wi, f, 1.0f - p_reflect, true};
}

// Specular-only materials: no non-delta part.
template <int N, typename M>
SampledSpectrum<N> evaluate_bsdf(const M&, const Vector3&, const Vector3&, const SampledWavelengths<N>&,
                                 TransportMode) {
  return SampledSpectrum<N>(0.0f);
}
template <typename M>
float pdf_bsdf(const M&, const Vector3&, const Vector3&) {
  return 0.0f;
}

}  // namespace

template <int N>
SampledSpectrum<N> evaluate(const Material& material, const Vector3& wo, const Vector3& wi,
                            const SampledWavelengths<N>& wavelengths, TransportMode mode) {
  return std::visit([&](const auto& m) { return evaluate_bsdf<N>(m, wo, wi, wavelengths, mode); }, material);
}

template <int N>
float pdf(const Material& material, const Vector3& wo, const Vector3& wi, const SampledWavelengths<N>&) {
  return std::visit([&](const auto& m) { return pdf_bsdf(m, wo, wi); }, material);
}

template <int N>
std::optional<BsdfSample<N>> sample(const Material& material, const Vector3& wo, float u_lobe, std::array<float, 2> u,
                                    SampledWavelengths<N>& wavelengths, TransportMode mode) {
  return std::visit([&](const auto& m) { return sample_bsdf<N>(m, wo, u_lobe, u, wavelengths, mode); }, material);
}

bool is_specular(const Material& material) { return !std::holds_alternative<DiffuseMaterial>(material); }

#define PRISM_MATERIAL_INSTANTIATE(N)                                                                 \
  template SampledSpectrum<N> evaluate<N>(const Material&, const Vector3&, const Vector3&,            \
                                          const SampledWavelengths<N>&, TransportMode);               \
  template float pdf<N>(const Material&, const Vector3&, const Vector3&, const SampledWavelengths<N>&); \
  template std::optional<BsdfSample<N>> sample<N>(const Material&, const Vector3&, float,              \
                                                  std::array<float, 2>, SampledWavelengths<N>&,        \
                                                  TransportMode);
PRISM_MATERIAL_INSTANTIATE(1)
PRISM_MATERIAL_INSTANTIATE(3)
PRISM_MATERIAL_INSTANTIATE(4)
PRISM_MATERIAL_INSTANTIATE(8)
PRISM_MATERIAL_INSTANTIATE(16)
PRISM_MATERIAL_INSTANTIATE(32)
#undef PRISM_MATERIAL_INSTANTIATE

}  // namespace prism
