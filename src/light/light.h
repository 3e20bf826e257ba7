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
#include "geometry/sampling.h"
#include "spectrum/sampled_spectrum.h"
#include "spectrum/spectrum.h"

namespace prism {

struct PointLight {
  Point3 position;
  Spectrum intensity;  // W·sr⁻¹·nm⁻¹, scale applied
};

// pbrt-v4's spot light: I · smoothstep(cos θ_end, cos θ_start, cos θ) around its axis.
struct SpotLight {
  Point3 position;
  Vector3 axis;  // unit, the direction the spot points to
  Spectrum intensity;
  float cos_falloff_start = 1.0f, cos_falloff_end = 0.0f;
  float falloff(const Vector3& w_from_light) const {
    const float c = dot(axis, w_from_light);
    if (c <= cos_falloff_end) return 0.0f;
    if (c >= cos_falloff_start) return 1.0f;
    const float t = (c - cos_falloff_end) / (cos_falloff_start - cos_falloff_end);
    return t * t * (3.0f - 2.0f * t);
  }
};

// Light arriving from one direction everywhere (radiance L over a delta of solid angle).
struct DistantLight {
  Vector3 w_to_light;  // unit
  Spectrum radiance;
  float scene_radius = 1.0f;  // the scene's bounding sphere, set by RenderScene::finalize
  Point3 scene_centre;
};

// Uniform radiance from every direction at infinity.
struct UniformInfiniteLight {
  Spectrum radiance;
  float scene_radius = 1.0f;  // the scene's bounding sphere, set by RenderScene::finalize
  Point3 scene_centre;
};

// A diffuse emitter over a whole shape: a triangle mesh (uniform area sampling over its
// triangles), a bilinear mesh (uniform over its patches' area), a sphere or another quadric
// (uniform over its area: sample_quadric).
struct DiffuseAreaLight {
  Spectrum radiance;  // W·m⁻²·sr⁻¹·nm⁻¹, scale applied
  bool two_sided = false;
  unsigned geometry = 0;  // the Embree geometry it covers
  const TriangleMesh* mesh = nullptr;
  const Sphere* sphere = nullptr;
  const Quadric* quadric = nullptr;
  const BilinearMesh* bilinear = nullptr;
  std::vector<float> triangle_cdf;  // cumulative area fractions of the triangles or patches, meshes only
  float area = 0.0f;
};

using Light = std::variant<PointLight, SpotLight, DistantLight, UniformInfiniteLight, DiffuseAreaLight>;

// Builds an area light's sampling tables from its shape.
DiffuseAreaLight make_area_light(Spectrum radiance, bool two_sided, unsigned geometry, const EmbreeScene& scene);

// Total emitted power ∫ Φ(λ) dλ over the wavelength range (the light sampler's weight); in RGB
// mode (spectra reduced to R, G, B at pseudo-wavelengths 0, 1, 2) the mean of the components.
float light_power(const Light& light, bool rgb_mode = false);
// The light's spectral distribution (intensity or radiance) and the factor that turns its
// integral into power: 4π for a point light, π·area for a one-sided area light, …
const Spectrum& light_spectrum(const Light& light);
float light_geometric_factor(const Light& light);

template <typename W>
struct LightSample {
  SpectrumOf<W> L;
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
template <typename W>
SpectrumOf<W> emitted_radiance(const DiffuseAreaLight& light, const Normal3& n, const Vector3& w, const W& wavelengths) {
  if (!light.two_sided && dot(n, w) <= 0.0f) return SpectrumOf<W>();
  return light.radiance.sample_emission(wavelengths);
}

// Solid-angle pdf with which sample_li would pick the point p (normal n) on the light, seen from ref.
inline float area_light_pdf(const DiffuseAreaLight& light, const Point3& ref, const Point3& p, const Normal3& n) {
  const Vector3 d = p - ref;
  const float dist2 = length_squared(d);
  const float cos_light = abs_dot(n, d) / std::sqrt(dist2);
  return cos_light > 0.0f ? dist2 / (cos_light * light.area) : 0.0f;
}

template <typename W>
std::optional<LightSample<W>> sample_li(const Light& light, const Point3& ref, std::array<float, 2> u, float u_extra,
                                        const W& wavelengths) {
  if (const auto* point = std::get_if<PointLight>(&light)) {
    const Vector3 d = point->position - ref;
    const float dist2 = length_squared(d);
    if (!(dist2 > 0.0f)) return std::nullopt;
    return LightSample<W>{point->intensity.sample_emission(wavelengths) / dist2, d / std::sqrt(dist2), 1.0f, point->position, true};
  }
  if (const auto* spot = std::get_if<SpotLight>(&light)) {
    const Vector3 d = spot->position - ref;
    const float dist2 = length_squared(d);
    if (!(dist2 > 0.0f)) return std::nullopt;
    const Vector3 wi = d / std::sqrt(dist2);
    const float falloff = spot->falloff(-wi);
    if (falloff == 0.0f) return std::nullopt;
    return LightSample<W>{spot->intensity.sample_emission(wavelengths) * (falloff / dist2), wi, 1.0f, spot->position, true};
  }
  if (const auto* distant = std::get_if<DistantLight>(&light)) {
    const Vector3 wi = distant->w_to_light;
    return LightSample<W>{distant->radiance.sample_emission(wavelengths), wi, 1.0f, ref + (2.0f * distant->scene_radius) * wi, true};
  }
  if (const auto* infinite = std::get_if<UniformInfiniteLight>(&light)) {
    const Vector3 wi = sample_uniform_sphere(u);
    return LightSample<W>{infinite->radiance.sample_emission(wavelengths), wi, kUniformSpherePdf,
                          ref + (2.0f * infinite->scene_radius) * wi, false};
  }
  const auto& area = std::get<DiffuseAreaLight>(light);
  const AreaPoint s = sample_area(area, u, u_extra);
  const Vector3 d = s.p - ref;
  const float dist2 = length_squared(d);
  if (!(dist2 > 0.0f)) return std::nullopt;
  const Vector3 wi = d / std::sqrt(dist2);
  const float pdf = area_light_pdf(area, ref, s.p, s.n);
  if (!(pdf > 0.0f)) return std::nullopt;
  const SpectrumOf<W> L = emitted_radiance(area, s.n, -wi, wavelengths);
  if (L.is_black()) return std::nullopt;
  return LightSample<W>{L, wi, pdf, s.p, false};
}

// Photon emission. Contract: sample_le() returns a ray leaving the light and the factor
// |cos θ| / (pdf_pos · pdf_dir) that, times the emitted spectrum at the photon's wavelengths
// (emitted_spectrum), and divided by the light's selection probability and the wavelengths'
// pdfs, is the photon's power: Φ = Le · |cos θ| / (p_light · pdf_pos · pdf_dir · p(λ)).
struct LightEmission {
  Ray ray;
  float weight = 0.0f;  // |cos θ| / (pdf_pos · pdf_dir); zero means failure
  // Spot lights: the falloff in the emitted direction is folded into weight.
};
LightEmission sample_le(const Light& light, std::array<float, 2> u_position, std::array<float, 2> u_direction,
                        float u_extra);

// Chooses lights with probability proportional to light_power.
class LightSampler {
 public:
  explicit LightSampler(const std::vector<Light>& lights, bool rgb_mode = false);
  // The chosen light's index and its probability; nullopt when there are no lights.
  std::optional<std::pair<std::size_t, float>> sample(float u) const;
  float probability(std::size_t index) const { return probability_[index]; }

 private:
  std::vector<float> cdf_, probability_;
};

}  // namespace prism
