#include "geometry/piecewise_constant.h"

#include <algorithm>
#include <cmath>

namespace prism {

PiecewiseConstant1D::PiecewiseConstant1D(std::span<const float> f) : f_(f.begin(), f.end()) {
  const std::size_t n = f_.size();
  cdf_.assign(n + 1, 0.0f);
  double total = 0.0;
  for (float& v : f_) v = std::abs(v), total += v;
  integral_ = n > 0 ? float(total / double(n)) : 0.0f;
  if (!(total > 0.0)) {  // nothing to prefer: uniform
    std::fill(f_.begin(), f_.end(), 1.0f);
    total = double(n);
  }
  mean_ = n > 0 ? float(total / double(n)) : 0.0f;
  double running = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    running += f_[i];
    cdf_[i + 1] = float(running / total);
  }
  if (n > 0) cdf_[n] = 1.0f;
}

PiecewiseConstant1D::Sample PiecewiseConstant1D::sample(float u) const {
  const std::size_t n = f_.size();
  // The last cell whose CDF start is ≤ u, skipping empty cells.
  std::size_t cell = std::size_t(std::upper_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin());
  cell = std::clamp<std::size_t>(cell, 1, n) - 1;
  while (f_[cell] == 0.0f && cell > 0) --cell;
  while (f_[cell] == 0.0f && cell + 1 < n) ++cell;
  const float width = cdf_[cell + 1] - cdf_[cell];
  const float du = width > 0.0f ? std::clamp((u - cdf_[cell]) / width, 0.0f, 1.0f) : 0.5f;
  const float x = std::min((float(cell) + du) / float(n), 0x1.fffffep-1f);
  return {x, f_[cell] / mean_, cell};
}

float PiecewiseConstant1D::pdf(float x) const {
  const std::size_t n = f_.size();
  if (n == 0 || !(x >= 0.0f && x <= 1.0f)) return 0.0f;
  const std::size_t cell = std::min(std::size_t(x * float(n)), n - 1);
  return f_[cell] / mean_;
}

PiecewiseConstant2D::PiecewiseConstant2D(std::span<const float> f, int width, int height) {
  std::vector<float> row_integrals;
  rows_.reserve(std::size_t(height));
  for (int y = 0; y < height; ++y) {
    rows_.emplace_back(f.subspan(std::size_t(y) * std::size_t(width), std::size_t(width)));
    row_integrals.push_back(rows_.back().integral());
  }
  marginal_ = PiecewiseConstant1D(row_integrals);
}

PiecewiseConstant2D::Sample PiecewiseConstant2D::sample(std::array<float, 2> u) const {
  const PiecewiseConstant1D::Sample v = marginal_.sample(u[1]);
  const PiecewiseConstant1D::Sample s = rows_[v.cell].sample(u[0]);
  return {{s.x, v.x}, s.pdf * v.pdf};
}

float PiecewiseConstant2D::pdf(Point2 p) const {
  const std::size_t n = rows_.size();
  if (n == 0 || !(p.y >= 0.0f && p.y <= 1.0f)) return 0.0f;
  const std::size_t row = std::min(std::size_t(p.y * float(n)), n - 1);
  return marginal_.pdf(p.y) * rows_[row].pdf(p.x);
}

}  // namespace prism
