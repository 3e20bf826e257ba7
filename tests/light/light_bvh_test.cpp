// Next-event estimation's light samplers: the BVH's probabilities are a distribution over the
// lights that its sampling follows, it prefers the lights a point can see, and it never rules
// out a light that reaches the point.
#include "light/light_bvh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <random>

namespace prism {
namespace {

// A one-sided square emitter of side 2 at height y, facing down (−y), centred at (x, y, z).
unsigned add_ceiling_quad(EmbreeScene& scene, float x, float y, float z) {
  TriangleMesh m;
  m.positions = {{x - 1, y, z - 1}, {x + 1, y, z - 1}, {x + 1, y, z + 1}, {x - 1, y, z + 1}};
  m.indices = {0, 1, 2, 0, 2, 3};  // (p1 − p0) × (p2 − p0) points down
  return scene.add_triangle_mesh(std::make_shared<const TriangleMesh>(std::move(m)));
}

struct Lights {
  EmbreeScene scene;
  std::vector<Light> lights;
};

// Three point lights of unequal power, two one-sided quads, a sphere and a uniform sky.
std::unique_ptr<Lights> mixed_lights() {
  auto l = std::make_unique<Lights>();
  const unsigned quad0 = add_ceiling_quad(l->scene, 0, 4, 0), quad1 = add_ceiling_quad(l->scene, 6, 4, 0);
  const unsigned sphere = l->scene.add_sphere({{-5, 1, 2}, 0.5f});
  l->scene.commit();
  l->lights.push_back(PointLight{{1, 1, 1}, Spectrum::constant(1.0f)});
  l->lights.push_back(PointLight{{-3, 2, 5}, Spectrum::constant(10.0f)});
  l->lights.push_back(PointLight{{20, 5, 0}, Spectrum::constant(100.0f)});
  l->lights.push_back(make_area_light(Spectrum::constant(2.0f), false, quad0, l->scene));
  l->lights.push_back(make_area_light(Spectrum::constant(1.0f), false, quad1, l->scene));
  l->lights.push_back(make_area_light(Spectrum::constant(5.0f), false, sphere, l->scene));
  UniformInfiniteLight sky;
  sky.radiance = Spectrum::constant(0.1f);
  l->lights.push_back(sky);
  return l;
}

TEST(LightBvh, ProbabilitiesSumToOneAndSamplingFollowsThem) {
  const auto l = mixed_lights();
  const DirectLightSampler sampler(l->lights, LightSamplerKind::bvh, false);
  const std::vector<std::pair<Point3, Normal3>> points = {
      {{0, 0, 0}, {0, 1, 0}}, {{5, 1, -2}, {0, 0, 1}}, {{-4, 0.5f, 2}, {-1, 0, 0}}, {{10, 3, 3}, {0, 0, 0}}};
  for (const auto& [p, n] : points) {
    double total = 0.0;
    for (std::size_t i = 0; i < l->lights.size(); ++i) total += sampler.probability(i, p, n);
    EXPECT_NEAR(total, 1.0, 1e-5);
    // Sampling on a fine stratified grid of u: each light's share is its probability, and the
    // probability sample() reports is probability()'s.
    constexpr int n_u = 200000;
    std::map<std::size_t, int> count;
    for (int k = 0; k < n_u; ++k) {
      const auto s = sampler.sample((float(k) + 0.5f) / n_u, p, n);
      ASSERT_TRUE(s);
      ++count[s->first];
      ASSERT_NEAR(s->second, sampler.probability(s->first, p, n), 1e-5f * std::max(1.0f, s->second));
    }
    for (std::size_t i = 0; i < l->lights.size(); ++i)
      EXPECT_NEAR(double(count[i]) / n_u, sampler.probability(i, p, n), 1e-3) << "light " << i;
  }
}

TEST(LightBvh, PrefersNearFacingLightsAndRulesOutOnlyUnreachableOnes) {
  const auto l = mixed_lights();
  const DirectLightSampler sampler(l->lights, LightSamplerKind::bvh, false);
  // Under the first quad, facing up: it outweighs the second quad (farther, dimmer) and the
  // far bright point light; the sky keeps pbrt-v4's share 1/(1 + 1).
  const Point3 p(0, 0, 0);
  const Normal3 up(0, 1, 0);
  EXPECT_GT(sampler.probability(3, p, up), sampler.probability(4, p, up));
  EXPECT_GT(sampler.probability(3, p, up), sampler.probability(2, p, up));
  EXPECT_NEAR(sampler.probability(6, p, up), 0.5f, 1e-6f);
  // Above both one-sided quads, they cannot reach the point: never chosen.
  const Point3 above(3, 8, 0);
  EXPECT_EQ(sampler.probability(3, above, up), 0.0f);
  EXPECT_EQ(sampler.probability(4, above, up), 0.0f);
  // Below them, even a point whose normal is tilted away keeps a probability: the bounds are
  // conservative, so no light that reaches a point is ever ruled out.
  EXPECT_GT(sampler.probability(4, {6, 3, 0}, Normal3(1, 0, 0)), 0.0f);
}

TEST(LightBvh, PowerAndUniformIgnoreThePoint) {
  const auto l = mixed_lights();
  const DirectLightSampler power(l->lights, LightSamplerKind::power, false);
  const DirectLightSampler uniform(l->lights, LightSamplerKind::uniform, false);
  const LightSampler by_power(l->lights);
  for (std::size_t i = 0; i < l->lights.size(); ++i) {
    EXPECT_FLOAT_EQ(power.probability(i, {0, 0, 0}, {0, 1, 0}), by_power.probability(i));
    EXPECT_FLOAT_EQ(uniform.probability(i, {0, 0, 0}, {0, 1, 0}), 1.0f / float(l->lights.size()));
  }
  EXPECT_EQ(parse_light_sampler_kind("bvh"), LightSamplerKind::bvh);
  EXPECT_FALSE(parse_light_sampler_kind("exhaustive"));
}

TEST(LightBvh, ConeUnionHoldsBothCones) {
  LightBounds a, b;
  a.phi = b.phi = 1.0f;
  a.bounds.extend({0, 0, 0}), b.bounds.extend({1, 0, 0});
  a.w = {0, 0, 1}, a.cos_theta_o = std::cos(0.2f);
  b.w = normalize(Vector3(1, 0, 1)), b.cos_theta_o = std::cos(0.1f);
  const LightBounds u = union_bounds(a, b);
  // Every direction of either cone lies within the union's cone (checked at the cones' rims).
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> phi(0.0f, 6.2831853f);
  for (const LightBounds* c : {&a, &b}) {
    Vector3 s, t;
    coordinate_system(c->w, s, t);
    const float sin_o = std::sqrt(1.0f - c->cos_theta_o * c->cos_theta_o);
    for (int k = 0; k < 100; ++k) {
      const float f = phi(rng);
      const Vector3 d = normalize(c->cos_theta_o * c->w + sin_o * (std::cos(f) * s + std::sin(f) * t));
      EXPECT_GE(dot(d, u.w), u.cos_theta_o - 1e-5f);
    }
  }
  EXPECT_FLOAT_EQ(u.phi, 2.0f);
}

}  // namespace
}  // namespace prism
