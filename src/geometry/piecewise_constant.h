#pragma once
// Piecewise-constant distributions over [0, 1] and [0, 1]², sampled by inverting their CDFs:
// what environment maps and tabulated pixel filters are importance-sampled with.
#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "geometry/vector.h"

namespace prism {

// A density proportional to |f| over n equal cells of [0, 1].
class PiecewiseConstant1D {
 public:
  PiecewiseConstant1D() = default;
  // A function that is zero everywhere becomes uniform (integral() stays 0).
  explicit PiecewiseConstant1D(std::span<const float> f);

  struct Sample {
    float x = 0.0f;    // in [0, 1)
    float pdf = 0.0f;  // density over [0, 1]
    std::size_t cell = 0;
  };
  Sample sample(float u) const;
  float pdf(float x) const;
  std::size_t size() const { return f_.size(); }
  // ∫₀¹ |f| (the mean of |f| over the cells).
  float integral() const { return integral_; }

 private:
  std::vector<float> f_;    // |f|, or 1 everywhere when f is zero
  std::vector<float> cdf_;  // n + 1 entries, cdf_[0] = 0, cdf_[n] = 1
  float integral_ = 0.0f;
  float mean_ = 0.0f;  // mean of f_ (equals integral_ unless f was zero)
};

// A density proportional to |f| over a width × height grid of cells of [0, 1]², row y covering
// v ∈ [y/height, (y+1)/height): the marginal over v and the conditional over u in each row.
class PiecewiseConstant2D {
 public:
  PiecewiseConstant2D() = default;
  // f holds height rows of width values.
  PiecewiseConstant2D(std::span<const float> f, int width, int height);

  struct Sample {
    Point2 p;
    float pdf = 0.0f;  // density over [0, 1]²
  };
  Sample sample(std::array<float, 2> u) const;
  float pdf(Point2 p) const;
  float integral() const { return marginal_.integral(); }

 private:
  std::vector<PiecewiseConstant1D> rows_;
  PiecewiseConstant1D marginal_;
};

}  // namespace prism
