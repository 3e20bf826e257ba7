#pragma once
// A number for JSON output: JSON has no NaN or infinity, so those are written as null.
#include <cmath>
#include <fmt/format.h>
#include <string>

namespace prism {

inline std::string json_number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "null"; }

}  // namespace prism
