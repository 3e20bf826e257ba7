#include "geometry/curves.h"

#include <stdexcept>

namespace prism {
namespace {

Point3 combine(float a, const Point3& p, float b, const Point3& q) {
  return Point3(a * p.x + b * q.x, a * p.y + b * q.y, a * p.z + b * q.z);
}
Point3 combine(float a, const Point3& p, float b, const Point3& q, float c, const Point3& r) {
  return Point3(a * p.x + b * q.x + c * r.x, a * p.y + b * q.y + c * r.y, a * p.z + b * q.z + c * r.z);
}

// Degree elevation of a quadratic Bézier (q0, q1, q2): (q0, (q0 + 2 q1)/3, (2 q1 + q2)/3, q2).
CubicBezier elevate(const Point3& q0, const Point3& q1, const Point3& q2) {
  return {q0, combine(1.0f / 3.0f, q0, 2.0f / 3.0f, q1), combine(2.0f / 3.0f, q1, 1.0f / 3.0f, q2), q2};
}

}  // namespace

std::size_t curve_segment_count(std::size_t point_count, CurveBasis basis, int degree) {
  if (degree != 2 && degree != 3) return 0;
  const std::size_t d = std::size_t(degree);
  if (basis == CurveBasis::bezier) return point_count > d && (point_count - 1) % d == 0 ? (point_count - 1) / d : 0;
  return point_count > d ? point_count - d : 0;
}

// The uniform B-spline to Bézier basis change (e.g. Farin, "Curves and Surfaces for CAGD"):
// cubic p0..p3 → ((p0 + 4p1 + p2)/6, (2p1 + p2)/3, (p1 + 2p2)/3, (p1 + 4p2 + p3)/6); quadratic
// p0..p2 → ((p0 + p1)/2, p1, (p1 + p2)/2), then elevated. pbrt-v4 converts alike.
CubicBezier bezier_segment(const std::vector<Point3>& points, CurveBasis basis, int degree, std::size_t segment) {
  if (segment >= curve_segment_count(points.size(), basis, degree)) throw std::out_of_range("curve segment out of range");
  if (basis == CurveBasis::bezier) {
    const Point3* p = &points[std::size_t(degree) * segment];
    return degree == 3 ? CubicBezier{p[0], p[1], p[2], p[3]} : elevate(p[0], p[1], p[2]);
  }
  const Point3* p = &points[segment];
  if (degree == 2) return elevate(combine(0.5f, p[0], 0.5f, p[1]), p[1], combine(0.5f, p[1], 0.5f, p[2]));
  return {combine(1.0f / 6.0f, p[0], 4.0f / 6.0f, p[1], 1.0f / 6.0f, p[2]), combine(2.0f / 3.0f, p[1], 1.0f / 3.0f, p[2]),
          combine(1.0f / 3.0f, p[1], 2.0f / 3.0f, p[2]), combine(1.0f / 6.0f, p[1], 4.0f / 6.0f, p[2], 1.0f / 6.0f, p[3])};
}

Point3 evaluate_bezier(const CubicBezier& b, float u) {
  const float s = 1.0f - u;
  const float w0 = s * s * s, w1 = 3.0f * s * s * u, w2 = 3.0f * s * u * u, w3 = u * u * u;
  return Point3(w0 * b[0].x + w1 * b[1].x + w2 * b[2].x + w3 * b[3].x, w0 * b[0].y + w1 * b[1].y + w2 * b[2].y + w3 * b[3].y,
                w0 * b[0].z + w1 * b[1].z + w2 * b[2].z + w3 * b[3].z);
}

Vector3 bezier_derivative(const CubicBezier& b, float u) {
  const float s = 1.0f - u;
  return 3.0f * (s * s * (b[1] - b[0]) + 2.0f * s * u * (b[2] - b[1]) + u * u * (b[3] - b[2]));
}

}  // namespace prism
