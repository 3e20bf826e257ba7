#include "material/dielectric.h"

#include "material/fresnel.h"
#include "spectrum/transports.h"

namespace prism {

// pbrt-v4 Sec. 9.5.1: reflection or transmission chosen with probability R or T of the hero
// wavelength; each wavelength's f is its own R or T over |cos θi|, so f·|cos|/pdf = R_λ/R_0 or
// T_λ/T_0 (times 1/η² for transmitted radiance, Sec. 9.5.2).
template <typename W>
std::optional<BsdfSample<W>> DielectricBxdf<W>::sample(const Vector3& wo, float u_lobe, std::array<float, 2>,
                                                       W& wavelengths, TransportMode mode) const {
  if (wo.z == 0.0f) return std::nullopt;
  // The dispersion hook: wavelengths refract apart, so only the hero wavelength goes on.
  if (is_dispersive && !wavelengths.secondaries_terminated()) wavelengths.keep_only_first();
  const float p_reflect = fresnel_dielectric(wo.z, eta[0]);  // R_0; T_0 = 1 − R_0
  if (u_lobe < p_reflect) {
    const Vector3 wi{-wo.x, -wo.y, wo.z};
    return BsdfSample<W>{wi, specular_f_cos(wo, wi, mode) / bxdf::abs_cos_theta(wi), p_reflect, true};
  }
  const auto wi = refract(wo, Vector3{0.0f, 0.0f, 1.0f}, eta[0], nullptr);  // λ0's direction
  if (!wi || wi->z == 0.0f) return std::nullopt;
  return BsdfSample<W>{*wi, specular_f_cos(wo, *wi, mode) / bxdf::abs_cos_theta(*wi), 1.0f - p_reflect, true};
}

template <typename W>
SpectrumOf<W> DielectricBxdf<W>::specular_f_cos(const Vector3& wo, const Vector3& wi, TransportMode mode) const {
  const int n_active = is_dispersive ? 1 : W::size;  // wavelengths that get a non-zero f
  const float cos_o = wo.z;
  SpectrumOf<W> f(0.0f);
  if (bxdf::same_hemisphere(wo, wi)) {
    for (int i = 0; i < n_active; ++i) f[i] = fresnel_dielectric(cos_o, eta[i]);
    return f;
  }
  for (int i = 0; i < n_active; ++i) {
    f[i] = 1.0f - fresnel_dielectric(cos_o, eta[i]);
    if (mode == TransportMode::radiance) {
      const float eta_rel = cos_o > 0.0f ? eta[i] : 1.0f / eta[i];  // relative to wo's side
      f[i] /= eta_rel * eta_rel;
    }
  }
  return f;
}

#define PRISM_DIELECTRIC(W) template struct DielectricBxdf<W>;
PRISM_FOR_EACH_TRANSPORT(PRISM_DIELECTRIC)

}  // namespace prism
