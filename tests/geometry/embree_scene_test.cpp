#include "geometry/embree_scene.h"

#include <gtest/gtest.h>

#include <random>

#include "geometry/transform.h"

namespace prism {
namespace {

std::shared_ptr<TriangleMesh> quad(const Point3& centre, float half) {
  auto m = std::make_shared<TriangleMesh>();
  m->positions = {centre + Vector3(-half, 0, -half), centre + Vector3(half, 0, -half), centre + Vector3(half, 0, half),
                  centre + Vector3(-half, 0, half)};
  m->indices = {0, 2, 1, 0, 3, 2};  // normal +y
  return m;
}

TEST(EmbreeScene, HitsTrianglesAndSpheres) {
  EmbreeScene scene;
  const unsigned floor = scene.add_triangle_mesh(quad({0, 0, 0}, 1));
  const unsigned ball = scene.add_sphere({{0, 2, 0}, 0.5f});
  scene.commit();
  auto down = scene.intersect({{0.2f, 5, 0.1f}, {0, -1, 0}});
  ASSERT_TRUE(down);
  EXPECT_EQ(down->geometry, ball);
  EXPECT_NEAR(down->t, 3.0f - std::sqrt(0.2f), 1e-5f);
  EXPECT_NEAR(down->ng.y, std::sqrt(1.0f - 0.05f / 0.25f), 1e-4f);
  auto up = scene.intersect({{0.9f, 5, 0.9f}, {0, -1, 0}});
  ASSERT_TRUE(up);
  EXPECT_EQ(up->geometry, floor);
  EXPECT_NEAR(up->ng.y, 1.0f, 1e-6f);
  EXPECT_FALSE(scene.intersect({{3, 5, 0}, {0, -1, 0}}));
  EXPECT_TRUE(scene.occluded({{0, 5, 0}, {0, -1, 0}}, 10.0f));
  EXPECT_FALSE(scene.occluded({{0, 5, 0}, {0, -1, 0}}, 2.0f));
}

// A grid of n × n quads in the y = 0 plane.
std::shared_ptr<TriangleMesh> grid(int n) {
  auto m = std::make_shared<TriangleMesh>();
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m->positions.push_back({float(i) / float(n), 0.0f, float(j) / float(n)});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const auto v = std::uint32_t(j * (n + 1) + i), w = v + std::uint32_t(n + 1);
      m->indices.insert(m->indices.end(), {v, w, v + 1, v + 1, w, w + 1});
    }
  return m;
}

// An error Embree meets inside its C API (here: out of memory, from its memory monitor's limit)
// becomes a C++ exception after the call, with Embree's message, and not a crash.
TEST(EmbreeScene, AnErrorInsideEmbreeIsThrownAfterTheCall) {
  EmbreeScene scene;
  scene.set_memory_limit(64 * 1024);
  try {
    scene.add_triangle_mesh(grid(200));
    scene.commit();
    FAIL() << "a BVH over 80 000 triangles fitted in 64 KiB";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("Embree error 4"), std::string::npos) << e.what();  // RTC_ERROR_OUT_OF_MEMORY
    EXPECT_NE(std::string(e.what()).find("0.00 GiB of memory allowed"), std::string::npos) << e.what();
  }
  // Without the limit, the same scene builds, and its memory is counted.
  EmbreeScene unlimited;
  unlimited.add_triangle_mesh(grid(200));
  unlimited.commit();
  EXPECT_GT(unlimited.embree_peak_bytes(), 64 * 1024);
  EXPECT_TRUE(unlimited.intersect({{0.5f, 1, 0.5f}, {0, -1, 0}}));
}

// Rays spawned off surfaces — grazing, and far from the origin — never hit the surface they
// leave (a plane cannot be hit again; a sphere only from the inside, at its far side).
TEST(EmbreeScene, SpawnedRaysDoNotSelfIntersect) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (const Point3 centre : {Point3(0, 0, 0), Point3(1e4f, -3e4f, 2e4f), Point3(-2e5f, 1e5f, 3e5f)}) {
    EmbreeScene scene;
    const float size = std::max(1.0f, std::abs(centre.x) * 1e-3f);
    scene.add_triangle_mesh(quad(centre, size));
    const unsigned ball = scene.add_sphere({centre + Vector3(0, 3 * size, 0), size});
    scene.commit();
    int self_hits = 0, trials = 0;
    for (int i = 0; i < 20000; ++i) {
      // Hit the plane or the sphere from above at a random point.
      const Point3 from = centre + Vector3(u(rng) * size, 6 * size, u(rng) * size);
      const Point3 aim = centre + Vector3(u(rng) * size * 0.9f, (i % 2) * 3.0f * size, u(rng) * size * 0.9f);
      const auto hit = scene.intersect({from, normalize(aim - from)});
      if (!hit) continue;
      // Leave at a grazing angle (within ~0.05° of the tangent plane), on the outside.
      Vector3 s, t;
      coordinate_system(to_vector(hit->ng), s, t);
      const float phi = 3.14159f * u(rng);
      const Vector3 w = normalize(std::cos(phi) * s + std::sin(phi) * t + 1e-3f * to_vector(hit->ng));
      const auto again = scene.intersect(spawn_ray(*hit, w));
      ++trials;
      if (again && again->geometry == hit->geometry) ++self_hits;
      // And into the sphere: the next hit must be the far side, not the entry point.
      if (hit->geometry == ball) {
        const auto inside = scene.intersect(spawn_ray(*hit, -to_vector(hit->ng)));
        ASSERT_TRUE(inside);
        EXPECT_GT(inside->t, 1.9f * size);
      }
    }
    EXPECT_GT(trials, 10000);
    EXPECT_EQ(self_hits, 0) << "centre " << centre.x;
  }
}

TEST(EmbreeScene, InstancesShareOnePrototype) {
  EmbreeScene scene;
  const int prototype = scene.create_prototype();
  const unsigned floor = scene.add_triangle_mesh(quad({0, 0, 0}, 1), prototype);
  const unsigned ball = scene.add_sphere({{0, 1, 0}, 0.5f}, prototype);
  const int left = scene.add_instance(prototype, Transform::translate({-5, 0, 0}));
  // Rotated 90° about z: the quad's +y normal becomes −x; scaled ×2 non-uniformly in y (the sphere
  // becomes an ellipsoid, intersected exactly in the prototype's space).
  const int right = scene.add_instance(prototype, Transform::translate({5, 0, 0}) * Transform::scale(1, 2, 1));
  scene.commit();
  EXPECT_EQ(scene.shape_count(), 2u) << "no copies per instance";

  const auto a = scene.intersect({{-5.5f, 5, 0.2f}, {0, -1, 0}});
  ASSERT_TRUE(a);
  EXPECT_EQ(a->geometry, floor);
  EXPECT_EQ(a->instance, left);
  EXPECT_NEAR(a->p.x, -5.5f, 1e-5f);
  EXPECT_NEAR(a->t, 5.0f, 1e-5f);
  EXPECT_NEAR(a->ng.y, 1.0f, 1e-6f);

  const auto b = scene.intersect({{5, 10, 0}, {0, -1, 0}});
  ASSERT_TRUE(b);
  EXPECT_EQ(b->geometry, ball);
  EXPECT_EQ(b->instance, right);
  EXPECT_NEAR(b->p.y, 3.0f, 1e-5f);  // top of the stretched sphere: (1 + 0.5)·2
  EXPECT_NEAR(b->ng.y, 1.0f, 1e-5f);
  // Spawned rays off instanced surfaces do not re-hit them.
  const auto again = scene.intersect(spawn_ray(*b, normalize(Vector3(1, 1e-3f, 0))));
  EXPECT_FALSE(again && again->geometry == ball && again->instance == right);
  const Bounds3 bounds = scene.bounds();
  EXPECT_NEAR(bounds.max.y, 3.0f, 1e-5f);
  EXPECT_NEAR(bounds.min.x, -6.0f, 1e-5f);
}

TEST(Transform, ComposesAndInverts) {
  const Transform t = Transform::translate({1, 2, 3}) * Transform::rotate(90, {0, 0, 1}) * Transform::scale(2, 2, 2);
  const Point3 p = t(Point3(1, 0, 0));
  EXPECT_NEAR(p.x, 1.0f, 1e-6f);
  EXPECT_NEAR(p.y, 4.0f, 1e-6f);
  EXPECT_NEAR(p.z, 3.0f, 1e-6f);
  const Point3 back = t.inverse()(p);
  EXPECT_NEAR(back.x, 1.0f, 1e-6f);
  EXPECT_NEAR(back.y, 0.0f, 1e-6f);
  EXPECT_FALSE(t.swaps_handedness());
  EXPECT_TRUE(Transform::scale(-1, 1, 1).swaps_handedness());
  // Normals stay perpendicular to surfaces under non-uniform scale.
  const Transform squash = Transform::scale(1, 4, 1);
  const Vector3 tangent = squash(Vector3(1, 1, 0));
  const Normal3 n = squash(Normal3(1, -1, 0));
  EXPECT_NEAR(dot(n, tangent), 0.0f, 1e-6f);
  // LookAt maps the eye to the origin and the look direction to +z.
  const Transform camera = Transform::look_at({0, 0, -5}, {0, 0, 0}, {0, 1, 0});
  EXPECT_NEAR(camera(Point3(0, 0, 0)).z, 5.0f, 1e-6f);
  // A singular matrix is accepted, with no inverse; products with it have none either.
  const Transform flat(Matrix4{{{{0, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}}});
  EXPECT_FALSE(flat.is_invertible());
  EXPECT_FALSE((camera * flat).is_invertible());
  EXPECT_TRUE(camera.is_invertible());
  EXPECT_FALSE(Transform::scale(1, 0, 1).is_invertible());
}

}  // namespace
}  // namespace prism

namespace prism {
namespace {

// A straight curve along x from −1 to 1 (control points evenly spaced: u is linear in x).
std::shared_ptr<CurveSet> straight_curve(CurveType type, float r0, float r1, Normal3 n = {0, 0, 1}) {
  auto c = std::make_shared<CurveSet>();
  c->type = type;
  c->segments.push_back({Point3(-1, 0, 0), Point3(-1.0f / 3.0f, 0, 0), Point3(1.0f / 3.0f, 0, 0), Point3(1, 0, 0)});
  c->radii.push_back({r0, r1});
  if (type == CurveType::ribbon) c->normals.push_back({n, n});
  return c;
}

TEST(EmbreeSceneCurves, CylinderHitFromTheSideAtTheAnalyticDistance) {
  EmbreeScene scene;
  const unsigned id = scene.add_curves(straight_curve(CurveType::cylinder, 0.5f, 0.5f));
  scene.commit();
  const auto hit = scene.intersect({{0.2f, 5, 0}, {0, -1, 0}});
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->geometry, id);
  EXPECT_NEAR(hit->t, 4.5f, 1e-3f);
  EXPECT_NEAR(hit->ng.y, 1.0f, 1e-3f);  // outward
  EXPECT_NEAR(hit->uv.x, 0.6f, 1e-3f);
  EXPECT_NEAR(hit->dpdu.x, 2.0f, 1e-3f);
  EXPECT_NEAR(length(hit->dpdv), 1.0f, 1e-3f);  // the width at the hit
  EXPECT_NEAR(dot(to_vector(hit->ng), hit->dpdv), 0.0f, 1e-4f);
  // Oblique, off the axis: still on the tube of radius 0.5.
  const auto side = scene.intersect({{0, 0.3f, 5}, {0, 0, -1}});
  ASSERT_TRUE(side);
  EXPECT_NEAR(side->t, 5.0f - 0.4f, 1e-3f);
  EXPECT_NEAR(side->ng.y, 0.6f, 1e-3f);
  EXPECT_NEAR(side->ng.z, 0.8f, 1e-3f);
  EXPECT_FALSE(scene.intersect({{0, 0.6f, 5}, {0, 0, -1}}));
  EXPECT_FALSE(scene.intersect({{1.2f, 0, 5}, {0, 0, -1}}));  // past the end
}

TEST(EmbreeSceneCurves, FlatCurveFacesTheRay) {
  EmbreeScene scene;
  scene.add_curves(straight_curve(CurveType::flat, 0.5f, 0.5f));
  scene.commit();
  const Vector3 d = normalize(Vector3(0, -4, -3));
  const auto hit = scene.intersect({{0.3f, 4, 3}, d});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 5.0f, 1e-3f);  // the ribbon through the axis, square to the ray
  EXPECT_NEAR(hit->ng.x, 0.0f, 1e-4f);
  EXPECT_NEAR(hit->ng.y, 0.8f, 1e-4f);
  EXPECT_NEAR(hit->ng.z, 0.6f, 1e-4f);
  EXPECT_LT(dot(to_vector(hit->ng), d), 0.0f);
  EXPECT_GE(hit->uv.y, 0.0f);
  EXPECT_LE(hit->uv.y, 1.0f);
  // A ray leaving it never finds it again.
  for (const Vector3 w : {Vector3(0, 1, 0), Vector3(0.3f, 0.1f, 0.9f), Vector3(-0.5f, 0.8f, -0.2f), -d, d}) {
    const auto again = scene.intersect(spawn_ray(*hit, normalize(w)));
    EXPECT_FALSE(again) << w.x << " " << w.y << " " << w.z;
  }
}

TEST(EmbreeSceneCurves, RibbonNormalFollowsN) {
  EmbreeScene scene;
  const Normal3 n = normalize(Normal3(0, 1, 1));
  scene.add_curves(straight_curve(CurveType::ribbon, 0.5f, 0.5f, n));
  scene.commit();
  // The ribbon is the plane y = −z near the axis: the ray down z meets it at z = −0.2.
  const auto hit = scene.intersect({{0.1f, 0.2f, 5}, {0, 0, -1}});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 5.2f, 1e-2f);
  EXPECT_NEAR(hit->ng.y, n.y, 1e-2f);
  EXPECT_NEAR(hit->ng.z, n.z, 1e-2f);
  EXPECT_GE(hit->uv.y, 0.0f);
  EXPECT_LE(hit->uv.y, 1.0f);
  // From below the normal still follows N (it does not face the ray).
  const auto below = scene.intersect({{0.1f, -0.2f, -5}, {0, 0, 1}});
  ASSERT_TRUE(below);
  EXPECT_NEAR(below->ng.z, n.z, 1e-2f);
  // Edge-on, past its half width: a miss.
  EXPECT_FALSE(scene.intersect({{0.1f, 0.5f, 5}, {0, 0, -1}}));
}

TEST(EmbreeSceneCurves, RadiusRunsFromTheFirstToTheLastWidth) {
  EmbreeScene scene;
  const unsigned id = scene.add_curves(straight_curve(CurveType::cylinder, 0.5f, 0.25f));
  scene.commit();
  ASSERT_TRUE(scene.curves(id));
  const auto start = scene.intersect({{-0.99f, 5, 0}, {0, -1, 0}});
  const auto end = scene.intersect({{0.99f, 5, 0}, {0, -1, 0}});
  ASSERT_TRUE(start && end);
  EXPECT_NEAR(start->p.y, 0.5f, 5e-3f);
  EXPECT_NEAR(end->p.y, 0.25f, 5e-3f);
}

TEST(EmbreeSceneCurves, CurvesInsideInstances) {
  EmbreeScene scene;
  const int prototype = scene.create_prototype();
  scene.add_curves(straight_curve(CurveType::flat, 0.5f, 0.5f), prototype);
  scene.add_instance(prototype, AnimatedTransform(Transform::translate({0, 0, -2}) * Transform::scale(2, 2, 2),
                                                  Transform::translate({0, 0, -2}) * Transform::scale(2, 2, 2)));
  scene.commit();
  const auto hit = scene.intersect({{1.0f, 0.5f, 5}, {0, 0, -1}});
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->instance, 0);
  EXPECT_NEAR(hit->t, 7.0f, 1e-3f);
  EXPECT_NEAR(hit->p.z, -2.0f, 1e-3f);
  EXPECT_NEAR(hit->ng.z, 1.0f, 1e-4f);
  EXPECT_FALSE(scene.intersect({{1.0f, 1.1f, 5}, {0, 0, -1}}));  // the radius, scaled, is 1
}

// Rays leaving a tube outwards, grazing or not, near the origin or far from it, never hit it
// again at the point they leave.
TEST(EmbreeSceneCurves, SpawnedRaysLeaveCylinderCurves) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (const float offset : {0.0f, 1e3f}) {
    EmbreeScene scene;
    auto c = straight_curve(CurveType::cylinder, 0.05f, 0.05f);
    for (Point3& p : c->segments[0]) p = p + Vector3(offset, offset, 0);
    scene.add_curves(c);
    scene.commit();
    int trials = 0, self_hits = 0;
    for (int i = 0; i < 5000; ++i) {
      const Point3 from(offset + 0.8f * u(rng), offset + 3 * u(rng), 3);
      const auto hit = scene.intersect({from, normalize(Point3(offset + 0.8f * u(rng), offset + 0.04f * u(rng), 0) - from)});
      if (!hit) continue;
      Vector3 s, t;
      coordinate_system(to_vector(hit->ng), s, t);
      const float phi = 3.14159f * u(rng), lift = 1e-3f + 0.999f * std::abs(u(rng));
      const Vector3 w = normalize(std::cos(phi) * s + std::sin(phi) * t + lift * to_vector(hit->ng));
      ++trials;
      if (scene.intersect(spawn_ray(*hit, w))) ++self_hits;
    }
    EXPECT_GT(trials, 1000);
    EXPECT_EQ(self_hits, 0) << "offset " << offset;
  }
}

}  // namespace
}  // namespace prism
