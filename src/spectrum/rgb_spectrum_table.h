#pragma once
// RGB → spectrum on the hot path: a precomputed table of Jakob–Hanika sigmoid coefficients
// (Jakob & Hanika 2019, Sec. 4; the layout of pbrt-v4's RGBToSpectrumTable), interpolated per
// lookup, and three small spectrum types built from one RGB value per texel.
//
// Which path is used where:
//  - Constant colours in scene files are upsampled once, at scene load, by the exact solve of
//    rgb_to_spectrum.h (rgb_reflectance_spectrum, rgb_illuminant_spectrum): it has no
//    interpolation error and its cost (well under a millisecond per colour) does not matter there.
//  - Per-texel colours (image textures) go through this table: a lookup and the evaluation at 4
//    wavelengths take tens of ns (bench/spectrum_bench.cpp, BM_RgbTexelToSampledSpectrum), where
//    a solve costs about 25 µs (BM_FitSigmoidPolynomial).
//    The table is fitted by the build (rgb_table_generator.cpp, with the same solver) and its
//    accuracy against the exact solve is measured by tests/spectrum/rgb_spectrum_table_test.cpp
//    and written down in docs/rgb-spectrum-table.md.
// The table is fitted with the CMF integration nodes of the default wavelength range
// (360–830 nm), as the exact solve is; a run that changes the range keeps the table as it is.
//
// Layout (pbrt-v4's): for each of the 3 "largest component" cases, an R×R×R grid over
// z = the largest component and x, y = the next two components (cyclically) divided by z, with
// x, y uniform on [0, 1] and z at smoothstep(smoothstep(k/(R−1))), which crowds nodes near 0
// and 1 where the coefficients change fastest. Each cell holds the 3 polynomial coefficients.
#include <algorithm>
#include <cmath>
#include <vector>

#include "spectrum/color_space.h"
#include "spectrum/sampled_spectrum.h"
#include "spectrum/spectrum.h"

namespace prism {

// The table as the build generates it (generated/rgb_table_srgb.cpp in the build folder):
// `resolution` z nodes and 3·R³ cells of 3 coefficients, ordered
// [largest component][z][y][x][coefficient]; complete says the embedded data has that size.
struct RgbTableData {
  int resolution;
  const float* z_nodes;
  const float* coefficients;
  bool complete;
};
namespace data {
extern const RgbTableData srgb_sigmoid_table;  // sRGB under D65 (the generated source file)
}

class RgbToSpectrumTable {
 public:
  // `cs` is the colour space the table was fitted for (its white normalises the illuminant).
  RgbToSpectrumTable(const RgbTableData& data, const RgbColorSpace& cs);

  static const RgbToSpectrumTable& srgb();

  // The coefficients whose spectrum reflects `rgb` under the colour space's white; components are
  // clamped to [0, 1] (NaN counts as 0). Greys get the exact constant spectrum, as in pbrt-v4.
  spectra::SigmoidPolynomial operator()(const Rgb& rgb) const {
    const float v[3] = {unit_clamp(rgb.r), unit_clamp(rgb.g), unit_clamp(rgb.b)};
    if (v[0] == v[1] && v[1] == v[2]) return constant(v[0]);
    // The largest component (of equals the later one, as pbrt-v4), by arithmetic rather than
    // branches: which component is largest changes unpredictably from texel to texel.
    const int max01 = int(!(v[0] > v[1]));
    const int maxc = 2 + (max01 - 2) * int(v[max01] > v[2]);
    static constexpr int kNext[3] = {1, 2, 0}, kAfterNext[3] = {2, 0, 1};
    const float z = v[maxc];  // > 0: the components differ and none is negative
    const int R = resolution_;
    // (R − 1)·v / z rather than v · ((R − 1) / z): the quotient stays finite for any z > 0.
    const float x = float(R - 1) * v[kNext[maxc]] / z, y = float(R - 1) * v[kAfterNext[maxc]] / z;
    const int xi = std::min(int(x), R - 2), yi = std::min(int(y), R - 2);
    // The z interval: the last of nodes 0 … R−2 that is <= z (nodes increase from 0 to 1). A
    // coarse index gives the last node at or below z's bucket; the nodes crowd only near 0, so
    // the walk from there is almost always zero steps (a binary search was six dependent loads).
    int lo = z_bucket_node_[std::min(int(z * float(kZBuckets)), kZBuckets - 1)];
    while (lo < R - 2 && z_nodes_[lo + 1] <= z) ++lo;
    const float dx = x - float(xi), dy = y - float(yi);
    const float dz = (z - z_nodes_[lo]) * inverse_z_steps_[std::size_t(lo)];
    const float* c000 = coefficients_ + cell_index(maxc, lo, yi, xi, R);
    // Strides of one step in x, y, z.
    const int sx = 3, sy = 3 * R, sz = 3 * R * R;
    spectra::SigmoidPolynomial p;
    for (int c = 0; c < 3; ++c) {
      auto lerp = [](float t, float a, float b) { return a + t * (b - a); };
      const float* q = c000 + c;
      const float y0 = lerp(dy, lerp(dx, q[0], q[sx]), lerp(dx, q[sy], q[sy + sx]));
      const float y1 = lerp(dy, lerp(dx, q[sz], q[sz + sx]), lerp(dx, q[sz + sy], q[sz + sy + sx]));
      p.c[std::size_t(c)] = lerp(dz, y0, y1);
    }
    return p;
  }

  int resolution() const { return resolution_; }
  const RgbColorSpace& color_space() const { return *color_space_; }
  // The colour space's illuminant divided by its Y (so that its XYZ has Y = 1), tabulated at 1 nm
  // over the wavelength range: what RgbIlluminantSpectrum multiplies by.
  const spectra::Tabulated& normalized_illuminant() const { return illuminant_; }

  // The k-th of R z nodes: smoothstep(smoothstep(k / (R − 1))), smoothstep(t) = t²(3 − 2t).
  static float z_node(int k, int R) {
    auto smoothstep = [](float t) { return t * t * (3.0f - 2.0f * t); };
    return smoothstep(smoothstep(float(k) / float(R - 1)));
  }
  // Offset of a cell's first coefficient in RgbTableData::coefficients.
  static int cell_index(int maxc, int k, int j, int i, int R) { return (((maxc * R + k) * R + j) * R + i) * 3; }
  // The sigmoid polynomial that is `value` (in [0, 1]) at every wavelength: S(c₂) = value.
  static spectra::SigmoidPolynomial constant(float value) {
    // S(x) = ½ + x / (2√(1 + x²)) = v  ⇔  x = (v − ½) / √(v(1 − v)), ±∞ at 0 and 1.
    if (!(value > 0.0f)) return {{0.0f, 0.0f, -INFINITY}};
    if (!(value < 1.0f)) return {{0.0f, 0.0f, INFINITY}};
    return {{0.0f, 0.0f, (value - 0.5f) / std::sqrt(value * (1.0f - value))}};
  }

 private:
  static float unit_clamp(float v) { return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; }

  int resolution_;
  const float* z_nodes_;
  std::vector<float> inverse_z_steps_;  // 1 / (z_{k+1} − z_k): a multiplication per lookup, not a division
  static constexpr int kZBuckets = 1024;
  std::vector<int> z_bucket_node_;  // per bucket [i, i + 1)/kZBuckets: the last node (≤ R − 2) ≤ i/kZBuckets
  const float* coefficients_;
  const RgbColorSpace* color_space_;
  spectra::Tabulated illuminant_;
};

// A reflectance (albedo) from an RGB, each component clamped to [0, 1]: S(λ) ∈ [0, 1].
class RgbAlbedoSpectrum {
 public:
  explicit RgbAlbedoSpectrum(const Rgb& rgb, const RgbToSpectrumTable& table = RgbToSpectrumTable::srgb())
      : polynomial_(table(rgb)) {}

  float operator()(float lambda_nm) const { return polynomial_(lambda_nm); }
  template <int N>
  SampledSpectrum<N> sample(const SampledWavelengths<N>& wavelengths) const {
    SampledSpectrum<N> s;
    for (int i = 0; i < N; ++i) s[i] = polynomial_(wavelengths.lambda[i]);
    return s;
  }
  const spectra::SigmoidPolynomial& polynomial() const { return polynomial_; }

 private:
  spectra::SigmoidPolynomial polynomial_;
};

// Any non-negative RGB (negative components and NaN count as 0): scale · S(λ) with
// scale = 2·max(r, g, b) and S the table's spectrum for rgb / scale, whose largest component is
// then ½, far from the saturated faces (pbrt-v4's RGBUnboundedSpectrum). Its colour under the
// space's white is rgb.
class RgbUnboundedSpectrum {
 public:
  explicit RgbUnboundedSpectrum(const Rgb& rgb, const RgbToSpectrumTable& table = RgbToSpectrumTable::srgb()) {
    auto positive = [](float v) { return v > 0.0f ? v : 0.0f; };
    const Rgb p{positive(rgb.r), positive(rgb.g), positive(rgb.b)};
    const float m = p.max_component();
    scale_ = std::isfinite(m) ? 2.0f * m : 0.0f;
    polynomial_ = scale_ > 0.0f ? table({p.r / scale_, p.g / scale_, p.b / scale_}) : RgbToSpectrumTable::constant(0.0f);
  }

  float operator()(float lambda_nm) const { return scale_ * polynomial_(lambda_nm); }
  template <int N>
  SampledSpectrum<N> sample(const SampledWavelengths<N>& wavelengths) const {
    SampledSpectrum<N> s;
    for (int i = 0; i < N; ++i) s[i] = scale_ * polynomial_(wavelengths.lambda[i]);
    return s;
  }
  float scale() const { return scale_; }
  const spectra::SigmoidPolynomial& polynomial() const { return polynomial_; }

 private:
  float scale_ = 0.0f;
  spectra::SigmoidPolynomial polynomial_;
};

// An emission from an RGB: RgbUnboundedSpectrum × the colour space's illuminant normalised to
// Y = 1, so rgb (1, 1, 1) is the space's white at Y = 1 and the XYZ of the emission is that of
// rgb — the normalisation of rgb_illuminant_spectrum(), which the tests compare it with.
class RgbIlluminantSpectrum {
 public:
  explicit RgbIlluminantSpectrum(const Rgb& rgb, const RgbToSpectrumTable& table = RgbToSpectrumTable::srgb())
      : unbounded_(rgb, table), illuminant_(&table.normalized_illuminant()) {}

  float operator()(float lambda_nm) const { return unbounded_(lambda_nm) * (*illuminant_)(lambda_nm); }
  template <int N>
  SampledSpectrum<N> sample(const SampledWavelengths<N>& wavelengths) const {
    SampledSpectrum<N> s;
    for (int i = 0; i < N; ++i) s[i] = (*this)(wavelengths.lambda[i]);
    return s;
  }
  const RgbUnboundedSpectrum& unbounded() const { return unbounded_; }

 private:
  RgbUnboundedSpectrum unbounded_;
  const spectra::Tabulated* illuminant_;
};

}  // namespace prism
