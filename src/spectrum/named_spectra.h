#pragma once
// Spectra known by name, in pbrt-v4's naming convention: standard illuminants (stdillum-*,
// illum-acesD60), lamps (lamp-*), glasses' index of refraction (glass-*; pbrt-v4's glass-F5,
// glass-F10 and glass-F11 are SCHOTT's N-SF5, N-SF10 and N-SF11, also known here as glass-SF5 …),
// metals' complex index (metal-*-eta / metal-*-k; pbrt-v4 files the transparent crystals MgO and
// TiO2 there too, with k = 0), pbrt-v4's camera sensor curves (canon_eos_100d_r, _g, _b, …: the
// film's named sensors, spectrum/sensor.h), and blackbody:T for Planck's law at T kelvin.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "spectrum/spectrum.h"

namespace prism {

// The spectrum called `name` (or blackbody:T), if there is one.
std::optional<Spectrum> find_named_spectrum(std::string_view name);
// As above; an unknown name throws InputError listing the valid ones.
Spectrum named_spectrum(std::string_view name);
// CIE daylight (a D illuminant) of correlated colour temperature `cct` in kelvin, relative
// (about 100 at 560 nm), from the CIE's S0, S1, S2 components. Throws InputError unless
// 4000 ≤ cct ≤ 25000, the range the CIE defines it for.
Spectrum cie_daylight(float cct);

// Every name find_named_spectrum() knows, sorted (blackbody:T not included).
const std::vector<std::string>& named_spectrum_names();

// A command-line or scene-file SPECTRUM argument: a name, blackbody:T, or a file path
// (CGATS .sp/.cmf or two-column CSV). Throws InputError when it is none of these.
Spectrum spectrum_from_argument(std::string_view argument);

}  // namespace prism
