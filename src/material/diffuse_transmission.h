#pragma once
// Material "diffusetransmission" (pbrt-v4's): Lambertian reflection R/π on the side light
// arrives from and Lambertian transmission T/π through to the other side — a thin translucent
// sheet such as paper or a lampshade. The lobe is chosen in proportion to max R and max T.
#include "material/bxdf.h"
#include "texture/texture.h"

namespace prism {

template <typename W>
struct DiffuseTransmissionBxdf {
  SpectrumOf<W> r_over_pi, t_over_pi;  // R/π and T/π at the path's wavelengths
  float p_reflect = 0.5f;              // max R / (max R + max T)

  BxdfFlags flags() const { return BxdfFlags::diffuse; }
  bool direction_independent() const { return false; }  // f differs by side
  SpectrumOf<W> f(const Vector3& wo, const Vector3& wi, TransportMode) const {
    return bxdf::same_hemisphere(wo, wi) ? r_over_pi : t_over_pi;
  }
  float pdf(const Vector3& wo, const Vector3& wi) const;
  std::optional<BsdfSample<W>> sample(const Vector3& wo, float u_lobe, std::array<float, 2> u, W& wavelengths,
                                      TransportMode mode) const;
  SpectrumOf<W> specular_f_cos(const Vector3&, const Vector3&, TransportMode) const { return SpectrumOf<W>(0.0f); }
};

struct DiffuseTransmissionMaterial {
  SpectrumTexture reflectance = Spectrum::constant(0.25f), transmittance = Spectrum::constant(0.25f);
  float scale = 1.0f;
  bool dispersive() const { return false; }
  bool textured() const { return !reflectance.is_constant() || !transmittance.is_constant(); }
  template <typename W>
  using Bxdf = DiffuseTransmissionBxdf<W>;
  template <typename W>
  DiffuseTransmissionBxdf<W> bxdf(const TextureContext& texture, const W& wavelengths) const;
};

}  // namespace prism
