#pragma once
// Small systems shared by the DEM tests.
#include <algorithm>
#include <cmath>
#include <random>

#include "dem/assembly.hpp"
#include "dem/simulation.hpp"

namespace tridem::dem::testing {

// A free-floating system: no gravity, damping, walls or welding.
inline Params bare_params() {
  Params p;
  p.gravity = 0;
  p.viscosity = 0;
  p.slip_per_step = 0;
  p.frame_steps.clear();
  p.displacement_windows.clear();
  return p;
}
inline constexpr SetupOptions kBare{true, false, false};

inline Assembly two_discs(double r1, double r2, double distance) {
  Assembly a;
  a.position.resize(2, 2);
  a.position << 50.0, 50.0 + distance, 50.0, 50.0;
  a.radius.resize(2);
  a.radius << r1, r2;
  a.width = 100;
  a.thickness = 100;
  return a;
}

// A small settled cover (cached): 300 discs, ~12 units thick.
inline Params small_model_params() {
  Params p;
  p.particles = 300;
  p.cover_thickness = 12.0;
  p.seed = 7;
  p.frame_steps.clear();
  p.displacement_windows.clear();
  p.steps = 4000;
  return p;
}
inline const Assembly& small_assembly() {
  static const Assembly a = build_assembly(small_model_params());
  return a;
}

inline Eigen::Matrix2Xd random_velocities(int n, double scale, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, scale);
  Eigen::Matrix2Xd v(2, n);
  for (int i = 0; i < n; ++i) v.col(i) << normal(rng), normal(rng);
  return v;
}

// Largest drift of the total energy (kinetic + potential) relative to its start, sampled every
// 0.5 time units over t_end, of the small assembly with p (bare: no damping, gravity, walls) from
// random velocities of scale 0.02.
inline double relative_energy_drift(const Params& p, double t_end) {
  Simulation sim(p, small_assembly(), kBare);
  sim.set_velocities(random_velocities(sim.particle_count(), 0.02, 5));
  const double e0 = sim.kinetic_energy() + sim.potential_energy();
  double worst = 0;
  const long steps = std::lround(t_end / p.dt), every = std::lround(0.5 / p.dt);
  for (long k = 0; k < steps; k += every) {
    sim.advance(every);
    worst = std::max(worst, std::abs(sim.kinetic_energy() + sim.potential_energy() - e0));
  }
  return worst / e0;
}

}  // namespace tridem::dem::testing
