#include "light/environment_map.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "geometry/equal_area.h"

namespace prism {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

float channel_mean(const Rgb& c) { return (c.r + c.g + c.b) / 3.0f; }

}  // namespace

EnvironmentMap::EnvironmentMap(int width, int height, std::vector<Rgb> texels, EnvironmentLayout layout)
    : width_(width), height_(height), layout_(layout), texels_(std::move(texels)) {
  // Per texel: its radiance's channel mean (what the density follows) and its solid angle.
  std::vector<float> f(texels_.size()), weight(texels_.size());
  double total_weight = 0.0, mean_r = 0.0, mean_g = 0.0, mean_b = 0.0, mean_f = 0.0;
  for (int y = 0; y < height_; ++y) {
    // The equirectangular texel's solid angle ∝ sin θ at its row's centre.
    const float w = layout_ == EnvironmentLayout::equal_area ? 1.0f : std::sin(kPi * (float(y) + 0.5f) / float(height_));
    for (int x = 0; x < width_; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(width_) + std::size_t(x);
      f[i] = channel_mean(texels_[i]);
      weight[i] = w;
      total_weight += w;
      mean_r += double(w) * texels_[i].r, mean_g += double(w) * texels_[i].g, mean_b += double(w) * texels_[i].b;
      mean_f += double(w) * f[i];
    }
  }
  mean_ = {float(mean_r / total_weight), float(mean_g / total_weight), float(mean_b / total_weight)};
  const float f_bar = float(mean_f / total_weight);
  // Densities over (u, v): radiance × the texel's share of solid angle. The equirectangular
  // layout's sin θ varies inside a row band; the cell density takes the band's centre, and the
  // exact Jacobian at the sampled point converts to solid angle, so sampling stays unbiased.
  std::vector<float> full(f.size()), compensated(f.size());
  bool any_compensated = false;
  for (std::size_t i = 0; i < f.size(); ++i) {
    full[i] = f[i] * weight[i];
    compensated[i] = std::max(0.0f, f[i] - f_bar) * weight[i];
    any_compensated = any_compensated || compensated[i] > 0.0f;
  }
  full_ = PiecewiseConstant2D(full, width_, height_);
  // A constant map has nothing above its mean: keep the full density.
  compensated_ = any_compensated ? PiecewiseConstant2D(compensated, width_, height_) : full_;
}

Point2 EnvironmentMap::to_image(const Vector3& w) const {
  if (layout_ == EnvironmentLayout::equal_area) return equal_area_sphere_to_square(w);
  float phi = std::atan2(w.y, w.x);
  if (phi < 0.0f) phi += 2.0f * kPi;
  const float theta = std::acos(std::clamp(w.z, -1.0f, 1.0f));
  return {phi / (2.0f * kPi), theta / kPi};
}

Vector3 EnvironmentMap::to_direction(Point2 uv) const {
  if (layout_ == EnvironmentLayout::equal_area) return equal_area_square_to_sphere(uv);
  const float phi = 2.0f * kPi * uv.x, theta = kPi * uv.y;
  const float s = std::sin(theta);
  return {s * std::cos(phi), s * std::sin(phi), std::cos(theta)};
}

std::size_t EnvironmentMap::texel_index(Point2 uv) const {
  const int x = std::clamp(int(uv.x * float(width_)), 0, width_ - 1);
  const int y = std::clamp(int(uv.y * float(height_)), 0, height_ - 1);
  return std::size_t(y) * std::size_t(width_) + std::size_t(x);
}

float EnvironmentMap::solid_angle_jacobian(Point2 uv) const {
  if (layout_ == EnvironmentLayout::equal_area) return 4.0f * kPi;
  return 2.0f * kPi * kPi * std::sin(kPi * uv.y);
}

EnvironmentMap::DirectionSample EnvironmentMap::sample(std::array<float, 2> u, bool compensated) const {
  const PiecewiseConstant2D::Sample s = (compensated ? compensated_ : full_).sample(u);
  const float jacobian = solid_angle_jacobian(s.p);
  if (!(s.pdf > 0.0f) || !(jacobian > 0.0f)) return {};
  return {to_direction(s.p), s.pdf / jacobian, texels_[texel_index(s.p)]};
}

float EnvironmentMap::pdf(const Vector3& w, bool compensated) const {
  const Point2 uv = to_image(w);
  const float jacobian = solid_angle_jacobian(uv);
  if (!(jacobian > 0.0f)) return 0.0f;
  return (compensated ? compensated_ : full_).pdf(uv) / jacobian;
}

float EnvironmentMap::upper_hemisphere_illuminance() const {
  const RgbColorSpace& srgb = RgbColorSpace::srgb();
  double sum = 0.0, total_weight = 0.0;
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const Point2 uv{(float(x) + 0.5f) / float(width_), (float(y) + 0.5f) / float(height_)};
      const float w = layout_ == EnvironmentLayout::equal_area ? 1.0f : std::sin(kPi * uv.y);
      total_weight += w;
      const Vector3 d = to_direction(uv);
      if (d.z <= 0.0f) continue;
      const Rgb& c = texels_[std::size_t(y) * std::size_t(width_) + std::size_t(x)];
      sum += double(w) * srgb.xyz_from_rgb(c).y * d.z;
    }
  }
  return float(4.0 * std::numbers::pi * sum / total_weight);  // each texel: 4π · w / Σw steradians
}

}  // namespace prism
