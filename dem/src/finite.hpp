#pragma once
// The blow-up guard (docs/dem.md "Blow-up"): a scan of the state for positions and velocities
// that are not finite. Internal to dem/src.
#include "state.hpp"

namespace tridem::dem {

// Throws NonFiniteState (dem/errors.hpp) naming s.step and the lowest ORIGINAL id among the discs
// whose x or v holds a NaN or an infinity; returns at once when every value is finite (one
// vectorised pass over x and v).
void require_finite(const Simulation::State& s);

}  // namespace tridem::dem
