#pragma once

#include "spectrum/data/cie_tables.h"  // for RegularTable

namespace prism::data {

extern const RegularTable cie_hp1;  // CIE HP1 high-pressure sodium, 380–780 nm, 5 nm

}  // namespace prism::data
