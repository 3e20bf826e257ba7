// Camera rays at known raster positions, and the equal-area square ↔ sphere map (round trip,
// area preservation, the folded edges).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "camera/camera.h"
#include "geometry/sampling.h"

namespace prism {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

void expect_vector(const Vector3& a, const Vector3& b, float tolerance = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(a.z, b.z, tolerance);
}
void expect_point(const Point3& a, const Point3& b, float tolerance = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(a.z, b.z, tolerance);
}

TEST(PerspectiveCamera, RaysThroughTheCentreAndTheEdges) {
  PerspectiveCameraSettings s;
  s.fov_degrees = 90.0f;
  const PerspectiveCamera camera(Transform(), s, 200, 100);  // fov spans the shorter axis (y)
  expect_vector(camera.generate_ray(100, 50, {0.5f, 0.5f}).direction, Vector3(0, 0, 1));
  // Top edge, centre column: 45° up. Right edge: screen x = aspect 2 → direction (2, 0, 1).
  expect_vector(camera.generate_ray(100, 0, {0.5f, 0.5f}).direction, normalize(Vector3(0, 1, 1)));
  expect_vector(camera.generate_ray(200, 50, {0.5f, 0.5f}).direction, normalize(Vector3(2, 0, 1)));
  // World space: camera_from_world = LookAt from (0, 0, 5) to the origin looks down −z.
  const Transform look = Transform::look_at(Point3(0, 0, 5), Point3(0, 0, 0), Vector3(0, 1, 0));
  const PerspectiveCamera placed(look, s, 100, 100);
  const Ray r = placed.generate_ray(50, 50, {0.5f, 0.5f});
  expect_point(r.origin, Point3(0, 0, 5));
  expect_vector(r.direction, Vector3(0, 0, -1));
}

TEST(PerspectiveCamera, ThinLensRaysMeetAtTheFocalPlane) {
  PerspectiveCameraSettings s;
  s.lens_radius = 0.5f, s.focal_distance = 4.0f;
  const PerspectiveCamera camera(Transform(), s, 64, 64);
  const Ray pinhole = camera.generate_ray(20, 40, {0.5f, 0.5f});  // the lens centre
  const Point3 focus = pinhole.at(4.0f / pinhole.direction.z);
  for (const auto u : {std::array<float, 2>{0.1f, 0.9f}, {0.8f, 0.3f}}) {
    const Ray r = camera.generate_ray(20, 40, u);
    EXPECT_NEAR(r.origin.z, 0.0f, 1e-6f);
    EXPECT_GT(std::hypot(r.origin.x, r.origin.y), 0.05f);
    expect_point(r.at((4.0f - r.origin.z) / r.direction.z), focus, 1e-4f);
  }
}

TEST(OrthographicCamera, ParallelRaysFromTheScreenWindow) {
  OrthographicCameraSettings s;
  s.screen_window = {-2.0f, 2.0f, -1.0f, 1.0f};
  const OrthographicCamera camera(Transform(), s, 40, 20);
  const Ray centre = camera.generate_ray(20, 10, {0.5f, 0.5f});
  expect_point(centre.origin, Point3(0, 0, 0));
  expect_vector(centre.direction, Vector3(0, 0, 1));
  const Ray corner = camera.generate_ray(0, 0, {0.5f, 0.5f});  // top left: screen (x0, y1)
  expect_point(corner.origin, Point3(-2, 1, 0));
  expect_vector(corner.direction, Vector3(0, 0, 1));
  expect_point(camera.generate_ray(30, 15, {0.5f, 0.5f}).origin, Point3(1, -0.5f, 0));
  // Default window for a 2:1 film: [−2, 2] × [−1, 1], as the perspective camera's.
  const OrthographicCamera by_default(Transform(), {}, 40, 20);
  expect_point(by_default.generate_ray(40, 20, {0.5f, 0.5f}).origin, Point3(2, -1, 0));
  // With a lens, rays leave from around the screen point and converge at the focal distance.
  OrthographicCameraSettings lens = s;
  lens.lens_radius = 0.25f, lens.focal_distance = 3.0f;
  const OrthographicCamera thin(Transform(), lens, 40, 20);
  const Ray r = thin.generate_ray(30, 15, {0.9f, 0.2f});
  expect_point(r.at(3.0f / r.direction.z), Point3(1, -0.5f, 3), 1e-4f);
}

TEST(SphericalCamera, EquirectangularDirections) {
  const SphericalCamera camera(Transform(), SphericalCameraMapping::equirectangular, 400, 200);
  // (u, v) → θ = πv, φ = 2πu, then (x, y, z) → (x, z, y): the image's top row looks along +y.
  expect_vector(camera.generate_ray(123, 0, {}).direction, Vector3(0, 1, 0), 1e-4f);
  expect_vector(camera.generate_ray(77, 200, {}).direction, Vector3(0, -1, 0), 1e-4f);
  expect_vector(camera.generate_ray(0, 100, {}).direction, Vector3(1, 0, 0), 1e-5f);
  expect_vector(camera.generate_ray(100, 100, {}).direction, Vector3(0, 0, 1), 1e-5f);   // φ = π/2 → +y, swapped to +z
  expect_vector(camera.generate_ray(200, 100, {}).direction, Vector3(-1, 0, 0), 1e-5f);
  expect_point(camera.generate_ray(10, 10, {}).origin, Point3(0, 0, 0));
}

TEST(SphericalCamera, EqualAreaDirections) {
  const SphericalCamera camera(Transform(), SphericalCameraMapping::equal_area, 100, 100);
  // The square's centre is the map's +z pole, which becomes camera +y; its corners the −z pole.
  expect_vector(camera.generate_ray(50, 50, {}).direction, Vector3(0, 1, 0));
  expect_vector(camera.generate_ray(0, 0, {}).direction, Vector3(0, -1, 0), 1e-4f);
  // The diamond |u| + |v| = 1 (u, v = 2p − 1) is the map's equator: the middle of the right
  // edge is +x, the middle of the bottom edge +y (camera +z).
  expect_vector(camera.generate_ray(100, 50, {}).direction, Vector3(1, 0, 0), 1e-5f);
  expect_vector(camera.generate_ray(50, 100, {}).direction, Vector3(0, 0, 1), 1e-5f);
  // (0.75, 0.5): r = ½, z = 1 − r² = ¾, at distance r√(2 − r²) from the axis.
  expect_vector(camera.generate_ray(75, 50, {}).direction, Vector3(0.5f * std::sqrt(1.75f), 0.75f, 0.0f), 1e-5f);
}

TEST(EqualAreaMap, RoundTrips) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  for (int i = 0; i < 100000; ++i) {
    const Point2 p{u01(rng), u01(rng)};
    const Vector3 d = equal_area_square_to_sphere(p);
    ASSERT_NEAR(length(d), 1.0f, 1e-5f);
    const Point2 q = equal_area_sphere_to_square(d);
    ASSERT_NEAR(q.x, p.x, 2e-4f) << p.x << " " << p.y;
    ASSERT_NEAR(q.y, p.y, 2e-4f) << p.x << " " << p.y;
    const Vector3 w = normalize(Vector3(u01(rng) - 0.5f, u01(rng) - 0.5f, u01(rng) - 0.5f));
    const Vector3 back = equal_area_square_to_sphere(equal_area_sphere_to_square(w));
    ASSERT_NEAR(dot(back, w), 1.0f, 1e-5f);
  }
}

// Area preservation: the Jacobian |∂d/∂u × ∂d/∂v| is 4π everywhere (by central differences), and
// uniform points on the square fall into the eight octants equally.
TEST(EqualAreaMap, PreservesArea) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u01(0.02f, 0.98f);
  constexpr float h = 1e-3f;
  for (int i = 0; i < 2000; ++i) {
    const Point2 p{u01(rng), u01(rng)};
    if (std::abs(std::abs(2 * p.x - 1) + std::abs(2 * p.y - 1) - 1) < 4 * h) continue;  // the diamond's crease
    if (std::abs(p.x - 0.5f) < 4 * h || std::abs(p.y - 0.5f) < 4 * h) continue;         // the axes' creases
    const Vector3 du = (equal_area_square_to_sphere({p.x + h, p.y}) - equal_area_square_to_sphere({p.x - h, p.y})) / (2 * h);
    const Vector3 dv = (equal_area_square_to_sphere({p.x, p.y + h}) - equal_area_square_to_sphere({p.x, p.y - h})) / (2 * h);
    ASSERT_NEAR(length(cross(du, dv)), 4.0f * kPi, 0.02f * 4.0f * kPi) << p.x << " " << p.y;
  }
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  int octant[8] = {};
  constexpr int n = 800000;
  for (int i = 0; i < n; ++i) {
    const Vector3 d = equal_area_square_to_sphere({u(rng), u(rng)});
    ++octant[(d.x > 0) + 2 * (d.y > 0) + 4 * (d.z > 0)];
  }
  for (const int c : octant) EXPECT_NEAR(c, n / 8.0, 4.0 * std::sqrt(n / 8.0 * 7.0 / 8.0));
  // A spherical cap of height h has solid angle 2πh: its share of the square is h/2.
  int cap = 0;
  for (int i = 0; i < n; ++i) cap += equal_area_square_to_sphere({u(rng), u(rng)}).z > 0.7f;
  EXPECT_NEAR(cap, n * 0.15, 4.0 * std::sqrt(n * 0.15 * 0.85));
}

// Across the square's edges the map continues on the folded square (wrap_equal_area_square), so
// that a pixel filter reaching past the image's edge sees the neighbouring directions.
TEST(EqualAreaMap, WrapIsContinuousAcrossTheEdges) {
  for (const float t : {0.1f, 0.3f, 0.62f, 0.9f}) {
    const float e = 1e-3f;
    const auto near = [&](Point2 inside, Point2 outside) {
      const Vector3 a = equal_area_square_to_sphere(inside), b = equal_area_square_to_sphere(wrap_equal_area_square(outside));
      EXPECT_LT(length(a - b), 0.02f) << inside.x << " " << inside.y;
    };
    near({e, t}, {-e, t});
    near({1 - e, t}, {1 + e, t});
    near({t, e}, {t, -e});
    near({t, 1 - e}, {t, 1 + e});
  }
  // Inside the square, wrapping changes nothing.
  const Point2 p = wrap_equal_area_square({0.3f, 0.8f});
  EXPECT_EQ(p.x, 0.3f);
  EXPECT_EQ(p.y, 0.8f);
}

}  // namespace
}  // namespace prism
