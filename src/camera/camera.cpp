#include "camera/camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "geometry/sampling.h"

namespace prism {

Camera::Camera(const Transform& camera_from_world, int width, int height)
    : camera_from_world_(camera_from_world), world_from_camera_(camera_from_world.inverse()), width_(width), height_(height) {}

Ray Camera::to_world(const Point3& origin, const Vector3& direction) const {
  return {world_from_camera_(origin), normalize(world_from_camera_(direction))};
}

void Camera::set_motion(const Transform& camera_from_world_end, float start, float end) {
  motion_ = AnimatedTransform(world_from_camera_, camera_from_world_end.inverse());
  motion_start_ = start, motion_end_ = end;
}

Ray Camera::at_time(Ray ray, float time) const {
  ray.time = time;
  if (!motion_.moves()) return ray;
  const float f = motion_end_ > motion_start_ ? (time - motion_start_) / (motion_end_ - motion_start_) : time <= motion_start_ ? 0.0f : 1.0f;
  // Back to camera space by the start key, out again by the camera's transform at that time.
  const Transform world_from_world = motion_.at(std::clamp(f, 0.0f, 1.0f)) * camera_from_world_;
  ray.origin = world_from_world(ray.origin);
  ray.direction = normalize(world_from_world(ray.direction));
  return ray;
}

ProjectiveCamera::ProjectiveCamera(const Transform& camera_from_world, const ProjectiveCameraSettings& settings, int width,
                                   int height)
    : Camera(camera_from_world, width, height), projective_(settings) {
  const float aspect = float(width) / float(height);
  const auto& w = settings.screen_window;
  if (w[0] == 0.0f && w[1] == 0.0f && w[2] == 0.0f && w[3] == 0.0f) {
    if (aspect > 1.0f) screen_x0_ = -aspect, screen_x1_ = aspect, screen_y0_ = -1.0f, screen_y1_ = 1.0f;
    else screen_x0_ = -1.0f, screen_x1_ = 1.0f, screen_y0_ = -1.0f / aspect, screen_y1_ = 1.0f / aspect;
  } else {
    screen_x0_ = w[0], screen_x1_ = w[1], screen_y0_ = w[2], screen_y1_ = w[3];
  }
}

std::array<float, 2> ProjectiveCamera::screen(float raster_x, float raster_y) const {
  return {screen_x0_ + (screen_x1_ - screen_x0_) * raster_x / float(width_),
          screen_y1_ - (screen_y1_ - screen_y0_) * raster_y / float(height_)};
}

void ProjectiveCamera::thin_lens(Point3& origin, Vector3& direction, std::array<float, 2> u_lens) const {
  if (!(projective_.lens_radius > 0.0f)) return;
  // A concentric-disk point on the lens (z = 0); the ray through it meets the pinhole ray at
  // z = focal_distance, t = focal_distance / d.z along the pinhole ray.
  const auto d = sample_uniform_disk_concentric(u_lens);
  const Point3 focus = origin + (projective_.focal_distance / direction.z) * direction;
  origin = Point3(origin.x + projective_.lens_radius * d[0], origin.y + projective_.lens_radius * d[1], 0.0f);
  direction = normalize(focus - origin);
}

PerspectiveCamera::PerspectiveCamera(const Transform& camera_from_world, const PerspectiveCameraSettings& settings,
                                     int width, int height)
    : ProjectiveCamera(camera_from_world, settings, width, height),
      tan_half_fov_(std::tan(settings.fov_degrees * std::numbers::pi_v<float> / 360.0f)) {}

Ray PerspectiveCamera::generate_ray(float raster_x, float raster_y, std::array<float, 2> u_lens) const {
  const auto [sx, sy] = screen(raster_x, raster_y);
  Vector3 direction = normalize(Vector3(sx * tan_half_fov_, sy * tan_half_fov_, 1.0f));
  Point3 origin(0, 0, 0);
  thin_lens(origin, direction, u_lens);
  return to_world(origin, direction);
}

OrthographicCamera::OrthographicCamera(const Transform& camera_from_world, const OrthographicCameraSettings& settings,
                                       int width, int height)
    : ProjectiveCamera(camera_from_world, settings, width, height) {}

Ray OrthographicCamera::generate_ray(float raster_x, float raster_y, std::array<float, 2> u_lens) const {
  const auto [sx, sy] = screen(raster_x, raster_y);
  Point3 origin(sx, sy, 0.0f);
  Vector3 direction(0.0f, 0.0f, 1.0f);
  thin_lens(origin, direction, u_lens);
  return to_world(origin, direction);
}

SphericalCamera::SphericalCamera(const Transform& camera_from_world, SphericalCameraMapping mapping, int width, int height)
    : Camera(camera_from_world, width, height), mapping_(mapping) {}

Ray SphericalCamera::generate_ray(float raster_x, float raster_y, std::array<float, 2>) const {
  const Point2 uv{raster_x / float(width_), raster_y / float(height_)};
  Vector3 d;
  if (mapping_ == SphericalCameraMapping::equal_area) {
    d = equal_area_square_to_sphere(wrap_equal_area_square(uv));
  } else {
    constexpr float pi = std::numbers::pi_v<float>;
    const float theta = pi * uv.y, phi = 2.0f * pi * uv.x;
    d = Vector3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
  }
  return to_world(Point3(0, 0, 0), Vector3(d.x, d.z, d.y));
}

}  // namespace prism
