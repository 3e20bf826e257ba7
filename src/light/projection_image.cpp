#include "light/projection_image.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace prism {
namespace {

// pbrt-v4's near plane: directions closer to the light's plane than this emit nothing.
constexpr float kHither = 1e-3f;

}  // namespace

ProjectionImage::ProjectionImage(int width, int height, std::vector<Rgb> texels, float fov_degrees)
    : width_(width), height_(height), texels_(std::move(texels)) {
  const float aspect = float(width) / float(height);
  screen_x_ = aspect > 1.0f ? aspect : 1.0f;
  screen_y_ = aspect > 1.0f ? 1.0f : 1.0f / aspect;
  tan_half_fov_ = std::tan(fov_degrees * std::numbers::pi_v<float> / 360.0f);
  plane_area_ = 4.0f * screen_x_ * screen_y_ * tan_half_fov_ * tan_half_fov_;
  std::vector<float> f(texels_.size());
  double r = 0, g = 0, b = 0;
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const Vector3 w = to_direction({(float(x) + 0.5f) / float(width_), (float(y) + 0.5f) / float(height_)});
      const float cos3 = w.z * w.z * w.z;
      const Rgb& c = texels_[std::size_t(y) * std::size_t(width_) + std::size_t(x)];
      f[std::size_t(y) * std::size_t(width_) + std::size_t(x)] = (c.r + c.g + c.b) / 3.0f * cos3;
      r += double(c.r) * cos3, g += double(c.g) * cos3, b += double(c.b) * cos3;
    }
  }
  const double n = double(texels_.size());
  mean_projected_ = {float(r / n), float(g / n), float(b / n)};
  distribution_ = PiecewiseConstant2D(f, width_, height_);
}

Point2 ProjectionImage::to_image(const Vector3& w) const {
  const float sx = w.x / (w.z * tan_half_fov_), sy = w.y / (w.z * tan_half_fov_);
  return {(sx + screen_x_) / (2.0f * screen_x_), (sy + screen_y_) / (2.0f * screen_y_)};
}

Vector3 ProjectionImage::to_direction(Point2 st) const {
  const float sx = (2.0f * st.x - 1.0f) * screen_x_, sy = (2.0f * st.y - 1.0f) * screen_y_;
  return normalize(Vector3(sx * tan_half_fov_, sy * tan_half_fov_, 1.0f));
}

std::optional<Rgb> ProjectionImage::rgb(const Vector3& w) const {
  if (w.z < kHither) return std::nullopt;
  const Point2 st = to_image(w);
  if (!(st.x >= 0.0f && st.x <= 1.0f && st.y >= 0.0f && st.y <= 1.0f)) return std::nullopt;
  const int x = std::min(int(st.x * float(width_)), width_ - 1), y = std::min(int(st.y * float(height_)), height_ - 1);
  return texels_[std::size_t(y) * std::size_t(width_) + std::size_t(x)];
}

ProjectionImage::DirectionSample ProjectionImage::sample(std::array<float, 2> u) const {
  const PiecewiseConstant2D::Sample s = distribution_.sample(u);
  if (!(s.pdf > 0.0f)) return {};
  const Vector3 w = to_direction(s.p);
  // (s, t) density → per unit area of the slide on z = 1 (÷ plane area) → per steradian (÷ cos³θ).
  const float pdf = s.pdf / (plane_area_ * w.z * w.z * w.z);
  const int x = std::min(int(s.p.x * float(width_)), width_ - 1), y = std::min(int(s.p.y * float(height_)), height_ - 1);
  return {w, pdf, texels_[std::size_t(y) * std::size_t(width_) + std::size_t(x)]};
}

}  // namespace prism
