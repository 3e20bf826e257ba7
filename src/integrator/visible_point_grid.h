#pragma once
// The hash grid sppm and ppm gather photons into visible points with.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "geometry/vector.h"
#include "integrator/eye_path.h"

namespace prism {

// A hash grid over visible points, rebuilt per eye pass in O(points), in parallel: every point is
// listed in each cell its sphere of radius r overlaps (cells are 2·r_max wide, so at most 8). The
// distance test reads a compact copy of the points' positions and r² (16 bytes each,
// cache-resident), so that only the points within their radius are loaded whole. The order of a
// cell's points depends on the threads; nothing that sums over a point's photons does.
class VisiblePointGrid {
 public:
  template <typename RadiusOf>
  void build(const std::vector<VisiblePoint>& points, const std::vector<int>& alive, RadiusOf&& radius_of) {
    spheres_.resize(points.size());
    struct Extent {
      Bounds3 bounds;
      float r_max = 0.0f;
    };
    const Extent extent = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, alive.size(), 4096), Extent{},
        [&](const tbb::blocked_range<std::size_t>& range, Extent e) {
          for (std::size_t k = range.begin(); k < range.end(); ++k) {
            const int i = alive[k];
            const Point3& p = points[std::size_t(i)].p;
            const float r = radius_of(i);
            e.bounds.extend(p), e.r_max = std::max(e.r_max, r);
            spheres_[std::size_t(i)] = {p.x, p.y, p.z, r * r};
          }
          return e;
        },
        [](Extent a, const Extent& b) {
          if (!b.bounds.empty()) a.bounds.extend(b.bounds.min), a.bounds.extend(b.bounds.max);
          a.r_max = std::max(a.r_max, b.r_max);
          return a;
        });
    bounds_ = extent.bounds;
    const float r_max = extent.r_max;
    cell_ = 2.0f * std::max(r_max, 1e-6f);
    reach_min_ = bounds_.min - Vector3(r_max, r_max, r_max), reach_max_ = bounds_.max + Vector3(r_max, r_max, r_max);
    const std::size_t table = std::max<std::size_t>(64, std::bit_ceil(2 * alive.size() + 1));
    mask_ = table - 1;
    start_.assign(table + 1, 0);
    // Two sweeps over the points' cells: count per slot, then fill. A point whose cells share a
    // slot (a hash collision) is listed there once, or photons would count it twice.
    const auto for_each_cell = [&](auto&& f) {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, alive.size(), 4096), [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t k = range.begin(); k < range.end(); ++k) {
          const int i = alive[k];
          const Sphere& s = spheres_[std::size_t(i)];
          const float r = std::sqrt(s.radius_squared);
          const auto lo = cell_of({s.x - r, s.y - r, s.z - r}), hi = cell_of({s.x + r, s.y + r, s.z + r});
          std::array<std::size_t, 27> slots;  // 8, or up to 27 when rounding widens the span
          int used = 0;
          for (int z = lo[2]; z <= hi[2]; ++z)
            for (int y = lo[1]; y <= hi[1]; ++y)
              for (int x = lo[0]; x <= hi[0]; ++x) {
                const std::size_t slot = hash(x, y, z);
                if (std::find(slots.begin(), slots.begin() + used, slot) != slots.begin() + used) continue;
                slots[std::size_t(used++)] = slot;
                f(slot, i);
              }
        }
      });
    };
    const auto add = [](std::size_t& counter) { return std::atomic_ref<std::size_t>(counter).fetch_add(1, std::memory_order_relaxed); };
    for_each_cell([&](std::size_t slot, int) { add(start_[slot + 1]); });
    for (std::size_t s = 1; s <= table; ++s) start_[s] += start_[s - 1];
    items_.resize(start_[table]);
    fill_.assign(start_.begin(), start_.end() - 1);
    for_each_cell([&](std::size_t slot, int i) { items_[add(fill_[slot])] = std::uint32_t(i); });
  }

  std::size_t bytes() const {
    return start_.capacity() * sizeof(start_[0]) + items_.capacity() * sizeof(items_[0]) + fill_.capacity() * sizeof(fill_[0]) +
           spheres_.capacity() * sizeof(Sphere);
  }

  // Calls f(index) for the points within their radius of p.
  template <typename F>
  void for_each_within(const Point3& p, F&& f) const {
    if (items_.empty()) return;
    // Away from every point (and so outside the cells' integer range): nothing to find.
    if (!(p.x >= reach_min_.x && p.y >= reach_min_.y && p.z >= reach_min_.z && p.x <= reach_max_.x &&
          p.y <= reach_max_.y && p.z <= reach_max_.z))
      return;
    const auto c = cell_of(p);
    const std::size_t h = hash(c[0], c[1], c[2]);
    for (std::size_t k = start_[h]; k < start_[h + 1]; ++k) {
      const Sphere& s = spheres_[items_[k]];
      const float dx = s.x - p.x, dy = s.y - p.y, dz = s.z - p.z;
      if (dx * dx + dy * dy + dz * dz <= s.radius_squared) f(int(items_[k]));
    }
  }

 private:
  struct Sphere {
    float x, y, z, radius_squared;
  };
  std::array<int, 3> cell_of(const Point3& p) const {
    // ⌊v⌋ by truncation and a correction: std::floor is a library call on baseline x86-64. v is
    // clamped into the int range first (a scene vast against its radius): the clamp is monotonic,
    // so a point's cells and a photon's cell still agree, and the distance test stays exact.
    const auto floor_int = [](float v) {
      v = std::clamp(v, -1073741824.0f, 1073741824.0f);
      const int i = int(v);
      return float(i) > v ? i - 1 : i;
    };
    const float inverse = 1.0f / cell_;
    return {floor_int((p.x - bounds_.min.x) * inverse), floor_int((p.y - bounds_.min.y) * inverse),
            floor_int((p.z - bounds_.min.z) * inverse)};
  }
  std::size_t hash(int x, int y, int z) const {
    return (std::size_t(std::uint32_t(x) * 73856093u ^ std::uint32_t(y) * 19349663u ^ std::uint32_t(z) * 83492791u)) & mask_;
  }
  Bounds3 bounds_;
  Point3 reach_min_, reach_max_;  // the bounds grown by the largest radius
  float cell_ = 1.0f;
  std::size_t mask_ = 0;
  std::vector<std::size_t> start_;    // per slot, its first item (64-bit: up to 8 items per point)
  std::vector<std::uint32_t> items_;  // point indices
  std::vector<std::size_t> fill_;     // scratch of build(), a member to keep its memory across passes
  std::vector<Sphere> spheres_;  // by visible point index
};

}  // namespace prism
