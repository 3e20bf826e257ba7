#pragma once
#include <cmath>
// CIE 1931 2° colour matching functions and the integration of spectra to XYZ.
// The CMFs are the CIE's 1 nm table over 360–830 nm and zero outside it, whatever the
// wavelength range; integrals run over the range ∩ [360, 830] nm in 1 nm steps.
#include <vector>

#include "spectrum/sampled_spectrum.h"
#include "spectrum/spectrum.h"

namespace prism {

struct Xyz {
  float x = 0.0f, y = 0.0f, z = 0.0f;
  friend Xyz operator+(Xyz a, Xyz b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  friend Xyz operator*(float s, Xyz a) { return {s * a.x, s * a.y, s * a.z}; }
};
inline bool is_finite(const Xyz& c) { return std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z); }

struct Chromaticity {
  float x = 0.0f, y = 0.0f;
};

Chromaticity chromaticity(const Xyz& xyz);
Xyz xyz_from_chromaticity(const Chromaticity& xy, float Y = 1.0f);

inline constexpr float kCmfMinNm = 360.0f;
inline constexpr float kCmfMaxNm = 830.0f;

// x̄(λ), ȳ(λ), z̄(λ), linearly interpolated, zero outside 360–830 nm.
Xyz cie_cmf(float lambda_nm);

// The nodes and weights of the trapezoidal rule, 1 nm apart, over the wavelength range ∩
// [360, 830] nm: every spectral integral against the CMFs uses these.
struct IntegrationNode {
  float lambda_nm;
  float weight;
};
std::vector<IntegrationNode> cmf_integration_nodes();

// ∫ S(λ) (x̄, ȳ, z̄)(λ) dλ; each line contributes power × CMF(λ_line) exactly.
Xyz spectrum_to_xyz(const Spectrum& s);
// The colour of an illuminant, normalised to Y = 1.
Xyz illuminant_to_xyz(const Spectrum& illuminant);
// The colour of light reflected by `reflectance` under `illuminant`, normalised so that a perfect
// white reflector has Y = 1. Lines of the illuminant meet the reflectance at their wavelengths.
Xyz reflectance_to_xyz(const Spectrum& reflectance, const Spectrum& illuminant);

// Monte Carlo estimate of ∫ S(λ) CMF(λ) dλ from N wavelength samples (each value/pdf, averaged).
template <int N>
Xyz sampled_to_xyz(const SampledSpectrum<N>& s, const SampledWavelengths<N>& wavelengths) {
  Xyz sum;
  for (int i = 0; i < N; ++i) {
    if (wavelengths.pdf[i] == 0.0f) continue;
    sum = sum + (s[i] / wavelengths.pdf[i]) * cie_cmf(wavelengths.lambda[i]);
  }
  return (1.0f / float(N)) * sum;
}

}  // namespace prism
