#pragma once
// The anisotropic Trowbridge–Reitz (GGX) microfacet distribution in the local shading frame
// (n = +z), with the Smith masking–shadowing function for it. References:
//  - Trowbridge & Reitz 1975, "Average irregularity representation of a rough surface for ray
//    reflection"; Walter et al. 2007, "Microfacet Models for Refraction through Rough
//    Surfaces" (the name GGX, the isotropic D, and the Torrance–Sparrow form of the BRDF).
//  - Heitz 2014, "Understanding the Masking-Shadowing Function in Microfacet-Based BRDFs"
//    (JCGT 3(2)): the anisotropic GGX D and its Smith Λ, G1 = 1/(1+Λ), the height-correlated
//    G2 = 1/(1 + Λ(wo) + Λ(wi)) and the distribution of visible normals
//    D_w(wm) = G1(w) max(0, w·wm) D(wm) / cos θ.
//  - Heitz 2018, "Sampling the GGX Distribution of Visible Normals" (JCGT 7(4)): the sampler.
// Alphas are clamped to at least kMinAlpha so that a one-axis-smooth anisotropic distribution
// stays finite.
#include <algorithm>
#include <array>

#include "geometry/vector.h"
#include "texture/texture.h"

namespace prism {

// pbrt-v4's perceptual roughness remap ("bool remaproughness" true, the default), alpha =
// √roughness (TrowbridgeReitzDistribution::RoughnessToAlpha in pbrt-v4): roughness is roughly
// linear in the apparent blur, alpha is the distribution's slope scale. Without the remap a
// scene's roughness is used as alpha directly. Negative roughness is treated as 0.
float roughness_to_alpha(float roughness);

// A material's GGX roughness as pbrt-v4's parameters give it: u and v roughness (textures, along
// the shading frame's s and t axes), remapped to α by roughness_to_alpha() unless "remaproughness"
// is false. Roughness::alpha() makes one from α values directly.
struct Roughness {
  FloatTexture u, v;
  bool remap = true;
  static Roughness alpha(float alpha_x, float alpha_y) { return {alpha_x, alpha_y, false}; }
  std::array<float, 2> alphas(const TextureContext& c) const {
    const float x = u.evaluate(c), y = v.evaluate(c);
    return remap ? std::array<float, 2>{roughness_to_alpha(x), roughness_to_alpha(y)} : std::array<float, 2>{x, y};
  }
  bool textured() const { return !u.is_constant() || !v.is_constant(); }
};

struct TrowbridgeReitz {
  static constexpr float kMinAlpha = 1e-4f;
  float alpha_x, alpha_y;
  TrowbridgeReitz(float ax, float ay) : alpha_x(std::max(ax, kMinAlpha)), alpha_y(std::max(ay, kMinAlpha)) {}

  // D(wm), the microfacet normals' density per unit projected area: ∫ D(wm) cos θm dωm = 1.
  // Zero for wm below the surface (wm.z <= 0). wm must be unit length.
  float ndf(const Vector3& wm) const;
  // Smith's Λ(w); even in w.z, infinite at grazing w.
  float lambda(const Vector3& w) const;
  // Masking G1(w) = 1 / (1 + Λ(w)).
  float g1(const Vector3& w) const { return 1.0f / (1.0f + lambda(w)); }
  // Height-correlated masking–shadowing G(wo, wi) = 1 / (1 + Λ(wo) + Λ(wi)).
  float g(const Vector3& wo, const Vector3& wi) const { return 1.0f / (1.0f + lambda(wo) + lambda(wi)); }
  // D_w(wm) = G1(w) max(0, w·wm) D(wm) / |cos θ|, the density of the normals visible from w:
  // ∫ D_w(wm) dωm = 1 for w.z > 0.
  float visible_ndf(const Vector3& w, const Vector3& wm) const;
  // A normal wm drawn with density visible_ndf(w, ·), for w.z > 0 (Heitz 2018).
  Vector3 sample_visible_normal(const Vector3& w, std::array<float, 2> u) const;
};

}  // namespace prism
