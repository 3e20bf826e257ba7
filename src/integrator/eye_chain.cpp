#include "integrator/eye_chain.h"

#include <cmath>

#include "material/fresnel.h"
#include "spectrum/cie.h"
#include "spectrum/color_space.h"

namespace prism {

SampledWavelengths<kCameraWavelengths> sample_camera_wavelengths(const RenderScene& scene, float u) {
  auto w = scene.camera_wavelengths.sample_stratified<kCameraWavelengths>(u);
  if (scene.integrator.mode == "rgb") {
    w.lambda = {0.0f, 1.0f, 2.0f, 0.0f}, w.pdf = {1.0f, 1.0f, 1.0f, 0.0f};
    w.is_line = {};
  }
  return w;
}

SampledSpectrum<kCameraWavelengths> emission_seen(const RenderScene& scene, const std::optional<SurfaceHit>& hit,
                                                  const Vector3& wo, const SampledWavelengths<kCameraWavelengths>& w) {
  if (!hit) {
    if (scene.infinite_light < 0) return SampledSpectrum<kCameraWavelengths>(0.0f);
    return std::get<UniformInfiniteLight>(scene.lights[std::size_t(scene.infinite_light)]).radiance.sample_emission(w);
  }
  const int li = scene.area_light_of_geometry[hit->geometry];
  if (li < 0) return SampledSpectrum<kCameraWavelengths>(0.0f);
  return emitted_radiance(std::get<DiffuseAreaLight>(scene.lights[std::size_t(li)]), hit->ng, wo, w);
}

Xyz camera_radiance_to_xyz(const RenderScene& scene, const SampledSpectrum<kCameraWavelengths>& L,
                           const SampledWavelengths<kCameraWavelengths>& w) {
  if (scene.integrator.mode == "rgb") return RgbColorSpace::srgb().xyz_from_rgb({L[0], L[1], L[2]});
  return sampled_to_xyz(L, w);
}

void EyeChain::add(const Material& material, int material_index, const Vector3& wo, const Vector3& wi, float pdf) {
  ChainVertex& v = vertex[length++];
  v.material = std::uint16_t(material_index);
  v.kind = std::holds_alternative<ConductorMaterial>(material) ? ChainKind::conductor
           : wi.z * wo.z > 0.0f                                ? ChainKind::reflect
                                                               : ChainKind::transmit;
  v.cos_o = wo.z;
  v.lobe_probability = pdf;
}

float EyeChain::weight(const RenderScene& scene, float lambda) const {
  float w = 1.0f;
  for (int i = 0; i < length; ++i) {
    const ChainVertex& v = vertex[i];
    const Material& m = scene.materials[v.material];
    if (v.kind == ChainKind::conductor) {
      const auto& c = std::get<ConductorMaterial>(m);
      w *= fresnel_conductor(std::abs(v.cos_o), {c.eta(lambda), c.k(lambda)});
      continue;
    }
    const float eta = std::get<DielectricMaterial>(m).eta(lambda);
    const float F = fresnel_dielectric(v.cos_o, eta);
    if (v.kind == ChainKind::reflect) {
      w *= F / v.lobe_probability;
    } else {
      const float eta_rel = v.cos_o > 0.0f ? eta : 1.0f / eta;  // pbrt-v4 Sec. 9.5.2
      w *= (1.0f - F) / v.lobe_probability / (eta_rel * eta_rel);
    }
  }
  return w;
}

}  // namespace prism
