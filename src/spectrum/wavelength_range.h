#pragma once
// The band of wavelengths prism works in: a run-time setting (360–830 nm by default), so that
// renders can extend into the UV or near IR without code changes. Everything that tabulates a
// spectrum or integrates over wavelength asks for it here.
namespace prism {

struct WavelengthRange {
  float min_nm = 360.0f;
  float max_nm = 830.0f;
  float width() const { return max_nm - min_nm; }
  bool contains(float lambda) const { return lambda >= min_nm && lambda <= max_nm; }
};

// The process-wide band. Set it once, at start-up, before spectra are loaded or sampled.
const WavelengthRange& wavelength_range();
// Throws InputError unless 100 <= min < max <= 3000.
void set_wavelength_range(const WavelengthRange& range);

}  // namespace prism
