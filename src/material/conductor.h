#pragma once
// Material "conductor": a metal with the exact conductor Fresnel reflectance of the complex index
// η + ik at each wavelength. alpha_x, alpha_y are the Trowbridge–Reitz (GGX) roughnesses along
// the shading frame's s (x) and t (y) axes — pbrt-v4's uroughness and vroughness after
// roughness_to_alpha().
//  - Smooth (max(alpha_x, alpha_y) < kSmoothAlpha, including the default 0): a perfect mirror,
//    a delta lobe (specular flags, f()/pdf() zero).
//  - Rough: the Torrance–Sparrow microfacet BRDF f = D·F·G / (4 cos θo cos θi) with the GGX D,
//    the height-correlated Smith G and F = fresnel_conductor(|wo·wm|, η + ik), sampled by the
//    GGX visible normals (TrowbridgeReitz). Two-sided like the mirror: wo and wi on the same
//    side of the surface, either side.
#include <algorithm>
#include <cmath>
#include <optional>

#include "material/bxdf.h"
#include "material/trowbridge_reitz.h"
#include "texture/texture.h"

namespace prism {

template <typename W>
struct ConductorBxdf {
  SpectrumOf<W> eta, k;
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

struct ConductorMaterial {
  SpectrumTexture eta, k;
  Roughness roughness{};
  // pbrt-v4's artist mode ("reflectance"): when given, η = 1 and k = 2√r / √(1 − r) with r
  // clamped to [0, 0.9999], whose normal-incidence reflectance is r; eta and k are then unused.
  std::optional<SpectrumTexture> reflectance = std::nullopt;
  // Below this alpha (on both axes) a conductor is treated as the smooth mirror: the microfacet
  // lobe would be too narrow to sample or evaluate stably in single precision.
  static constexpr float kSmoothAlpha = 1e-3f;
  bool dispersive() const { return false; }
  bool textured() const {
    return !eta.is_constant() || !k.is_constant() || roughness.textured() || (reflectance && !reflectance->is_constant());
  }
  template <typename W>
  using Bxdf = ConductorBxdf<W>;
  template <typename W>
  ConductorBxdf<W> bxdf(const TextureContext& texture, const W& wavelengths) const {
    const auto [ax, ay] = roughness.alphas(texture);
    const bool rough = std::max(ax, ay) >= kSmoothAlpha;
    if (reflectance) {
      SpectrumOf<W> r = reflectance->evaluate(texture, wavelengths), e(1.0f), kk(0.0f);
      for (int i = 0; i < W::size; ++i) {
        const float c = std::clamp(r[i], 0.0f, 0.9999f);
        kk[i] = 2.0f * std::sqrt(c) / std::sqrt(1.0f - c);
      }
      return {e, kk, ax, ay, rough};
    }
    return {eta.evaluate(texture, wavelengths), k.evaluate(texture, wavelengths), ax, ay, rough};
  }
};

}  // namespace prism
