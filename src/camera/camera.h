#pragma once
// The cameras of pbrt-v4's scene format. Camera space looks down +z with +y up and +x to the
// right of the image; raster (0, 0) is the top left corner of the full-resolution image (a crop
// window or pixel bounds select part of it; the film holds only that part).
//
// A Camera maps a raster position and a lens sample to a world-space ray, one virtual call per
// camera ray.
#include <array>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/animated_transform.h"
#include "geometry/transform.h"

namespace prism {

// What perspective and orthographic projections share: the screen window (all zero: [−a, a] ×
// [−1, 1] for aspect a ≥ 1, else [−1, 1] × [−1/a, 1/a]) and the thin lens.
struct ProjectiveCameraSettings {
  float lens_radius = 0.0f;
  float focal_distance = 1e6f;
  std::array<float, 4> screen_window{0, 0, 0, 0};  // x0 x1 y0 y1
};

struct PerspectiveCameraSettings : ProjectiveCameraSettings {
  float fov_degrees = 90.0f;  // spans the shorter image axis
};

using OrthographicCameraSettings = ProjectiveCameraSettings;

enum class SphericalCameraMapping { equal_area, equirectangular };

class Camera {
 public:
  Camera(const Transform& camera_from_world, int width, int height);
  virtual ~Camera() = default;
  // A world-space ray through raster position (x, y) (continuous pixel coordinates of the full
  // image), with u_lens choosing the point on the lens. The direction is unit length.
  virtual Ray generate_ray(float raster_x, float raster_y, std::array<float, 2> u_lens) const = 0;
  // generate_ray()'s ray and the weight its radiance is multiplied by (pbrt-v4's CameraRay
  // weight): 1 but for the realistic camera, whose rays carry the film's irradiance factor and
  // can be blocked by the lens (weight 0: the sample is black but still counts).
  virtual float generate_ray_weighted(float raster_x, float raster_y, std::array<float, 2> u_lens, Ray& ray) const {
    ray = generate_ray(raster_x, raster_y, u_lens);
    return 1.0f;
  }
  const Transform& camera_from_world() const { return camera_from_world_; }
  const Transform& world_from_camera() const { return world_from_camera_; }
  int width() const { return width_; }
  int height() const { return height_; }
  // The shutter (pbrt-v4's "shutteropen", "shutterclose"): ray times are uniform over it.
  void set_shutter(float open, float close) { shutter_open_ = open, shutter_close_ = close; }
  float sample_time(float u) const { return std::lerp(shutter_open_, shutter_close_, u); }
  // A camera that moves: `camera_from_world_end` holds at the end of the transform times
  // [start, end], the constructor's transform at their start.
  void set_motion(const Transform& camera_from_world_end, float start, float end);
  bool moves() const { return motion_.moves(); }
  // generate_ray()'s ray, at `time` (moved with the camera when it moves).
  Ray at_time(Ray ray, float time) const;

 protected:
  Ray to_world(const Point3& origin, const Vector3& direction) const;
  Transform camera_from_world_, world_from_camera_;
  int width_, height_;
  float shutter_open_ = 0.0f, shutter_close_ = 1.0f;
  AnimatedTransform motion_{Transform()};  // world from camera over the transform times
  float motion_start_ = 0.0f, motion_end_ = 1.0f;
};

// Screen space of the projective cameras: raster → screen window.
class ProjectiveCamera : public Camera {
 public:
  ProjectiveCamera(const Transform& camera_from_world, const ProjectiveCameraSettings& settings, int width, int height);

 protected:
  // The screen-window point of a raster position (y flips: raster rows go down, screen y up).
  std::array<float, 2> screen(float raster_x, float raster_y) const;
  // Refocuses a camera-space ray (origin, unit direction) through a point on the thin lens so
  // that it meets the plane z = focal_distance where the pinhole ray did.
  void thin_lens(Point3& origin, Vector3& direction, std::array<float, 2> u_lens) const;
  ProjectiveCameraSettings projective_;
  float screen_x0_, screen_x1_, screen_y0_, screen_y1_;
};

class PerspectiveCamera : public ProjectiveCamera {
 public:
  PerspectiveCamera(const Transform& camera_from_world, const PerspectiveCameraSettings& settings, int width, int height);
  Ray generate_ray(float raster_x, float raster_y, std::array<float, 2> u_lens) const override;

 private:
  float tan_half_fov_;
};

// Parallel rays along +z from the screen-window point on the plane z = 0.
class OrthographicCamera : public ProjectiveCamera {
 public:
  OrthographicCamera(const Transform& camera_from_world, const OrthographicCameraSettings& settings, int width, int height);
  Ray generate_ray(float raster_x, float raster_y, std::array<float, 2> u_lens) const override;
};

// Every direction from the camera's origin: the image's (u, v) = raster / resolution maps to the
// sphere by Clarberg's equal-area octahedral map (equal_area_square_to_sphere; pbrt-v4's default)
// or by latitude-longitude (θ = πv from +z, φ = 2πu), and camera-space (x, y, z) become
// (x, z, y), so that +y (up) is the map's pole, as pbrt-v4 does.
class SphericalCamera : public Camera {
 public:
  SphericalCamera(const Transform& camera_from_world, SphericalCameraMapping mapping, int width, int height);
  Ray generate_ray(float raster_x, float raster_y, std::array<float, 2> u_lens) const override;
  SphericalCameraMapping mapping() const { return mapping_; }

 private:
  SphericalCameraMapping mapping_;
};

// One row of a lens description: a spherical interface (or the aperture stop, radius 0), in
// millimetres as in the file, from the scene side to the film side.
struct LensElement {
  float radius = 0.0f;     // of curvature; > 0: centre on the film side; 0: the aperture stop
  float thickness = 0.0f;  // along the axis to the next interface (the last: to the film)
  float eta = 1.0f;        // index of refraction behind the interface (film side); 0 means air
  float aperture = 0.0f;   // diameter
};
// Reads a lens description file: whitespace-separated numbers, '#' to the end of a line is a
// comment, four numbers a row. Bad input is an InputError naming the file and line.
std::vector<LensElement> read_lens_file(const std::filesystem::path& path);

struct RealisticCameraSettings {
  std::vector<LensElement> elements;
  float aperture_diameter_mm = 1.0f;  // the stop's, clamped to the file's
  float focus_distance = 10.0f;       // metres, from the film plane
  float film_diagonal_mm = 35.0f;
};

// pbrt-v4's RealisticCamera (PBR 4th ed., Sec. 5.3): the film at z = 0 of camera space, the lens
// system in front of it along +z, in metres (the file's millimetres × 0.001). Rays go from a film
// point to a point sampled in the exit pupil's bounds for that film radius and are refracted
// through the elements; a ray that leaves an element's aperture is lost.
class RealisticCamera : public Camera {
 public:
  // Throws InputError (without a location) when the lens cannot be focused at the distance.
  RealisticCamera(const Transform& camera_from_world, const RealisticCameraSettings& settings, int width, int height);
  Ray generate_ray(float raster_x, float raster_y, std::array<float, 2> u_lens) const override;
  float generate_ray_weighted(float raster_x, float raster_y, std::array<float, 2> u_lens, Ray& ray) const override;

  // The paraxial thick lens (Sec. 5.3.3), camera-space z: the principal planes on the scene
  // side (front) and the film side (rear), and the effective focal length.
  struct ThickLens {
    double front_principal_z, rear_principal_z, focal_length;
  };
  ThickLens thick_lens() const;
  // Camera-space rays through the lens system: from the film side out to the scene, or from the
  // scene in to the film side. Empty when blocked (an aperture, a miss, total reflection).
  std::optional<Ray> trace_from_film(const Point3& origin, const Vector3& direction) const;
  std::optional<Ray> trace_from_scene(const Point3& origin, const Vector3& direction) const;
  float rear_z() const { return float(elements_.back().thickness); }  // the rear element's vertex
  float front_z() const;
  bool aperture_clamped() const { return aperture_clamped_; }
  // The film point (camera space, z = 0) of a raster position; the image is inverted by the lens.
  Point3 film_point(float raster_x, float raster_y) const;
  // The exit pupil's bounds (x0, y0, x1, y1) on the plane of the rear element for film points at
  // radius r, in the frame where the film point lies on +x.
  std::array<float, 4> pupil_bounds(float film_radius) const;

 private:
  struct Element {
    double radius, thickness, eta, aperture_radius;
  };
  std::array<float, 4> bound_exit_pupil(double r0, double r1) const;
  std::vector<Element> elements_;
  double film_width_, film_height_;
  std::vector<std::array<float, 4>> pupil_;  // per radius interval, 64 over half the diagonal
  bool aperture_clamped_ = false;
};

}  // namespace prism
