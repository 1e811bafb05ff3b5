#pragma once
// Growth strata in a running Simulation (dem/growth.hpp, docs/dem.md "Growth strata"). Internal
// to dem/src.
#include "state.hpp"

namespace tridem::dem {

// R_ij of a new bond between discs at distance d with r_i + r_j = sum (Params::equilibrium):
// d (settled), sum (radii) or max(d, sum) (contact).
inline double bond_rest_length(Equilibrium e, double d, double sum) {
  return e == Equilibrium::settled ? d : e == Equilibrium::radii ? sum : std::max(d, sum);
}

// n steps of a growth run: advance_steps between the deposition and bonding steps, each event
// applied when the run reaches its step (so chunked, straight and resumed runs agree bitwise).
void advance_growing(Simulation::State& s, long n);

}  // namespace tridem::dem
