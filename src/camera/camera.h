#pragma once
// The perspective camera of pbrt-v4's scene format: camera space looks down +z with +y up and
// +x to the right of the image; fov spans the shorter image axis; raster (0, 0) is the top left.
#include <array>

#include "geometry/transform.h"

namespace prism {

struct PerspectiveCameraSettings {
  float fov_degrees = 90.0f;
  float lens_radius = 0.0f;
  float focal_distance = 1e6f;
  std::array<float, 4> screen_window{0, 0, 0, 0};  // x0 x1 y0 y1; all zero: derived from the aspect ratio
};

class PerspectiveCamera {
 public:
  PerspectiveCamera(const Transform& camera_from_world, const PerspectiveCameraSettings& settings, int width, int height);
  // A world-space ray through raster position (x, y) (continuous pixel coordinates), with
  // u_lens choosing the point on the lens.
  Ray generate_ray(float raster_x, float raster_y, std::array<float, 2> u_lens) const;

 private:
  Transform world_from_camera_;
  PerspectiveCameraSettings settings_;
  float screen_x0_, screen_x1_, screen_y0_, screen_y1_, tan_half_fov_;
  int width_, height_;
};

}  // namespace prism
