#pragma once
// Lights, each with a spectral distribution, and the light sampler that chooses among them in
// proportion to their power.
//
// Sampling contract: sample_li() returns the incident radiance L at the reference point from a
// point on the light, the direction wi towards it, and pdf, the solid-angle density of wi (for
// delta lights, 1 and delta = true); L/pdf is the estimate. A zero pdf means failure.
#include <array>
#include <optional>
#include <variant>
#include <vector>

#include "geometry/embree_scene.h"
#include "spectrum/sampled_spectrum.h"
#include "spectrum/spectrum.h"

namespace prism {

struct PointLight {
  Point3 position;
  Spectrum intensity;  // W·sr⁻¹·nm⁻¹, scale applied
};

// A diffuse emitter over a whole shape: a triangle mesh (uniform area sampling over its
// triangles) or a sphere (uniform over its area).
struct DiffuseAreaLight {
  Spectrum radiance;  // W·m⁻²·sr⁻¹·nm⁻¹, scale applied
  bool two_sided = false;
  unsigned geometry = 0;  // the Embree geometry it covers
  const TriangleMesh* mesh = nullptr;
  const Sphere* sphere = nullptr;
  std::vector<float> triangle_cdf;  // cumulative area fractions, mesh only
  float area = 0.0f;
};

using Light = std::variant<PointLight, DiffuseAreaLight>;

// Builds an area light's sampling tables from its shape.
DiffuseAreaLight make_area_light(Spectrum radiance, bool two_sided, unsigned geometry, const EmbreeScene& scene);

// Total emitted power ∫ Φ(λ) dλ over the wavelength range (the light sampler's weight).
float light_power(const Light& light);

template <int N>
struct LightSample {
  SampledSpectrum<N> L;
  Vector3 wi;
  float pdf = 0.0f;
  Point3 p_light;
  bool delta = false;
};

struct AreaPoint {
  Point3 p;
  Normal3 n;
  float pdf_area = 0.0f;
};
AreaPoint sample_area(const DiffuseAreaLight& light, std::array<float, 2> u, float u_triangle);

// Radiance leaving an area light's surface point with normal n in direction w.
template <int N>
SampledSpectrum<N> emitted_radiance(const DiffuseAreaLight& light, const Normal3& n, const Vector3& w,
                                    const SampledWavelengths<N>& wavelengths) {
  if (!light.two_sided && dot(n, w) <= 0.0f) return SampledSpectrum<N>();
  return light.radiance.sample(wavelengths);
}

// Solid-angle pdf with which sample_li would pick the point p (normal n) on the light, seen from ref.
inline float area_light_pdf(const DiffuseAreaLight& light, const Point3& ref, const Point3& p, const Normal3& n) {
  const Vector3 d = p - ref;
  const float dist2 = length_squared(d);
  const float cos_light = abs_dot(n, d) / std::sqrt(dist2);
  return cos_light > 0.0f ? dist2 / (cos_light * light.area) : 0.0f;
}

template <int N>
std::optional<LightSample<N>> sample_li(const Light& light, const Point3& ref, std::array<float, 2> u, float u_extra,
                                        const SampledWavelengths<N>& wavelengths) {
  if (const auto* point = std::get_if<PointLight>(&light)) {
    const Vector3 d = point->position - ref;
    const float dist2 = length_squared(d);
    if (!(dist2 > 0.0f)) return std::nullopt;
    return LightSample<N>{point->intensity.sample(wavelengths) / dist2, d / std::sqrt(dist2), 1.0f, point->position, true};
  }
  const auto& area = std::get<DiffuseAreaLight>(light);
  const AreaPoint s = sample_area(area, u, u_extra);
  const Vector3 d = s.p - ref;
  const float dist2 = length_squared(d);
  if (!(dist2 > 0.0f)) return std::nullopt;
  const Vector3 wi = d / std::sqrt(dist2);
  const float pdf = area_light_pdf(area, ref, s.p, s.n);
  if (!(pdf > 0.0f)) return std::nullopt;
  const SampledSpectrum<N> L = emitted_radiance(area, s.n, -wi, wavelengths);
  if (L.is_black()) return std::nullopt;
  return LightSample<N>{L, wi, pdf, s.p, false};
}

// Chooses lights with probability proportional to light_power.
class LightSampler {
 public:
  explicit LightSampler(const std::vector<Light>& lights);
  // The chosen light's index and its probability; nullopt when there are no lights.
  std::optional<std::pair<std::size_t, float>> sample(float u) const;
  float probability(std::size_t index) const { return probability_[index]; }

 private:
  std::vector<float> cdf_, probability_;
};

}  // namespace prism
