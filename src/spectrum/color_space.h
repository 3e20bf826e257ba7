#pragma once
// RGB colour spaces defined by primaries and a white point, and the sRGB transfer curve.
#include <array>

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

  Rgb rgb_from_xyz(const Xyz& xyz) const;
  Xyz xyz_from_rgb(const Rgb& rgb) const;
  const Spectrum& illuminant() const { return illuminant_; }
  const Matrix3& xyz_to_rgb_matrix() const { return rgb_from_xyz_; }

 private:
  Matrix3 xyz_from_rgb_, rgb_from_xyz_;
  Spectrum illuminant_;
};

// The sRGB transfer curve (IEC 61966-2-1), linear ↔ encoded, both on [0, 1] (extended by odd
// symmetry below 0).
float srgb_encode(float linear);
float srgb_decode(float encoded);
// Linear value to an 8-bit code: clamped to [0, 1], encoded, rounded.
int srgb_to_8bit(float linear);

}  // namespace prism
