#include "geometry/animated_transform.h"

#include <algorithm>
#include <cmath>

namespace prism {
namespace {

using Matrix3 = std::array<std::array<double, 3>, 3>;

Matrix3 upper_left(const Matrix4& m) {
  Matrix3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = m.m[i][j];
  return r;
}

double determinant(const Matrix3& a) {
  return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
         a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
}

// The inverse transpose, by cofactors (a is invertible: the caller checks).
Matrix3 inverse_transpose(const Matrix3& a) {
  const double inv_det = 1.0 / determinant(a);
  Matrix3 c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      c[i][j] = (a[i1][j1] * a[i2][j2] - a[i1][j2] * a[i2][j1]) * inv_det;
    }
  return c;
}

Matrix3 multiply(const Matrix3& a, const Matrix3& b) {
  Matrix3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[i][j] += a[i][k] * b[k][j];
  return r;
}

Matrix3 transpose(const Matrix3& a) {
  Matrix3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = a[j][i];
  return r;
}

// A rotation matrix's unit quaternion (x, y, z, w), by the largest of its four candidates.
std::array<double, 4> quaternion_of(const Matrix3& r) {
  const double trace = r[0][0] + r[1][1] + r[2][2];
  std::array<double, 4> q{};
  if (trace > 0.0) {
    const double s = std::sqrt(trace + 1.0) * 2.0;  // 4w
    q = {(r[2][1] - r[1][2]) / s, (r[0][2] - r[2][0]) / s, (r[1][0] - r[0][1]) / s, 0.25 * s};
  } else if (r[0][0] > r[1][1] && r[0][0] > r[2][2]) {
    const double s = std::sqrt(1.0 + r[0][0] - r[1][1] - r[2][2]) * 2.0;  // 4x
    q = {0.25 * s, (r[0][1] + r[1][0]) / s, (r[0][2] + r[2][0]) / s, (r[2][1] - r[1][2]) / s};
  } else if (r[1][1] > r[2][2]) {
    const double s = std::sqrt(1.0 + r[1][1] - r[0][0] - r[2][2]) * 2.0;  // 4y
    q = {(r[0][1] + r[1][0]) / s, 0.25 * s, (r[1][2] + r[2][1]) / s, (r[0][2] - r[2][0]) / s};
  } else {
    const double s = std::sqrt(1.0 + r[2][2] - r[0][0] - r[1][1]) * 2.0;  // 4z
    q = {(r[0][2] + r[2][0]) / s, (r[1][2] + r[2][1]) / s, 0.25 * s, (r[1][0] - r[0][1]) / s};
  }
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& c : q) c /= n;
  return q;
}

Matrix3 rotation_of(const std::array<double, 4>& q) {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  return {{{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
           {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
           {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}}};
}

double dot(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
}

std::array<double, 4> slerp(double f, const std::array<double, 4>& a, const std::array<double, 4>& b) {
  const double c = std::clamp(dot(a, b), -1.0, 1.0);
  std::array<double, 4> q{};
  if (c > 0.9995) {  // nearly parallel: normalised lerp
    for (int i = 0; i < 4; ++i) q[i] = (1 - f) * a[i] + f * b[i];
  } else {
    const double theta = std::acos(c) * f;
    std::array<double, 4> perpendicular{};
    for (int i = 0; i < 4; ++i) perpendicular[i] = b[i] - c * a[i];
    const double n = std::sqrt(dot(perpendicular, perpendicular));
    for (int i = 0; i < 4; ++i) q[i] = a[i] * std::cos(theta) + perpendicular[i] / n * std::sin(theta);
  }
  const double n = std::sqrt(dot(q, q));
  for (double& c2 : q) c2 /= n;
  return q;
}

}  // namespace

AnimatedTransform::Decomposition AnimatedTransform::decompose(const Matrix4& m) {
  Decomposition d;
  d.translation = Vector3(float(m.m[0][3]), float(m.m[1][3]), float(m.m[2][3]));
  const Matrix3 a = upper_left(m);
  Matrix3 r = a;
  if (std::abs(determinant(a)) > 1e-300) {
    // Polar decomposition by averaging R with its inverse transpose until it is orthogonal.
    for (int iteration = 0; iteration < 100; ++iteration) {
      const Matrix3 it = inverse_transpose(r);
      double change = 0.0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          const double next = 0.5 * (r[i][j] + it[i][j]);
          change = std::max(change, std::abs(next - r[i][j]));
          r[i][j] = next;
        }
      if (change < 1e-12) break;
    }
    // A reflection is not a rotation: fold its sign into the scale (−R is a rotation).
    if (determinant(r) < 0.0)
      for (auto& row : r)
        for (double& v : row) v = -v;
  } else {
    r = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};  // singular: all of it is "scale"
  }
  d.rotation = quaternion_of(r);
  d.scale = multiply(transpose(r), a);  // S = R⁻¹ M
  return d;
}

AnimatedTransform::AnimatedTransform(const Transform& start, const Transform& end)
    : start_(start), end_(end), moves_(start.matrix().m != end.matrix().m) {
  if (!moves_) return;
  keys_ = {decompose(start.matrix()), decompose(end.matrix())};
  if (dot(keys_[0].rotation, keys_[1].rotation) < 0.0)  // the shorter way round
    for (double& c : keys_[1].rotation) c = -c;
}

Transform AnimatedTransform::at(float f) const {
  if (!moves_ || f <= 0.0f) return start_;
  if (f >= 1.0f) return end_;
  const Decomposition &a = keys_[0], &b = keys_[1];
  const Matrix3 r = rotation_of(slerp(f, a.rotation, b.rotation));
  Matrix3 s{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) s[i][j] = (1.0 - f) * a.scale[i][j] + f * b.scale[i][j];
  const Matrix3 rs = multiply(r, s);
  Matrix4 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m.m[i][j] = rs[i][j];
  m.m[0][3] = (1.0 - f) * a.translation.x + f * b.translation.x;
  m.m[1][3] = (1.0 - f) * a.translation.y + f * b.translation.y;
  m.m[2][3] = (1.0 - f) * a.translation.z + f * b.translation.z;
  return Transform(m);
}

std::vector<Transform> AnimatedTransform::linear_steps() const {
  if (!moves_) return {start_};
  // The angle turned; a chord of a step's arc of angle α deviates from the arc by 1 − cos(α/2)
  // ≈ α²/8 of the radius, which stays under 10⁻⁴ for α ≤ 0.028 rad.
  const double angle = 2.0 * std::acos(std::clamp(std::abs(dot(keys_[0].rotation, keys_[1].rotation)), 0.0, 1.0));
  const int segments = std::clamp(int(std::ceil(angle / 0.028)), 1, 128);
  std::vector<Transform> steps;
  for (int k = 0; k <= segments; ++k) steps.push_back(at(float(k) / float(segments)));
  return steps;
}

}  // namespace prism
