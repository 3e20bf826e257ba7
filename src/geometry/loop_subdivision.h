#pragma once
// Loop subdivision of a triangle mesh (Loop 1987, "Smooth Subdivision Surfaces Based on
// Triangles"), with the rules pbrt-v4's "loopsubdiv" shape uses:
//   - an interior vertex of valence n moves to (1 − nβ) v + β Σ ring, β = 3/16 for n = 3, else 3/(8n);
//   - a boundary vertex to 3/4 v + 1/8 (b₀ + b₁), its two boundary neighbours (the cubic B-spline);
//   - a new vertex on an interior edge (a, b) with opposite vertices c, d: 3/8 (a + b) + 1/8 (c + d);
//     on a boundary edge, (a + b)/2;
// each triangle splitting into four with the same orientation. After the last level every vertex
// is moved to its limit position: interior (1 − nγ) v + γ Σ ring with γ = 1/(n + 3/(8β)) (the
// dominant left eigenvector of the subdivision matrix), boundary 2/3 v + 1/6 (b₀ + b₁) (that of
// the cubic B-spline; pbrt-v4 uses 3/5 and 1/5 there). Normals come from the limit tangents:
// interior S = Σ cos(2πj/n) p_j, T = Σ sin(2πj/n) p_j around the ordered ring; boundary S along
// the boundary, T by Hoppe et al. 1994 ("Piecewise Smooth Surface Reconstruction"), N ∝ S × T,
// oriented to the side of the adjacent faces' winding.
#include <vector>

#include "geometry/vector.h"

namespace prism {

struct SubdividedMesh {
  std::vector<Point3> p;
  std::vector<Normal3> n;    // unit, one per vertex (empty when push_to_limit is false)
  std::vector<int> indices;  // three per triangle
};

// `levels` rounds of subdivision of the triangles `indices` (three per triangle, into p). Vertices
// no triangle uses are dropped; the others keep their order, so vertex i of the input is vertex
// i' of the output with i' its rank among the used ones, and new vertices follow. Throws
// std::invalid_argument for a mesh that is not a manifold (an edge shared by more than two
// triangles, a vertex where two fans meet) or has a degenerate triangle (a repeated vertex).
// push_to_limit false leaves the last level's vertices where the rules put them, without normals
// (to test convergence).
SubdividedMesh loop_subdivide(const std::vector<Point3>& p, const std::vector<int>& indices, int levels,
                              bool push_to_limit = true);

}  // namespace prism
