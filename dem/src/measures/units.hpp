#pragma once
// Degrees per radian, for the measures that report angles in degrees.
#include <numbers>

namespace tridem::dem {
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;
}  // namespace tridem::dem
