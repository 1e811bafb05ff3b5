#pragma once
// Finite but absurd input is refused with the rule it breaks, before it reaches a library that
// would turn it into overflow, NaN or an allocation of the whole memory.
#include <cstdint>
#include <limits>

namespace tridem::app {

// Coordinates, lengths and slips of every input (CSV points, run files, flags) lie within
// +-kMaxCoordinate length units: 1e6 units is 250,000 km at the paper's 250 m per unit (or
// 1,000 km if the unit is a metre), far beyond any fold, and squares and sums of such
// coordinates stay far from overflow.
inline constexpr double kMaxCoordinate = 1e6;

// A run file's particle count: disc ids are 32-bit integers on disk.
inline constexpr std::int64_t kMaxRunParticles = std::numeric_limits<std::int32_t>::max();

}  // namespace tridem::app
