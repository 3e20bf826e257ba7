#pragma once
// RGB colour spaces defined by primaries and a white point, and the sRGB transfer curve.
#include <array>
#include <string_view>

#include "spectrum/cie.h"
#include "spectrum/spectrum.h"

namespace prism {

// A linear RGB triple in some colour space: a colour, never a direction.
struct Rgb {
  float r = 0.0f, g = 0.0f, b = 0.0f;
  float max_component() const { return r > g ? (r > b ? r : b) : (g > b ? g : b); }
  float min_component() const { return r < g ? (r < b ? r : b) : (g < b ? g : b); }
};

struct Matrix3 {
  std::array<std::array<double, 3>, 3> m{};
  static Matrix3 identity() {
    Matrix3 i;
    i.m[0][0] = i.m[1][1] = i.m[2][2] = 1.0;
    return i;
  }
  Matrix3 inverse() const;
  friend Matrix3 operator*(const Matrix3& a, const Matrix3& b);
};

class RgbColorSpace {
 public:
  // Primaries' and white's chromaticities; `illuminant` is the white's spectrum (used to upsample
  // RGB to spectra and as the reference white for reflectances).
  RgbColorSpace(Chromaticity r, Chromaticity g, Chromaticity b, Chromaticity white, Spectrum illuminant);

  // IEC 61966-2-1 sRGB: Rec. ITU-R BT.709 primaries, D65 white (0.3127, 0.3290).
  static const RgbColorSpace& srgb();
  // pbrt-v4's other output spaces: "dci-p3" (SMPTE EG 432-1 primaries with the D65 white, as
  // pbrt-v4 and Display P3 have it), "rec2020" (ITU-R BT.2020, D65) and "aces2065-1" (SMPTE ST
  // 2065-1 AP0 primaries, the ACES white ≈ D60).
  static const RgbColorSpace& dci_p3();
  static const RgbColorSpace& rec2020();
  static const RgbColorSpace& aces2065_1();
  // By pbrt-v4's name ("srgb", "dci-p3", "rec2020", "aces2065-1"); nullptr for another.
  static const RgbColorSpace* named(std::string_view name);
  static constexpr const char* kNames = "srgb, dci-p3, rec2020, aces2065-1";

  Rgb rgb_from_xyz(const Xyz& xyz) const;
  Xyz xyz_from_rgb(const Rgb& rgb) const;
  const Spectrum& illuminant() const { return illuminant_; }
  const Matrix3& xyz_to_rgb_matrix() const { return rgb_from_xyz_; }
  Chromaticity white() const { return white_; }

 private:
  Matrix3 xyz_from_rgb_, rgb_from_xyz_;
  Chromaticity white_;
  Spectrum illuminant_;
};

// Chromatic adaptation of XYZ from a source white to a target white by von Kries scaling in the
// Bradford cone space (Lam 1985; the matrix as published by Lindbloom and in CIECAM97s):
// M = B⁻¹ · diag(B·w_target / B·w_source) · B, whites at Y = 1.
Matrix3 white_balance(Chromaticity source_white, Chromaticity target_white);

// The sRGB transfer curve (IEC 61966-2-1), linear ↔ encoded, both on [0, 1] (extended by odd
// symmetry below 0).
float srgb_encode(float linear);
float srgb_decode(float encoded);
// Linear value to an 8-bit code: clamped to [0, 1], encoded, rounded.
int srgb_to_8bit(float linear);

}  // namespace prism
