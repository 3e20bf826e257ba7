#pragma once
// Material "dielectric": a smooth interface with index eta (relative to the medium on the
// normal's side), dispersive when eta varies with wavelength.
//
// Dispersion: a dispersive dielectric is where a hero-wavelength sample collapses to its first
// wavelength. sample() calls wavelengths.keep_only_first() (see SampledWavelengths) before it
// computes anything, and only wavelength 0 carries a non-zero f afterwards. This is the one
// place a material changes the wavelengths.
#include "material/bxdf.h"
#include "texture/texture.h"

namespace prism {

template <typename W>
struct DielectricBxdf {
  SpectrumOf<W> eta;
  bool is_dispersive = false;

  BxdfFlags flags() const { return BxdfFlags::specular; }
  bool direction_independent() const { return false; }
  SpectrumOf<W> f(const Vector3&, const Vector3&, TransportMode) const { return SpectrumOf<W>(0.0f); }
  float pdf(const Vector3&, const Vector3&) const { return 0.0f; }
  std::optional<BsdfSample<W>> sample(const Vector3& wo, float u_lobe, std::array<float, 2> u, W& wavelengths,
                                      TransportMode mode) const;
  SpectrumOf<W> specular_f_cos(const Vector3& wo, const Vector3& wi, TransportMode mode) const;
};

struct DielectricMaterial {
  Spectrum eta;
  // True when eta varies with wavelength (it is not a spectra::Constant).
  bool dispersive() const { return std::get_if<spectra::Constant>(&eta.continuous()) == nullptr; }
  bool textured() const { return false; }
  template <typename W>
  using Bxdf = DielectricBxdf<W>;
  template <typename W>
  DielectricBxdf<W> bxdf(const TextureContext&, const W& wavelengths) const {
    return {eta.sample(wavelengths), dispersive()};
  }
};

}  // namespace prism
