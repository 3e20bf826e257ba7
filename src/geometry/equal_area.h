#pragma once
// Clarberg's equal-area mapping between the unit square and the unit sphere (P. Clarberg, "Fast
// Equal-Area Mapping of the (Hemi)Sphere using SIMD", JGT 13(3), 2008): the square is folded as
// an octahedron, the upper hemisphere (z > 0) in the inner diamond |u| + |v| < 1 of [-1, 1]², the
// lower one in the four corners. Every texel covers the same solid angle, 4π / (width·height),
// which is why pbrt-v4 stores environment maps this way.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "geometry/vector.h"

namespace prism {

// (u, v) ∈ [0, 1]² → unit direction.
inline Vector3 equal_area_square_to_sphere(Point2 p) {
  const float u = 2.0f * p.x - 1.0f, v = 2.0f * p.y - 1.0f;
  const float au = std::abs(u), av = std::abs(v);
  const float signed_distance = 1.0f - (au + av);  // > 0 inside the diamond: upper hemisphere
  const float r = 1.0f - std::abs(signed_distance);
  const float phi = (r == 0.0f ? 1.0f : (av - au) / r + 1.0f) * (std::numbers::pi_v<float> / 4.0f);
  const float z = std::copysign(1.0f - r * r, signed_distance);
  const float cos_phi = std::copysign(std::cos(phi), u), sin_phi = std::copysign(std::sin(phi), v);
  const float s = r * std::sqrt(std::max(0.0f, 2.0f - r * r));
  return {cos_phi * s, sin_phi * s, z};
}

// Unit direction → (u, v) ∈ [0, 1]², the inverse of equal_area_square_to_sphere.
inline Point2 equal_area_sphere_to_square(const Vector3& d) {
  const float x = std::abs(d.x), y = std::abs(d.y), z = std::abs(d.z);
  const float r = std::sqrt(std::max(0.0f, 1.0f - z));
  const float a = std::max(x, y), b = std::min(x, y);
  float phi = a == 0.0f ? 0.0f : std::atan(b / a) * (2.0f / std::numbers::pi_v<float>);
  if (x < y) phi = 1.0f - phi;
  float v = phi * r, u = r - v;
  if (d.z < 0.0f) {  // the lower hemisphere folds out to the corners
    std::swap(u, v);
    u = 1.0f - u, v = 1.0f - v;
  }
  u = std::copysign(u, d.x), v = std::copysign(v, d.y);
  return {0.5f * (u + 1.0f), 0.5f * (v + 1.0f)};
}

}  // namespace prism
