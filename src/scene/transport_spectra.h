#pragma once
// A scene's spectra as the transport carries them: unchanged for spectral transport; reduced to
// three linear-sRGB channels (Spectrum::rgb_channels) for the paper's RGB rendering
// (docs/integrators.md, "RGB mode"), by what the spectrum is used for.
#include "spectrum/spectrum.h"

namespace prism {

enum class SpectrumUsage {
  reflectance,          // the RGB of the reflected light under the reference white
  emission,             // the emission's own linear sRGB, negative components clamped
  index_of_refraction,  // one index, at the helium d line: RGB rendering has no dispersion
};

Spectrum spectrum_for_transport(const Spectrum& s, SpectrumUsage usage, bool rgb_mode);

}  // namespace prism
