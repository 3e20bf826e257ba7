#include "scene/transport_spectra.h"

#include <algorithm>

#include "spectrum/cie.h"
#include "spectrum/color_space.h"

namespace prism {

Spectrum spectrum_for_transport(const Spectrum& s, SpectrumUsage usage, bool rgb_mode) {
  if (!rgb_mode) return s;
  const RgbColorSpace& srgb = RgbColorSpace::srgb();
  switch (usage) {
    case SpectrumUsage::reflectance: {
      const Rgb c = srgb.rgb_from_xyz(reflectance_to_xyz(s, srgb.illuminant()));
      return Spectrum::rgb_channels(c.r, c.g, c.b);
    }
    case SpectrumUsage::emission: {
      const Rgb c = srgb.rgb_from_xyz(spectrum_to_xyz(s));
      return Spectrum::rgb_channels(std::max(c.r, 0.0f), std::max(c.g, 0.0f), std::max(c.b, 0.0f));
    }
    case SpectrumUsage::index_of_refraction:
      return Spectrum::constant(s(587.5618f));
  }
  return s;
}

}  // namespace prism
