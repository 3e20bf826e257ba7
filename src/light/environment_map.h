#pragma once
// The image of an image-based infinite light: RGB radiance over the sphere of directions (in the
// light's own space), stored in pbrt-v4's equal-area square layout (geometry/equal_area.h) or
// equirectangular (u = φ/2π, v = θ/π about +z, as pbrt-v3 stored them), looked up at the nearest
// texel as pbrt-v4 does, and importance-sampled by a piecewise-constant density over the image
// that is exactly proportional to the texels' channel mean per solid angle.
//
// Two densities are kept: the full one (photon emission, light sampling without MIS) and the
// MIS-compensated one of Karlík et al. 2019 ("MIS compensation: optimizing sampling techniques
// in multiple importance sampling"), max(0, f − f̄), which pbrt-v4 uses too: where BSDF sampling
// already does well (texels near the mean) light sampling stops spending samples.
#include <array>
#include <memory>
#include <vector>

#include "geometry/piecewise_constant.h"
#include "geometry/vector.h"
#include "spectrum/color_space.h"

namespace prism {

enum class EnvironmentLayout { equal_area, equirectangular };

class EnvironmentMap {
 public:
  // texels: width × height linear RGB, row 0 at the top, all finite and ≥ 0. An equal-area map
  // is square.
  EnvironmentMap(int width, int height, std::vector<Rgb> texels, EnvironmentLayout layout);

  int width() const { return width_; }
  int height() const { return height_; }
  EnvironmentLayout layout() const { return layout_; }

  // The RGB radiance arriving from direction w (light space, unit).
  Rgb rgb(const Vector3& w) const { return texels_[texel_index(to_image(w))]; }

  struct DirectionSample {
    Vector3 w;         // light space, unit: towards the light
    float pdf = 0.0f;  // per unit solid angle
    Rgb rgb;
  };
  DirectionSample sample(std::array<float, 2> u, bool compensated) const;
  float pdf(const Vector3& w, bool compensated) const;

  // Mean RGB radiance over the sphere (per unit solid angle).
  Rgb mean() const { return mean_; }
  // Illuminance at an upward-facing (+z) receiver, as luminance (Y of linear sRGB): ∫ Y(w) cos θ dω
  // over z > 0; pbrt-v4's "illuminance" parameter scales the map to make this its value.
  float upper_hemisphere_illuminance() const;

  Point2 to_image(const Vector3& w) const;
  Vector3 to_direction(Point2 uv) const;

 private:
  std::size_t texel_index(Point2 uv) const;
  // dω/d(u, v) at uv: 4π for the equal-area layout, 2π² sin θ for the equirectangular one.
  float solid_angle_jacobian(Point2 uv) const;

  int width_, height_;
  EnvironmentLayout layout_;
  std::vector<Rgb> texels_;
  PiecewiseConstant2D full_, compensated_;
  Rgb mean_;
};

}  // namespace prism
