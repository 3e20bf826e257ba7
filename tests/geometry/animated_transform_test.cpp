// Motion blur's transforms: pbrt-v4's decomposed interpolation between two keys, the matrix
// steps Embree interpolates, and moving instances hit where they are at the ray's time.
#include "geometry/animated_transform.h"

#include <gtest/gtest.h>

#include <cmath>

#include "geometry/embree_scene.h"

namespace prism {
namespace {

void expect_near(const Point3& p, const Point3& expected, float eps = 1e-5f) {
  EXPECT_NEAR(p.x, expected.x, eps);
  EXPECT_NEAR(p.y, expected.y, eps);
  EXPECT_NEAR(p.z, expected.z, eps);
}

TEST(AnimatedTransform, KeysAtTheEndsAndRigidMotionBetween) {
  const Transform start = Transform::translate({1, 0, 0});
  const Transform end = Transform::translate({1, 2, 0}) * Transform::rotate(90, {0, 0, 1}) * Transform::scale(3, 3, 3);
  const AnimatedTransform motion(start, end);
  ASSERT_TRUE(motion.moves());
  expect_near(motion.at(0.0f)(Point3(1, 0, 0)), Point3(2, 0, 0));
  expect_near(motion.at(1.0f)(Point3(1, 0, 0)), Point3(1, 5, 0));
  // Halfway: translation and scale halfway, the rotation 45° (slerp, not a shrinking lerp).
  const Transform half = motion.at(0.5f);
  const Transform expected = Transform::translate({1, 1, 0}) * Transform::rotate(45, {0, 0, 1}) * Transform::scale(2, 2, 2);
  for (const Point3& p : {Point3(1, 0, 0), Point3(0, 1, 0), Point3(0, 0, 1), Point3(-2, 3, 0.5f)})
    expect_near(half(p), expected(p), 1e-4f);
  EXPECT_FALSE(AnimatedTransform(start, start).moves());
}

TEST(AnimatedTransform, ReflectionsAndTheShorterWayRound) {
  // A mirrored key (negative determinant) moves as its rotation part, the sign kept in the scale.
  const Transform start = Transform::scale(-1, 1, 1), end = Transform::translate({0, 0, 4}) * Transform::scale(-1, 1, 1);
  expect_near(AnimatedTransform(start, end).at(0.25f)(Point3(1, 2, 3)), Point3(-1, 2, 4), 1e-5f);
  // From +170° to −170°: through 180°, not back through 0°.
  const AnimatedTransform turn(Transform::rotate(170, {0, 0, 1}), Transform::rotate(-170, {0, 0, 1}));
  expect_near(turn.at(0.5f)(Point3(1, 0, 0)), Point3(-1, 0, 0), 1e-5f);
}

TEST(AnimatedTransform, LinearStepsFollowTheRotation) {
  EXPECT_EQ(AnimatedTransform(Transform(), Transform::translate({5, 0, 0})).linear_steps().size(), 2u);
  const AnimatedTransform spin(Transform(), Transform::rotate(180, {0, 1, 0}));
  const std::vector<Transform> steps = spin.linear_steps();
  ASSERT_GT(steps.size(), 2u);
  ASSERT_LE(steps.size(), 129u);
  // Between steps, the matrices' lerp stays within 10⁻⁴ of the rigid motion.
  double worst = 0.0;
  for (int i = 0; i <= 1000; ++i) {
    const float f = float(i) / 1000.0f, x = f * float(steps.size() - 1);
    const std::size_t k = std::min(std::size_t(x), steps.size() - 2);
    const double g = double(x) - double(k);
    const Point3 a = steps[k](Point3(1, 0, 0)), b = steps[k + 1](Point3(1, 0, 0)), exact = spin.at(f)(Point3(1, 0, 0));
    const double dx = (1 - g) * a.x + g * b.x - exact.x, dz = (1 - g) * a.z + g * b.z - exact.z;
    worst = std::max(worst, std::sqrt(dx * dx + dz * dz));
  }
  EXPECT_LT(worst, 1.2e-4);
}

TEST(EmbreeScene, MovingInstanceIsHitWhereItIsAtTheRayTime) {
  EmbreeScene scene;
  const int prototype = scene.create_prototype();
  const unsigned ball = scene.add_sphere({{2, 0, 0}, 0.5f}, prototype);
  // Turns 90° about z over the transform times [2, 4].
  scene.set_transform_times(2.0f, 4.0f);
  scene.add_instance(prototype, AnimatedTransform(Transform(), Transform::rotate(90, {0, 0, 1})));
  scene.commit();
  ASSERT_TRUE(scene.has_motion());
  const float c = 2.0f * std::sqrt(0.5f);  // the centre at 45°: (√2, √2, 0)
  const auto at = [&](float x, float y, float time) { return scene.intersect({{x, y, 10}, {0, 0, -1}, time}); };
  const auto halfway = at(c, c, 3.0f);
  ASSERT_TRUE(halfway);
  EXPECT_EQ(halfway->geometry, ball);
  EXPECT_NEAR(halfway->t, 9.5f, 1e-4f);
  EXPECT_NEAR(halfway->ng.z, 1.0f, 1e-4f);
  EXPECT_EQ(halfway->time, 3.0f);
  EXPECT_FALSE(at(2, 0, 3.0f));
  EXPECT_FALSE(at(1, 1, 3.0f)) << "the matrices' lerp, not the rotation";
  // Before and after the transform times: the keys.
  EXPECT_TRUE(at(2, 0, 0.0f));
  EXPECT_TRUE(at(0, 2, 9.0f));
  EXPECT_FALSE(at(0, 2, 2.0f));
  // The bounds hold the whole sweep.
  EXPECT_GE(scene.bounds().max.y, 2.5f);
  EXPECT_GE(scene.bounds().max.x, 2.5f);
  // A ray spawned from the moving surface at its time does not hit it again.
  const auto again = scene.intersect(spawn_ray(*halfway, {0, 0, 1}));
  EXPECT_FALSE(again);
}

}  // namespace
}  // namespace prism
