#pragma once
#include <array>
#include <span>
namespace prism::data {
// A table sampled at lambda_start + i * lambda_step nanometres.
struct RegularTable {
  float lambda_start;
  float lambda_step;
  std::span<const float> values;
  float lambda_end() const { return lambda_start + lambda_step * float(values.size() - 1); }
};
extern const RegularTable cie1931_x, cie1931_y, cie1931_z;  // CIE 1931 2° observer, 360–830 nm, 1 nm (471 values each)
extern const RegularTable cie_d65;                         // CIE D65 relative SPD, 300–830 nm, 5 nm (107 values)
extern const RegularTable cie_d50;                         // CIE D50 relative SPD, 300–830 nm, 5 nm (107 values)
extern const std::array<RegularTable, 3> cie_daylight_components;  // CIE daylight S0, S1, S2, 300–830 nm, 5 nm (107 values each)
extern const std::array<RegularTable, 12> cie_f;            // F1..F12, 380–780 nm, 5 nm (81 values each)
extern const std::array<RegularTable, 5> cie_led_b;         // CIE LED-B1..LED-B5 (phosphor-type white LEDs, CIE 15:2018 Table 12.x), 380–780 nm, 5 nm
}  // namespace prism::data
