#pragma once
// pbrt-v4's bilinear patches: patch i has corners p₀₀ p₁₀ p₀₁ p₁₁ (indices 4i … 4i+3) and
// p(u, v) = (1−u)(1−v) p₀₀ + u(1−v) p₁₀ + (1−u)v p₀₁ + uv p₁₁, its normal along ∂p/∂u × ∂p/∂v.
//
// BilinearMesh is the exact shape: rays meet it analytically (in double precision) and area
// lights sample it uniformly by area. tessellate_bilinear_mesh turns it into triangles, for the
// cases the exact shape does not cover (cut-outs by "alpha"):
// a planar patch becomes two triangles (the same surface; (u, v) then interpolates linearly over
// each triangle rather than bilinearly); a twisted one a grid of n × n cells, n chosen so that the
// triangles stay within 10⁻³ of the patch's size from the surface (the bilinear term uv·(p₀₀ − p₁₀
// − p₀₁ + p₁₁) deviates from a cell's two triangles by at most |twist|·h²/4), at most 64. The
// triangles wind as ∂p/∂u × ∂p/∂v; (u, v), or the given per-vertex uv, and normals are interpolated
// bilinearly at the grid's vertices.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "geometry/vector.h"

namespace prism {

struct SurfaceHit;

// Patches in render (or prototype) space.
struct BilinearMesh {
  std::vector<Point3> positions;
  std::vector<std::uint32_t> indices;  // four per patch: p₀₀ p₁₀ p₀₁ p₁₁
  std::vector<Normal3> normals;        // per vertex, optional (shading normals, bilinearly interpolated)
  std::vector<Point2> uvs;             // per vertex, optional (empty: the patch's own (u, v))
  bool flip_normal = false;            // ReverseOrientation xor a handedness-swapping transform
  std::size_t patch_count() const { return indices.size() / 4; }
};

Bounds3 bilinear_patch_bounds(const BilinearMesh& mesh, std::size_t patch);

// The nearest hit of o + t·d with t in (t_min, t_max) on one patch: t and the patch's (u, v).
// For each u the patch is the segment from p(u, 0) to p(u, 1); the ray meets it where the ray and
// the segment are coplanar, dot(p(u,0) − o, d × (p(u,1) − p(u,0))) = 0, a quadratic in u (as in
// Reshetov 2019, "Cool Patches: A Geometric Approach to Ray/Bilinear Patch Intersections"); v and t
// then follow from the two lines' crossing.
struct BilinearIntersection {
  double t;
  float u, v;
};
std::optional<BilinearIntersection> intersect_bilinear_patch(const BilinearMesh& mesh, std::size_t patch,
                                                             const std::array<double, 3>& o, const std::array<double, 3>& d,
                                                             double t_min, double t_max);

// The hit record at (u, v) of a patch: position with error bound, ng (∂p/∂u × ∂p/∂v, flipped if
// flip_normal; turned to the shading normal's side when there are normals), ns, uv (the
// per-vertex uvs interpolated, or (u, v)) and ∂p/∂u, ∂p/∂v with respect to those uvs.
SurfaceHit bilinear_patch_hit(const BilinearMesh& mesh, std::size_t patch, float u, float v);

// A patch's area ∫∫ |∂p/∂u × ∂p/∂v| du dv (Gauss–Legendre, exact for planar parallelograms and
// within ~1e-7 otherwise: the integrand is the length of an affine function of (u, v)).
double bilinear_patch_area(const BilinearMesh& mesh, std::size_t patch);
// A point uniformly distributed by area on a patch, with the normal a hit there reports. The
// density |∂p/∂u × ∂p/∂v| is sampled by rejection against its maximum, which the corners bound
// (the length of an affine function is convex); after the first candidate, which is u itself,
// further candidates come from a random stream hashed from u.
ShapeSample sample_bilinear_patch(const BilinearMesh& mesh, std::size_t patch, std::array<float, 2> u);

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
