#pragma once
// Degrees <-> radians of the trishear and fit angles (fault angle, apex angle): radians inside the
// libraries, degrees at the interfaces (flags, files, figures, messages; docs/ARCHITECTURE.md).
// The DEM's dip has its own conversion, dem::radians_from_degrees (dem/ and trishear/ do not know
// each other), which rounds x * pi / 180 in one expression and can differ from these in the last
// bit.
#include <numbers>

namespace tridem::trishear {

// pi / 180 and 180 / pi, each rounded once to a double.
inline constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;
inline constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

// x * (pi / 180), the form of the flags' conversion (apps/io/fit_input, `tridem trishear`).
[[nodiscard]] constexpr double radians_from_degrees(double degrees) {
  return degrees * kRadiansPerDegree;
}
// x * (180 / pi), the form of the figures' labels and the library's messages.
[[nodiscard]] constexpr double degrees_from_radians(double radians) {
  return radians * kDegreesPerRadian;
}
// The fit record (apps/io/fit_record.cpp) divides by the other constant instead: x /
// kRadiansPerDegree to degrees, x / kDegreesPerRadian back to radians (as does the study's
// velocity figure). That rounds differently from the products above (about one value in nine
// differs in the last bit), and they keep their form so that records and figures stay bitwise the
// same.

}  // namespace tridem::trishear
