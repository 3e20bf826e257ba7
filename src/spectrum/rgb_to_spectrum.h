#pragma once
// RGB → spectrum upsampling (Jakob & Hanika 2019, "A Low-Dimensional Function Space for
// Efficient Spectral Upsampling"): a reflectance is the sigmoid of a quadratic in λ, whose three
// coefficients are solved so that its colour under the colour space's white is the given RGB.
//
// prism solves each constant RGB value of a scene exactly when the scene is loaded (Newton from
// grey with continuation; well under a millisecond): the direct solve has no table interpolation
// error. Colours that change per texel use the precomputed coefficient table of
// rgb_spectrum_table.h instead, which the build fits with this same solver.
#include "spectrum/color_space.h"
#include "spectrum/spectrum.h"

namespace prism {

// How an RGB value becomes a spectrum, by what the spectrum is.
enum class SpectrumKind {
  reflectance,  // in [0, 1]: components > 1 are an error in a scene file, clamped in a texture
  unbounded,    // ≥ 0, e.g. an index of refraction: a reflectance of rgb / s scaled by s = 2·max(r, g, b)
  illuminant,   // emission: the colour space's illuminant times an unbounded spectrum
};

// Coefficients whose spectrum reflects `rgb` (each component in [0, 1]) under cs's white.
// Greys and colours on the cube's faces need ever larger coefficients; the solve stops at
// a residual of 1e-7 or after its iteration budget.
spectra::SigmoidPolynomial fit_sigmoid_polynomial(const Rgb& rgb, const RgbColorSpace& cs);

// The same solve, started from `start` (e.g. the fit of a neighbouring colour, which makes it a
// few Newton steps) and falling back to the continuation from grey when that does not converge.
// `residual` is the largest RGB error left, max |rgb(c) − rgb|.
struct SigmoidFit {
  spectra::SigmoidPolynomial polynomial;
  float residual = 0.0f;
};
SigmoidFit fit_sigmoid_polynomial(const Rgb& rgb, const RgbColorSpace& cs, const spectra::SigmoidPolynomial& start);

// A reflectance spectrum in [0, 1] whose colour under cs's white is `rgb` (clamped to [0, 1]).
// Greys become constant spectra.
Spectrum rgb_reflectance_spectrum(const Rgb& rgb, const RgbColorSpace& cs = RgbColorSpace::srgb());

// A spectrum ≥ 0 whose colour under cs's white is `rgb`: s · R(λ), R the reflectance spectrum of
// rgb / s with s = 2·max(r, g, b), whose largest component ½ keeps the fit away from the cube's
// saturated faces (pbrt-v4's RGBUnboundedSpectrum). Negative components are clamped to 0.
Spectrum rgb_unbounded_spectrum(const Rgb& rgb, const RgbColorSpace& cs = RgbColorSpace::srgb());

// An emission spectrum whose XYZ is that of `rgb`: rgb_unbounded_spectrum(rgb) · white(λ), the
// white normalised to Y = 1 (so rgb (1, 1, 1) is the white itself at Y = 1).
Spectrum rgb_illuminant_spectrum(const Rgb& rgb, const RgbColorSpace& cs = RgbColorSpace::srgb());

}  // namespace prism
