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
// Each call dispatches once over the Material variant (std::visit) and then loops over the N
// wavelengths: no per-wavelength dispatch.
//
// Dispersion: a dispersive dielectric is where a hero-wavelength sample collapses to its first
// wavelength. sample() calls wavelengths.keep_only_first() (see SampledWavelengths) before it
// computes anything, and only wavelength 0 carries a non-zero f afterwards. This is the one
// place a material changes the wavelengths.
//
// The templates are defined in material.cpp and instantiated there for N = 1, 3, 4, 8, 16, 32
// (the extern declarations below); other N do not link.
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

// Smooth metal (roughness 0): a perfect mirror with the exact conductor Fresnel reflectance of
// the complex index η + ik at each wavelength.
struct ConductorMaterial {
  Spectrum eta, k;
};

// Smooth dielectric interface with index eta (relative to the medium on the normal's side).
struct DielectricMaterial {
  Spectrum eta;
  // True when eta varies with wavelength (it is not a spectra::Constant).
  bool dispersive() const { return std::get_if<spectra::Constant>(&eta.continuous()) == nullptr; }
};

using Material = std::variant<DiffuseMaterial, ConductorMaterial, DielectricMaterial>;

template <int N>
struct BsdfSample {
  Vector3 wi;
  SampledSpectrum<N> f;
  float pdf = 0.0f;
  bool specular = false;
};

// f(wo, wi) at each wavelength; zero for specular-only materials.
template <int N>
SampledSpectrum<N> evaluate(const Material& material, const Vector3& wo, const Vector3& wi,
                            const SampledWavelengths<N>& wavelengths, TransportMode mode);

// The solid-angle density with which sample() would return wi (non-delta lobes only).
template <int N>
float pdf(const Material& material, const Vector3& wo, const Vector3& wi, const SampledWavelengths<N>& wavelengths);

// A direction wi for wo: u_lobe chooses a lobe, u the direction within it. May terminate the
// secondary wavelengths (dispersive dielectrics), hence the non-const wavelengths.
template <int N>
std::optional<BsdfSample<N>> sample(const Material& material, const Vector3& wo, float u_lobe, std::array<float, 2> u,
                                    SampledWavelengths<N>& wavelengths, TransportMode mode);

// True when the material has only delta lobes (evaluate() and pdf() are always zero).
bool is_specular(const Material& material);

#define PRISM_MATERIAL_EXTERN(N)                                                                            \
  extern template SampledSpectrum<N> evaluate<N>(const Material&, const Vector3&, const Vector3&,           \
                                                 const SampledWavelengths<N>&, TransportMode);              \
  extern template float pdf<N>(const Material&, const Vector3&, const Vector3&, const SampledWavelengths<N>&); \
  extern template std::optional<BsdfSample<N>> sample<N>(const Material&, const Vector3&, float,             \
                                                         std::array<float, 2>, SampledWavelengths<N>&,       \
                                                         TransportMode);
PRISM_MATERIAL_EXTERN(1)
PRISM_MATERIAL_EXTERN(3)
PRISM_MATERIAL_EXTERN(4)
PRISM_MATERIAL_EXTERN(8)
PRISM_MATERIAL_EXTERN(16)
PRISM_MATERIAL_EXTERN(32)
#undef PRISM_MATERIAL_EXTERN

}  // namespace prism
