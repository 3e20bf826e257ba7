#pragma once
// The local shading frame in which BSDFs are evaluated: an orthonormal, right-handed basis
// (s, t, n) with the shading normal n as +z, so that cos θ of a local direction is its z.
#include "geometry/vector.h"

namespace prism {

struct ShadingFrame {
  Vector3 s, t, n;

  // The frame around a (not necessarily unit) normal; s and t from coordinate_system().
  static ShadingFrame from_normal(const Normal3& normal) {
    ShadingFrame f;
    f.n = normalize(to_vector(normal));
    coordinate_system(f.n, f.s, f.t);
    return f;
  }
  // The frame whose axes are the world's: local and world directions coincide.
  static ShadingFrame identity() { return {{1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}}; }
  // World → local (n becomes +z).
  Vector3 to_local(const Vector3& v) const { return {dot(v, s), dot(v, t), dot(v, n)}; }
  // Local → world.
  Vector3 from_local(const Vector3& v) const { return v.x * s + v.y * t + v.z * n; }
};

}  // namespace prism
