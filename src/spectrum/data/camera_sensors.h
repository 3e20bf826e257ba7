#pragma once
#include <array>

#include "spectrum/data/cie_tables.h"  // for RegularTable

namespace prism::data {

// A camera's relative r, g, b spectral sensitivities, 380–720 nm, 10 nm (35 values each), by
// pbrt-v4's name (its named spectra NAME_r, NAME_g, NAME_b).
struct CameraSensorTable {
  const char* name;
  RegularTable r, g, b;
};
extern const std::array<CameraSensorTable, 17> camera_sensors;  // PhysLight (Weta Digital, 2020)
// The 24 ColorChecker patches' reflectances, 380–730 nm, 10 nm (36 values each), patch order.
extern const std::array<RegularTable, 24> colorchecker_patches;  // BabelColor (D. Pascale)

}  // namespace prism::data
