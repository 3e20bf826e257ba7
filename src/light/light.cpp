#include "light/light.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "spectrum/wavelength_range.h"
#include "util/error.h"

namespace prism {
namespace {

// ∫ s(λ) dλ over the wavelength range, lines included (trapezoid at 1 nm).
float spectral_integral(const Spectrum& s) {
  const WavelengthRange& range = wavelength_range();
  double sum = 0.0;
  for (float l = range.min_nm; l < range.max_nm; l += 1.0f) sum += 0.5 * (s(l) + s(std::min(l + 1.0f, range.max_nm))) * std::min(1.0f, range.max_nm - l);
  for (const SpectralLine& line : s.lines())
    if (range.contains(line.lambda_nm)) sum += line.power;
  return float(sum);
}

}  // namespace

DiffuseAreaLight make_area_light(Spectrum radiance, bool two_sided, unsigned geometry, const EmbreeScene& scene) {
  DiffuseAreaLight light;
  light.radiance = std::move(radiance);
  light.two_sided = two_sided;
  light.geometry = geometry;
  light.mesh = scene.mesh(geometry);
  light.sphere = scene.sphere(geometry);
  if (light.mesh) {
    const TriangleMesh& m = *light.mesh;
    double total = 0.0;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
      const Point3 &p0 = m.positions[m.indices[3 * t]], &p1 = m.positions[m.indices[3 * t + 1]],
                   &p2 = m.positions[m.indices[3 * t + 2]];
      total += 0.5 * double(length(cross(p1 - p0, p2 - p0)));
      light.triangle_cdf.push_back(float(total));
    }
    for (float& c : light.triangle_cdf) c = float(c / total);
    light.area = float(total);
  } else if (light.sphere) {
    light.area = float(4.0 * std::numbers::pi * double(light.sphere->radius) * light.sphere->radius);
  }
  if (!(light.area > 0.0f)) throw InputError("an area light's shape has no area");
  return light;
}

AreaPoint sample_area(const DiffuseAreaLight& light, std::array<float, 2> u, float u_triangle) {
  if (light.sphere) {
    // Uniform on the sphere: z = 1 − 2u₀, φ = 2πu₁.
    const float z = 1.0f - 2.0f * u[0], r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    const float phi = 2.0f * std::numbers::pi_v<float> * u[1];
    const Vector3 n(r * std::cos(phi), r * std::sin(phi), z);
    return {light.sphere->centre + light.sphere->radius * n, Normal3(n), 1.0f / light.area};
  }
  const TriangleMesh& m = *light.mesh;
  const std::size_t t = std::min<std::size_t>(
      std::size_t(std::upper_bound(light.triangle_cdf.begin(), light.triangle_cdf.end(), u_triangle) -
                  light.triangle_cdf.begin()),
      m.triangle_count() - 1);
  const Point3 &p0 = m.positions[m.indices[3 * t]], &p1 = m.positions[m.indices[3 * t + 1]],
               &p2 = m.positions[m.indices[3 * t + 2]];
  // Uniform barycentrics (Osada et al. 2002).
  const float su = std::sqrt(u[0]), b0 = 1.0f - su, b1 = u[1] * su;
  const Point3 p = p0 + b1 * (p1 - p0) + (1.0f - b0 - b1) * (p2 - p0);
  return {p, normalize(Normal3(cross(p1 - p0, p2 - p0))), 1.0f / light.area};
}

float light_power(const Light& light) {
  if (const auto* point = std::get_if<PointLight>(&light))
    return float(4.0 * std::numbers::pi) * spectral_integral(point->intensity);
  const auto& area = std::get<DiffuseAreaLight>(light);
  return float(std::numbers::pi) * area.area * (area.two_sided ? 2.0f : 1.0f) * spectral_integral(area.radiance);
}

LightSampler::LightSampler(const std::vector<Light>& lights) {
  double total = 0.0;
  std::vector<double> power;
  for (const Light& l : lights) power.push_back(std::max(0.0f, light_power(l))), total += power.back();
  double running = 0.0;
  for (double p : power) {
    probability_.push_back(total > 0.0 ? float(p / total) : 1.0f / float(lights.size()));
    running += total > 0.0 ? p / total : 1.0 / double(lights.size());
    cdf_.push_back(float(running));
  }
}

std::optional<std::pair<std::size_t, float>> LightSampler::sample(float u) const {
  if (cdf_.empty()) return std::nullopt;
  std::size_t i = std::size_t(std::upper_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin());
  i = std::min(i, cdf_.size() - 1);
  while (probability_[i] == 0.0f && i > 0) --i;
  return std::make_pair(i, probability_[i]);
}

}  // namespace prism
