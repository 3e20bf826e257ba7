#pragma once
// Spectra known by name, in pbrt-v4's naming convention: standard illuminants (stdillum-*),
// lamps (lamp-*), glasses' index of refraction (glass-*), metals' complex index
// (metal-*-eta / metal-*-k), and blackbody:T for Planck's law at T kelvin.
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
// Every name find_named_spectrum() knows, sorted (blackbody:T not included).
const std::vector<std::string>& named_spectrum_names();

// A command-line or scene-file SPECTRUM argument: a name, blackbody:T, or a file path
// (CGATS .sp/.cmf or two-column CSV). Throws InputError when it is none of these.
Spectrum spectrum_from_argument(std::string_view argument);

}  // namespace prism
