#include "geometry/bilinear_patch.h"

#include <algorithm>
#include <cmath>

namespace prism {
namespace {

template <typename T>
T bilerp(const T& a00, const T& a10, const T& a01, const T& a11, float u, float v) {
  const float w00 = (1 - u) * (1 - v), w10 = u * (1 - v), w01 = (1 - u) * v, w11 = u * v;
  T r;
  for (int i = 0; i < 3; ++i) r[i] = w00 * a00[i] + w10 * a10[i] + w01 * a01[i] + w11 * a11[i];
  return r;
}

}  // namespace

int bilinear_patch_grid_size(const Point3& p00, const Point3& p10, const Point3& p01, const Point3& p11) {
  const float size = std::max({distance(p00, p10), distance(p00, p01), distance(p11, p10), distance(p11, p01),
                               distance(p00, p11), distance(p10, p01)});
  if (!(size > 0.0f)) return 1;
  const Vector3 twist = (p00 - p10) - (p01 - p11);
  // Coplanar corners: the volume they span is negligible against size³.
  const float volume = std::abs(dot(p10 - p00, cross(p01 - p00, p11 - p00)));
  if (volume <= 1e-6f * size * size * size) return 1;
  const float tolerance = 1e-3f * size;
  const float n = std::ceil(std::sqrt(length(twist) / (4.0f * tolerance)));
  return std::clamp(int(n), 2, 64);
}

BilinearTessellation tessellate_bilinear_mesh(const std::vector<Point3>& p, const std::vector<int>& indices,
                                              const std::vector<Normal3>& n, const std::vector<Point2>& uv) {
  BilinearTessellation out;
  for (std::size_t patch = 0; 4 * patch + 3 < indices.size(); ++patch) {
    const int* c = &indices[4 * patch];
    const Point3 &p00 = p[std::size_t(c[0])], &p10 = p[std::size_t(c[1])], &p01 = p[std::size_t(c[2])],
                 &p11 = p[std::size_t(c[3])];
    const int g = bilinear_patch_grid_size(p00, p10, p01, p11);
    const int base = int(out.p.size());
    for (int j = 0; j <= g; ++j)
      for (int i = 0; i <= g; ++i) {
        const float u = float(i) / float(g), v = float(j) / float(g);
        out.p.push_back(bilerp(p00, p10, p01, p11, u, v));
        if (!n.empty()) {
          const Normal3 m = bilerp(n[std::size_t(c[0])], n[std::size_t(c[1])], n[std::size_t(c[2])], n[std::size_t(c[3])], u, v);
          out.n.push_back(dot(m, m) > 0.0f ? normalize(m) : m);
        }
        if (uv.empty()) {
          out.uv.push_back({u, v});
        } else {
          const Point2 &a = uv[std::size_t(c[0])], &b = uv[std::size_t(c[1])], &d = uv[std::size_t(c[2])], &e = uv[std::size_t(c[3])];
          const float w00 = (1 - u) * (1 - v), w10 = u * (1 - v), w01 = (1 - u) * v, w11 = u * v;
          out.uv.push_back({w00 * a.x + w10 * b.x + w01 * d.x + w11 * e.x, w00 * a.y + w10 * b.y + w01 * d.y + w11 * e.y});
        }
      }
    // Cell (i, j): corners a = (i, j), b = (i+1, j), d = (i, j+1), e = (i+1, j+1); the triangles
    // (a, b, e) and (a, e, d) wind as ∂p/∂u × ∂p/∂v.
    for (int j = 0; j < g; ++j)
      for (int i = 0; i < g; ++i) {
        const int a = base + j * (g + 1) + i, b = a + 1, d = a + (g + 1), e = d + 1;
        for (const int k : {a, b, e, a, e, d}) out.indices.push_back(k);
      }
  }
  return out;
}

}  // namespace prism
