#pragma once
// The light sampler of next-event estimation: which light a shading point asks for a sample.
//
// pbrt-v4's default ("lightsampler" "bvh"): a bounding volume hierarchy over the lights' spatial
// and directional bounds (Conty Estevez & Kulla 2018, "Importance Sampling of Many Lights with
// Adaptive Tree Splitting", in the form of pbrt-v4 Sec. 12.6.3). From the shading point p with
// normal n, each node's importance bounds the light its lights could send to p:
//   φ · cos θ' / d² · cos θ'_i,
// φ the power, d the distance to the bounds' centre (at least half their diagonal's length, as
// pbrt-v4 clamps it), θ' the angle between the lights' emission cone and the direction to p less
// the angle the bounds subtend (zero past the emission's falloff θ_e), θ'_i the same at the
// receiving normal. Descending, a child is chosen in proportion to its importance, so nearby,
// facing lights are chosen far more often than power alone would choose them. Lights without
// bounds (distant and infinite lights) are chosen uniformly with probability
// n_unbounded / (n_unbounded + 1), as pbrt-v4 does.
//
// "power" chooses in proportion to power wherever the point is (prism's photon emission does the
// same), "uniform" with equal probability.
//
// Deliberate differences from pbrt-v4: a prism area light covers a whole shape (pbrt-v4 makes
// one light per triangle), so a mesh light is one leaf whose normal cone bounds all its
// triangles; φ is the light's power over the wavelength range (pbrt-v4 takes the spectrum's
// maximum value, which a line spectrum does not have); the tree splits at the median along the
// longest axis of the lights' centres (pbrt-v4 minimises a surface-area-orientation cost).
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "geometry/vector.h"
#include "light/light.h"

namespace prism {

enum class LightSamplerKind { bvh, power, uniform };
// "bvh", "power" or "uniform"; nullopt otherwise.
std::optional<LightSamplerKind> parse_light_sampler_kind(const std::string& name);
const char* light_sampler_kind_name(LightSamplerKind kind);

// A bound on the light a set of lights emits: where (bounds), how much (phi), and which way
// (the normals within cos_theta_o of w, emitting up to cos_theta_e beyond them).
struct LightBounds {
  Bounds3 bounds;
  Vector3 w{0.0f, 0.0f, 1.0f};
  float phi = 0.0f;
  float cos_theta_o = -1.0f, cos_theta_e = 0.0f;
  bool two_sided = false;
  // The importance at point p with normal n (n zero: no receiving cosine).
  float importance(const Point3& p, const Normal3& n) const;
};
LightBounds union_bounds(const LightBounds& a, const LightBounds& b);
// The light's bounds, or nullopt for lights without a position (distant, infinite) and for
// lights that emit nothing.
std::optional<LightBounds> light_bounds(const Light& light, bool rgb_mode);

class DirectLightSampler {
 public:
  DirectLightSampler(const std::vector<Light>& lights, LightSamplerKind kind, bool rgb_mode);
  // The chosen light's index and probability for the point p with (shading) normal n; nullopt
  // when no light can reach it.
  std::optional<std::pair<std::size_t, float>> sample(float u, const Point3& p, const Normal3& n) const;
  // The probability that sample() chooses light `index` at p, n.
  float probability(std::size_t index, const Point3& p, const Normal3& n) const;
  LightSamplerKind kind() const { return kind_; }

 private:
  struct Node {
    LightBounds bounds;
    std::uint32_t second_child_or_light = 0;  // interior: the second child (the first is next); leaf: the light
    bool leaf = false;
  };
  std::uint32_t build(std::vector<std::pair<std::size_t, LightBounds>>& items, std::size_t begin, std::size_t end,
                      std::uint64_t trail, int depth);
  float unbounded_probability() const;

  LightSamplerKind kind_;
  std::optional<LightSampler> by_weight_;  // power and uniform
  std::vector<std::size_t> unbounded_;     // bvh: the lights without bounds
  std::vector<Node> nodes_;                // bvh: depth first, the root first
  // bvh: per light, the path from the root (bit d: second child at depth d), or kNotInTree, or
  // kUnbounded for the lights chosen apart.
  static constexpr std::uint64_t kNotInTree = ~std::uint64_t(0), kUnbounded = ~std::uint64_t(0) - 1;
  std::vector<std::uint64_t> trail_;
};

}  // namespace prism
