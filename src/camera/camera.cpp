#include "camera/camera.h"

#include "geometry/sampling.h"

#include <cmath>
#include <numbers>

namespace prism {

PerspectiveCamera::PerspectiveCamera(const Transform& camera_from_world, const PerspectiveCameraSettings& settings,
                                     int width, int height)
    : world_from_camera_(camera_from_world.inverse()), settings_(settings), width_(width), height_(height) {
  const float aspect = float(width) / float(height);
  const auto& w = settings.screen_window;
  if (w[0] == 0.0f && w[1] == 0.0f && w[2] == 0.0f && w[3] == 0.0f) {
    if (aspect > 1.0f) screen_x0_ = -aspect, screen_x1_ = aspect, screen_y0_ = -1.0f, screen_y1_ = 1.0f;
    else screen_x0_ = -1.0f, screen_x1_ = 1.0f, screen_y0_ = -1.0f / aspect, screen_y1_ = 1.0f / aspect;
  } else {
    screen_x0_ = w[0], screen_x1_ = w[1], screen_y0_ = w[2], screen_y1_ = w[3];
  }
  tan_half_fov_ = std::tan(settings.fov_degrees * std::numbers::pi_v<float> / 360.0f);
}

Ray PerspectiveCamera::generate_ray(float raster_x, float raster_y, std::array<float, 2> u_lens) const {
  // Raster → screen (y flips: raster rows go down, screen y goes up) → camera-space direction.
  const float sx = screen_x0_ + (screen_x1_ - screen_x0_) * raster_x / float(width_);
  const float sy = screen_y1_ - (screen_y1_ - screen_y0_) * raster_y / float(height_);
  Vector3 direction = normalize(Vector3(sx * tan_half_fov_, sy * tan_half_fov_, 1.0f));
  Point3 origin(0, 0, 0);
  if (settings_.lens_radius > 0.0f) {
    // Thin lens: a concentric-disk point on the lens, refocused at focal_distance.
    const auto d = sample_uniform_disk_concentric(u_lens);
    const Point3 lens(settings_.lens_radius * d[0], settings_.lens_radius * d[1], 0.0f);
    const Point3 focus = Point3(0, 0, 0) + (settings_.focal_distance / direction.z) * direction;
    origin = lens;
    direction = normalize(focus - lens);
  }
  return {world_from_camera_(origin), normalize(world_from_camera_(direction))};
}

}  // namespace prism
