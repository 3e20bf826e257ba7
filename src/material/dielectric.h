#pragma once
// Material "dielectric": an interface with index eta (relative to the medium on the normal's
// side), dispersive when eta varies with wavelength. alpha_x, alpha_y are the Trowbridge–Reitz
// (GGX) roughnesses along the shading frame's s and t axes (pbrt-v4's uroughness, vroughness
// after roughness_to_alpha()).
//  - Smooth (max(alpha_x, alpha_y) < kSmoothAlpha, the default, or eta = 1): Fresnel-weighted
//    mirror reflection and Snell refraction, two delta lobes (specular flags, f()/pdf() zero).
//  - Rough: Walter et al. 2007's microfacet BSDF with the generalized half vector, reflection
//    D·F·G / (4 |cos θo cos θi|) and transmission
//    D·(1 − F)·G |wi·wm| |wo·wm| / (|cos θo cos θi| (wi·wm + wo·wm/η')²), η' the index of wi's
//    side relative to wo's, radiance divided by η'² (pbrt-v4 Sec. 9.7). Sampled by the GGX
//    visible normals of wo, reflection or transmission chosen with the microfacet's Fresnel R
//    at the hero wavelength (glossy flags).
//
// Dispersion: a dispersive dielectric is where a hero-wavelength sample collapses to its first
// wavelength. sample() calls wavelengths.keep_only_first() (see SampledWavelengths) before it
// computes anything, and only wavelength 0 carries a non-zero sample weight afterwards. This is
// the one place a material changes the wavelengths.
//
// Why in sample() and not, as pbrt-v4 does, when the BSDF is made: make_bsdf() sees the
// wavelengths as const, and the rough interface's f() is a proper BSDF at every wavelength
// (λ's own η, λ's own half vector), which the photon kernel needs: a visible point on a rough
// dispersive surface is lit by single-wavelength photons at their own λ. Next-event estimation
// at such a vertex (EyeWalk::direct_light) is made at all wavelengths, but every integrator
// follows it by scatter() — which terminates the secondaries, whose whole estimate the film
// then drops (pdf 0) — or by a visible point, where the direct light is right at every λ as it
// is. So the wavelength that survives sees NEE and BSDF sampling MIS-weighted with one pdf, its
// own (pdf() is the hero's, as sample() draws), and no secondary keeps half of an MIS pair.
#include <algorithm>

#include "material/bxdf.h"
#include "material/trowbridge_reitz.h"
#include "texture/texture.h"

namespace prism {

template <typename W>
struct DielectricBxdf {
  SpectrumOf<W> eta;
  bool is_dispersive = false;
  float alpha_x = 0.0f, alpha_y = 0.0f;
  bool rough = false;

  BxdfFlags flags() const { return rough ? BxdfFlags::glossy : BxdfFlags::specular; }
  bool direction_independent() const { return false; }
  SpectrumOf<W> f(const Vector3& wo, const Vector3& wi, TransportMode mode) const;
  float pdf(const Vector3& wo, const Vector3& wi) const;
  std::optional<BsdfSample<W>> sample(const Vector3& wo, float u_lobe, std::array<float, 2> u, W& wavelengths,
                                      TransportMode mode) const;
  SpectrumOf<W> specular_f_cos(const Vector3& wo, const Vector3& wi, TransportMode mode) const;
};

struct DielectricMaterial {
  Spectrum eta;
  Roughness roughness = Roughness::alpha(0.0f, 0.0f);
  // Below this alpha (on both axes) the interface is treated as smooth, as the conductor is.
  static constexpr float kSmoothAlpha = 1e-3f;
  // True when eta varies with wavelength (it is not a spectra::Constant).
  bool dispersive() const { return std::get_if<spectra::Constant>(&eta.continuous()) == nullptr; }
  bool textured() const { return roughness.textured(); }
  template <typename W>
  using Bxdf = DielectricBxdf<W>;
  template <typename W>
  DielectricBxdf<W> bxdf(const TextureContext& texture, const W& wavelengths) const {
    SpectrumOf<W> e = eta.sample(wavelengths);
    // An index-matched interface (η = 1 everywhere) does not scatter: it is the smooth one,
    // whose refraction passes straight through.
    bool matched = true;
    for (int i = 0; i < W::size; ++i) matched = matched && e[i] == 1.0f;
    const auto [ax, ay] = roughness.alphas(texture);
    return {e, dispersive(), ax, ay, std::max(ax, ay) >= kSmoothAlpha && !matched};
  }
};

}  // namespace prism
