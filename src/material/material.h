#pragma once
// Materials and their BSDFs, evaluated at the N sampled wavelengths of a path.
//
// The sampling contract, stated once:
//  - Directions wo and wi are in the local shading frame (ShadingFrame, n = +z) and both point
//    away from the surface.
//  - sample() returns f and pdf such that f·|cos θi| / pdf is the path-throughput weight.
//    For a specular lobe, f is the delta's weight divided by |cos θi| and pdf is the
//    probability of having chosen that lobe (so f·|cos θi|/pdf is again the weight).
//  - nullopt means failure: the path is absorbed or there is no valid direction.
//  - evaluate() and pdf() describe the non-delta part only, so both are zero for materials
//    that are specular only.
//
// Each call dispatches once over the Material variant (std::visit) and then loops over the
// path's wavelengths: no per-wavelength dispatch. W is the transport: SampledWavelengths<N>
// (spectral) or RgbChannels (RGB), and SpectrumOf<W> the values it carries.
//
// Dispersion: a dispersive dielectric is where a hero-wavelength sample collapses to its first
// wavelength. sample() calls wavelengths.keep_only_first() (see SampledWavelengths) before it
// computes anything, and only wavelength 0 carries a non-zero f afterwards. This is the one
// place a material changes the wavelengths.
//
// The templates are defined in material.cpp and instantiated there for SampledWavelengths<N>,
// N = 1, 4, 8, 16, 32, and RgbChannels (the extern declarations below); others do not link.
#include <algorithm>
#include <array>
#include <optional>
#include <variant>

#include "geometry/vector.h"
#include "spectrum/sampled_spectrum.h"
#include "spectrum/spectrum.h"

namespace prism {

// Which quantity a path carries: radiance (camera paths) or importance (light and photon
// paths). The BSDF of refraction is not symmetric: radiance is scaled by 1/η² on crossing an
// interface (pbrt-v4 Sec. 9.5.2), importance is not.
enum class TransportMode { radiance, importance };

// Lambertian reflector, f = R/π on either side of the surface (two-sided). R is clamped to [0, 1].
struct DiffuseMaterial {
  Spectrum reflectance;
};

// Metal with the exact conductor Fresnel reflectance of the complex index η + ik at each
// wavelength. alpha_x, alpha_y are the Trowbridge–Reitz (GGX) roughnesses along the shading
// frame's s (x) and t (y) axes — pbrt-v4's uroughness and vroughness after roughness_to_alpha().
//  - Smooth (max(alpha_x, alpha_y) < kSmoothAlpha, including the default 0): a perfect mirror,
//    a delta lobe (is_specular() true, evaluate()/pdf() zero).
//  - Rough: the Torrance–Sparrow microfacet BRDF f = D·F·G / (4 cos θo cos θi) with the GGX D,
//    the height-correlated Smith G and F = fresnel_conductor(|wo·wm|, η + ik), sampled by the
//    GGX visible normals (see TrowbridgeReitz below). Two-sided like the mirror: wo and wi on
//    the same side of the surface, either side.
struct ConductorMaterial {
  Spectrum eta, k;
  float alpha_x = 0.0f, alpha_y = 0.0f;
  // Below this alpha (on both axes) a conductor is treated as the smooth mirror: the microfacet
  // lobe would be too narrow to sample or evaluate stably in single precision.
  static constexpr float kSmoothAlpha = 1e-3f;
  bool rough() const { return std::max(alpha_x, alpha_y) >= kSmoothAlpha; }
};

// pbrt-v4's perceptual roughness remap ("bool remaproughness" true, the default), alpha =
// √roughness (TrowbridgeReitzDistribution::RoughnessToAlpha in pbrt-v4): roughness is roughly
// linear in the apparent blur, alpha is the distribution's slope scale. Without the remap a
// scene's roughness is used as alpha directly. Negative roughness is treated as 0.
float roughness_to_alpha(float roughness);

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

// Smooth dielectric interface with index eta (relative to the medium on the normal's side).
struct DielectricMaterial {
  Spectrum eta;
  // True when eta varies with wavelength (it is not a spectra::Constant).
  bool dispersive() const { return std::get_if<spectra::Constant>(&eta.continuous()) == nullptr; }
};

using Material = std::variant<DiffuseMaterial, ConductorMaterial, DielectricMaterial>;

template <typename W>
struct BsdfSample {
  Vector3 wi;
  SpectrumOf<W> f;
  float pdf = 0.0f;
  bool specular = false;
};

// f(wo, wi) at each wavelength; zero for specular-only materials.
template <typename W>
SpectrumOf<W> evaluate(const Material& material, const Vector3& wo, const Vector3& wi,
                            const W& wavelengths, TransportMode mode);

// The solid-angle density with which sample() would return wi (non-delta lobes only).
template <typename W>
float pdf(const Material& material, const Vector3& wo, const Vector3& wi, const W& wavelengths);

// A direction wi for wo: u_lobe chooses a lobe, u the direction within it. May terminate the
// secondary wavelengths (dispersive dielectrics), hence the non-const wavelengths.
template <typename W>
std::optional<BsdfSample<W>> sample(const Material& material, const Vector3& wo, float u_lobe, std::array<float, 2> u,
                                    W& wavelengths, TransportMode mode);

// True when the material has only delta lobes (evaluate() and pdf() are always zero): the
// dielectric and the smooth conductor, not the diffuse or the rough conductor.
bool is_specular(const Material& material);
// True when the material's lobe is glossy: non-delta but not diffuse (the rough conductor).
bool is_glossy(const Material& material);

#define PRISM_MATERIAL_EXTERN(W)                                                                                   \
  extern template SpectrumOf<W> evaluate<W>(const Material&, const Vector3&, const Vector3&, const W&, TransportMode); \
  extern template float pdf<W>(const Material&, const Vector3&, const Vector3&, const W&);                 \
  extern template std::optional<BsdfSample<W>> sample<W>(const Material&, const Vector3&, float, std::array<float, 2>, W&, \
                                                TransportMode);
PRISM_MATERIAL_EXTERN(SampledWavelengths<1>)
PRISM_MATERIAL_EXTERN(SampledWavelengths<4>)
PRISM_MATERIAL_EXTERN(SampledWavelengths<8>)
PRISM_MATERIAL_EXTERN(SampledWavelengths<16>)
PRISM_MATERIAL_EXTERN(SampledWavelengths<32>)
PRISM_MATERIAL_EXTERN(RgbChannels)
#undef PRISM_MATERIAL_EXTERN

}  // namespace prism
