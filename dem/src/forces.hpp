#pragma once
// Forces on the discs, paper eq. 3: the pair law (dem/force_law.hpp) over the pair list, the
// walls, gravity. Internal to dem/src.
#include <Eigen/Core>

#include "basement.hpp"
#include "state.hpp"

namespace tridem::dem {

// Pair forces of pairs [q0, q1) at the current positions (pair_law, which also breaks bonds);
// returns nonzero if a bond broke there (the caller then calls record_breaks).
int pair_forces(Simulation::State& s, int q0, int q1);

// Records the step of bonds that broke this step (tension flag cleared, break step unset).
void record_breaks(Simulation::State& s);

// Sum of free disc i's pair forces, in its entry order (fixed, whatever the thread count), and
// of the walls' forces on it [mass length/time^2].
inline Eigen::Vector2d disc_force(const Simulation::State& s, int i, const Segment* seg, int nseg) {
  const int* __restrict ep = s.epair.data();
  const double* __restrict es = s.esign.data();
  const double* __restrict pfx = s.pfx.data();
  const double* __restrict pfy = s.pfy.data();
  double fx = 0, fy = 0;
  for (int e = s.estart[i]; e < s.estart[i + 1]; ++e) {
    fx += es[e] * pfx[ep[e]];
    fy += es[e] * pfy[ep[e]];
  }
  if (s.near_wall[i]) [[unlikely]] {
    const Eigen::Vector2d w = wall_force(s, i, seg, nseg);
    fx += w.x();
    fy += w.y();
  }
  return Eigen::Vector2d(fx, fy);
}

// a = F/m + g (eq. 3, gravity along -y, damping excluded) of every free disc at the current
// positions (set-up; the integrator fuses this with its half kicks).
void compute_forces(Simulation::State& s);

}  // namespace tridem::dem
