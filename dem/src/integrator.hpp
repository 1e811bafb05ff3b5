#pragma once
// Velocity Verlet with damping (paper eq. 4) and the rigid blocks' prescribed motion. Internal
// to dem/src.
#include "state.hpp"

namespace tridem::dem {

// Per-disc damping factors from the masses, nu and dt: nu / m (explicit first half kick) and
// 1 / (1 + dt nu / (2 m)) (semi-implicit second half kick); then index_mass_classes.
void set_damping(Simulation::State& s);

// State::mass_class and its tables from the per-disc 1/m and damping factors.
void index_mass_classes(Simulation::State& s);

// Welded discs at the state's step: x0 plus the hanging wall's offset (or x0 on the footwall),
// the block's velocity, no acceleration.
void place_welded(Simulation::State& s);

// n steps; see integrator.cpp.
void advance_steps(Simulation::State& s, long n);

}  // namespace tridem::dem
