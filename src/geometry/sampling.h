#pragma once
// Warps of uniform samples in [0,1)² to the disk, hemisphere and sphere, shared by the cameras,
// the lights and the BSDFs; the equal-area square ↔ sphere map.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "geometry/vector.h"

namespace prism {

// Shirley & Chiu 1997, "A Low Distortion Map Between Disk and Square": the concentric map of
// [0,1)² onto the unit disk, area preserving.
inline std::array<float, 2> sample_uniform_disk_concentric(std::array<float, 2> u) {
  const float ux = 2.0f * u[0] - 1.0f, uy = 2.0f * u[1] - 1.0f;
  if (ux == 0.0f && uy == 0.0f) return {0.0f, 0.0f};
  constexpr float kPiOver4 = std::numbers::pi_v<float> / 4.0f;
  float r, theta;
  if (std::abs(ux) > std::abs(uy)) {
    r = ux;
    theta = kPiOver4 * (uy / ux);
  } else {
    r = uy;
    theta = 2.0f * kPiOver4 - kPiOver4 * (ux / uy);
  }
  return {r * std::cos(theta), r * std::sin(theta)};
}

// Cosine-weighted direction about +z (Malley's method), pdf cos θ / π.
inline Vector3 sample_cosine_hemisphere(std::array<float, 2> u) {
  const auto d = sample_uniform_disk_concentric(u);
  return {d[0], d[1], std::sqrt(std::max(0.0f, 1.0f - d[0] * d[0] - d[1] * d[1]))};
}

inline constexpr float kUniformSpherePdf = 1.0f / (4.0f * std::numbers::pi_v<float>);

// Uniform direction on the unit sphere: z = 1 − 2u₀, φ = 2πu₁.
inline Vector3 sample_uniform_sphere(std::array<float, 2> u) {
  const float z = 1.0f - 2.0f * u[0], r = std::sqrt(std::max(0.0f, 1.0f - z * z));
  const float phi = 2.0f * std::numbers::pi_v<float> * u[1];
  return {r * std::cos(phi), r * std::sin(phi), z};
}

// Clarberg 2008, "Fast Equal-Area Mapping of the (Hemi)Sphere using SIMD" (JGT 13(3)): the
// octahedral equal-area map of the unit square onto the unit sphere, used by the spherical camera
// and by image-based environment lights. With (u, v) = 2p − 1, the distance from the square's
// centre diamond r = 1 − |1 − |u| − |v||; z = ±(1 − r²) (+ inside the diamond |u| + |v| ≤ 1),
// φ = π/4 · ((|v| − |u|)/r + 1) in the quadrant of (u, v), and the point's distance from the
// axis r·√(2 − r²). Area preserving: a region of the square of area A maps to solid angle 4πA.
inline Vector3 equal_area_square_to_sphere(Point2 p) {
  const float u = 2.0f * p.x - 1.0f, v = 2.0f * p.y - 1.0f;
  const float up = std::abs(u), vp = std::abs(v);
  const float signed_distance = 1.0f - (up + vp);
  const float r = 1.0f - std::abs(signed_distance);
  const float phi = (r == 0.0f ? 1.0f : (vp - up) / r + 1.0f) * (std::numbers::pi_v<float> / 4.0f);
  const float z = std::copysign(1.0f - r * r, signed_distance);
  const float cos_phi = std::copysign(std::cos(phi), u), sin_phi = std::copysign(std::sin(phi), v);
  const float s = r * std::sqrt(std::max(0.0f, 2.0f - r * r));
  return {cos_phi * s, sin_phi * s, z};
}

// The inverse of equal_area_square_to_sphere for a unit vector: r = √(1 − |z|), φ/(π/2) from
// the quadrant's angle, |v| = r·φ/(π/2) and |u| = r − |v| on the upper hemisphere, reflected
// across the diamond's edge, (|u|, |v|) → (1 − |v|, 1 − |u|), on the lower.
inline Point2 equal_area_sphere_to_square(Vector3 d) {
  const float x = std::abs(d.x), y = std::abs(d.y), z = std::abs(d.z);
  const float r = std::sqrt(std::max(0.0f, 1.0f - z));
  const float a = std::max(x, y), b = std::min(x, y);
  float phi = a == 0.0f ? 0.0f : std::atan(b / a) * (2.0f / std::numbers::pi_v<float>);
  if (x < y) phi = 1.0f - phi;
  float v = phi * r, u = r - v;
  if (d.z < 0.0f) {
    const float u0 = u;
    u = 1.0f - v;
    v = 1.0f - u0;
  }
  u = std::copysign(u, d.x);
  v = std::copysign(v, d.y);
  return {0.5f * (u + 1.0f), 0.5f * (v + 1.0f)};
}

// A point outside [0,1]² folded back by the octahedral map's symmetry: crossing an edge of the
// square reflects the other coordinate (the map is continuous across the folded edges), so
// that a filter footprint reaching past the image wraps onto the sphere.
inline Point2 wrap_equal_area_square(Point2 p) {
  if (p.x < 0.0f) p.x = -p.x, p.y = 1.0f - p.y;
  else if (p.x > 1.0f) p.x = 2.0f - p.x, p.y = 1.0f - p.y;
  if (p.y < 0.0f) p.x = 1.0f - p.x, p.y = -p.y;
  else if (p.y > 1.0f) p.x = 1.0f - p.x, p.y = 2.0f - p.y;
  return p;
}

}  // namespace prism
