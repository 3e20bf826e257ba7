#pragma once
// pbrt-v4's bilinear patches, as triangles: patch i has corners p₀₀ p₁₀ p₀₁ p₁₁ (indices 4i … 4i+3)
// and p(u, v) = (1−u)(1−v) p₀₀ + u(1−v) p₁₀ + (1−u)v p₀₁ + uv p₁₁, its normal along ∂p/∂u × ∂p/∂v.
// A planar patch becomes two triangles (the same surface; (u, v) then interpolates linearly over
// each triangle rather than bilinearly); a twisted one a grid of n × n cells, n chosen so that the
// triangles stay within 10⁻³ of the patch's size from the surface (the bilinear term uv·(p₀₀ − p₁₀
// − p₀₁ + p₁₁) deviates from a cell's two triangles by at most |twist|·h²/4), at most 64. The
// triangles wind as ∂p/∂u × ∂p/∂v; (u, v), or the given per-vertex uv, and normals are interpolated
// bilinearly at the grid's vertices.
#include <vector>

#include "geometry/vector.h"

namespace prism {

struct BilinearTessellation {
  std::vector<Point3> p;
  std::vector<Normal3> n;    // when normals were given
  std::vector<Point2> uv;    // always: the patch's (u, v), or the given uvs interpolated
  std::vector<int> indices;  // three per triangle
};

// indices: four per patch, all within p; n and uv empty or one per vertex.
BilinearTessellation tessellate_bilinear_mesh(const std::vector<Point3>& p, const std::vector<int>& indices,
                                              const std::vector<Normal3>& n, const std::vector<Point2>& uv);

// The grid size tessellate_bilinear_mesh uses for one patch (1 when it is planar).
int bilinear_patch_grid_size(const Point3& p00, const Point3& p10, const Point3& p01, const Point3& p11);

}  // namespace prism
