#include "texture/mapping.h"

#include <cmath>
#include <numbers>

namespace prism {
namespace {
constexpr float kPi = std::numbers::pi_v<float>;
}

Point2 SphericalMapping::map(const TextureContext& c) const {
  const Vector3 d = to_vector(texture_from_render(c.p));
  const float len = length(d);
  if (!(len > 0.0f)) return {0.0f, 0.0f};
  const Vector3 w = d / len;
  float phi = std::atan2(w.y, w.x);
  if (phi < 0.0f) phi += 2.0f * kPi;
  return {std::acos(std::clamp(w.z, -1.0f, 1.0f)) / kPi, phi / (2.0f * kPi)};
}

Point2 CylindricalMapping::map(const TextureContext& c) const {
  const Point3 p = texture_from_render(c.p);
  return {(kPi + std::atan2(p.y, p.x)) / (2.0f * kPi), p.z};
}

Point2 PlanarMapping::map(const TextureContext& c) const {
  const Vector3 p = to_vector(texture_from_render(c.p));
  return {ds + dot(p, vs), dt + dot(p, vt)};
}

}  // namespace prism
