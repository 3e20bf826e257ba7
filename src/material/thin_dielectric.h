#pragma once
// Material "thindielectric" (pbrt-v4's): a thin sheet of glass, two parallel interfaces of index
// eta, with the light bouncing between them summed in closed form: R' = R + T²R/(1 − R²),
// T' = 1 − R' (pbrt-v4 Sec. 9.5.3). Light leaves either as the mirror reflection or undeviated,
// so even a wavelength-dependent eta separates no wavelengths: only R' varies with λ.
#include "material/bxdf.h"
#include "texture/texture.h"

namespace prism {

template <typename W>
struct ThinDielectricBxdf {
  SpectrumOf<W> eta;

  BxdfFlags flags() const { return BxdfFlags::specular; }
  bool direction_independent() const { return false; }
  SpectrumOf<W> f(const Vector3&, const Vector3&, TransportMode) const { return SpectrumOf<W>(0.0f); }
  float pdf(const Vector3&, const Vector3&) const { return 0.0f; }
  std::optional<BsdfSample<W>> sample(const Vector3& wo, float u_lobe, std::array<float, 2> u, W& wavelengths,
                                      TransportMode mode) const;
  SpectrumOf<W> specular_f_cos(const Vector3& wo, const Vector3& wi, TransportMode mode) const;
  // R' at each wavelength for a direction with |cos θ| = cos_theta.
  SpectrumOf<W> reflectance(float cos_theta) const;
};

struct ThinDielectricMaterial {
  Spectrum eta = Spectrum::constant(1.5f);
  bool dispersive() const { return false; }
  bool textured() const { return false; }
  template <typename W>
  using Bxdf = ThinDielectricBxdf<W>;
  template <typename W>
  ThinDielectricBxdf<W> bxdf(const TextureContext&, const W& wavelengths) const {
    return {eta.sample(wavelengths)};
  }
};

}  // namespace prism
