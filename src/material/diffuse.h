#pragma once
// Material "diffuse": a Lambertian reflector, f = R/π on either side of the surface (two-sided).
// R is clamped to [0, 1].
#include "material/bxdf.h"
#include "texture/texture.h"

namespace prism {

template <typename W>
struct DiffuseBxdf {
  SpectrumOf<W> f_value;  // R/π at the path's wavelengths

  BxdfFlags flags() const { return BxdfFlags::diffuse; }
  bool direction_independent() const { return true; }
  SpectrumOf<W> f(const Vector3& wo, const Vector3& wi, TransportMode) const {
    return bxdf::same_hemisphere(wo, wi) ? f_value : SpectrumOf<W>(0.0f);
  }
  float pdf(const Vector3& wo, const Vector3& wi) const;
  std::optional<BsdfSample<W>> sample(const Vector3& wo, float u_lobe, std::array<float, 2> u, W& wavelengths,
                                      TransportMode mode) const;
  SpectrumOf<W> specular_f_cos(const Vector3&, const Vector3&, TransportMode) const { return SpectrumOf<W>(0.0f); }
};

struct DiffuseMaterial {
  SpectrumTexture reflectance;
  bool dispersive() const { return false; }
  bool textured() const { return !reflectance.is_constant(); }
  template <typename W>
  using Bxdf = DiffuseBxdf<W>;
  template <typename W>
  DiffuseBxdf<W> bxdf(const TextureContext& texture, const W& wavelengths) const;
};

}  // namespace prism
