#pragma once
// The specular part of an eye path, kept so that its throughput can be evaluated at any photon
// wavelength: per vertex the material, the lobe taken and its probability, and cos θ of wo.
// Fresnel is recomputed per wavelength, so a surface seen in a gold mirror is tinted by gold's
// Fresnel at each photon's own wavelength.
#include <cstdint>
#include <optional>

#include "material/material.h"
#include "scene/render_scene.h"
#include "spectrum/cie.h"

namespace prism {

inline constexpr int kMaxEyeChain = 6;
inline constexpr int kCameraWavelengths = 4;  // per camera sample, in every photon integrator's eye pass

// The wavelengths of one camera sample: stratified by the scene's camera sampler, or in RGB mode
// the channels R, G, B in the first three slots (pdf 1; RGB mode has no dispersion), the fourth
// unused.
SampledWavelengths<kCameraWavelengths> sample_camera_wavelengths(const RenderScene& scene, float u);
// Radiance an eye ray sees from the lights themselves: the area light it hits (wo towards the
// viewer), or the infinite light when it hits nothing.
SampledSpectrum<kCameraWavelengths> emission_seen(const RenderScene& scene, const std::optional<SurfaceHit>& hit,
                                                  const Vector3& wo, const SampledWavelengths<kCameraWavelengths>& w);
// Radiance carried at those wavelengths, as XYZ (RGB mode: the channels are linear sRGB).
Xyz camera_radiance_to_xyz(const RenderScene& scene, const SampledSpectrum<kCameraWavelengths>& L,
                           const SampledWavelengths<kCameraWavelengths>& w);

enum class ChainKind : std::uint8_t { conductor, reflect, transmit };

struct ChainVertex {
  std::uint16_t material;
  ChainKind kind;
  float cos_o;             // cos θ of wo in the local frame (signed: the side of the normal)
  float lobe_probability;  // the pdf of the lobe chosen (1 for conductors)
};

struct EyeChain {
  std::uint8_t length = 0;
  ChainVertex vertex[kMaxEyeChain];
  bool full() const { return length == kMaxEyeChain; }
  // Records a specular sample taken at a surface of `material` (index) with local wo and wi.
  void add(const Material& material, int material_index, const Vector3& wo, const Vector3& wi, float pdf);
  // The chain's weight f·|cos|/pdf at wavelength λ (radiance transport: 1/η² on refraction).
  float weight(const RenderScene& scene, float lambda) const;
};

}  // namespace prism
