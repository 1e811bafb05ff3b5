// Forces and energies: the pair law lifted onto the pair list by one branch-free loop (it
// vectorises: AVX-512 gathers; -fno-math-errno lets sqrt vectorise), the walls, gravity
// (paper eqs. 1 and 3); the potential energy of the same terms.
#include "forces.hpp"

#include <cmath>

#include "dem/force_law.hpp"

namespace tridem::dem {

int pair_forces(Simulation::State& s, int q0, int q1) {
  const double K = s.p.spring_constant;
  const double* __restrict x = s.x.data();
  const int* __restrict pi = s.pi.data();
  const int* __restrict pj = s.pj.data();
  const double* __restrict pR = s.pR.data();
  const double* __restrict pe = s.pepsR.data();
  double* __restrict pt = s.ptension.data();
  double* __restrict pfx = s.pfx.data();
  double* __restrict pfy = s.pfy.data();
  double any = 0;
#pragma omp simd reduction(+ : any)
  for (int q = q0; q < q1; ++q) {
    const int i = pi[q], j = pj[q];
    const double dx = x[2 * j] - x[2 * i], dy = x[2 * j + 1] - x[2 * i + 1];
    const double r = std::sqrt(dx * dx + dy * dy);
    const PairForce f = pair_law(r, pR[q], pe[q], K, pt[q]);
    any += pt[q] - f.intact;                   // 1 if the bond broke now
    pt[q] = f.intact;
    const double over_r = f.force / r;         // > 0 pulls i towards j
    pfx[q] = over_r * dx;
    pfy[q] = over_r * dy;
  }
  return any > 0 ? 1 : 0;
}

void record_breaks(Simulation::State& s) {
  for (std::size_t q = 0; q < s.pbond.size(); ++q) {
    const int b = s.pbond[q];
    if (b >= 0 && s.ptension[q] == 0.0 && s.bbreak[b] < 0) {
      s.bbreak[b] = s.step;
      ++s.nbroken;
    }
  }
}

void compute_forces(Simulation::State& s) {
  Segment seg[kWallSegments];
  const int nseg = segments_now(s, seg);
  if (pair_forces(s, 0, static_cast<int>(s.pi.size()))) record_breaks(s);
  for (int i : s.free_idx) {
    const Eigen::Vector2d f = disc_force(s, i, seg, nseg);
    s.a.col(i) = Eigen::Vector2d(f.x() * s.inv_m[i], f.y() * s.inv_m[i] - s.p.gravity);
  }
}

double Simulation::potential_energy() const {
  const State& s = *s_;
  const double K = s.p.spring_constant;
  double e = 0;
  for (std::size_t b = 0; b < s.bi.size(); ++b) {
    const int i = s.cur[s.bi[b]], j = s.cur[s.bj[b]];
    e += pair_energy((s.x.col(j) - s.x.col(i)).norm(), s.brest[b], K, s.bbreak[b] < 0);
  }
  for (int i : s.free_idx) e += s.m[i] * s.p.gravity * s.x(1, i);
  for (std::size_t q = 0; q < s.pi.size(); ++q)   // contacts
    if (s.pbond[q] < 0) e += pair_energy((s.x.col(s.pj[q]) - s.x.col(s.pi[q])).norm(), s.pR[q], K, false);
  if (s.opt.walls) {   // a wall is a contact of R = r_i (wall_force)
    Segment seg[kWallSegments];
    const int ns = wall_segments(s.geo, slip(), wall_height(s), seg);
    for (int i : s.free_idx)
      for (int w = 0; w < ns; ++w) {
        double qx, qy;
        if (!closest_on_segment(seg[w], s.x(0, i), s.x(1, i), qx, qy)) continue;
        e += pair_energy(std::hypot(s.x(0, i) - qx, s.x(1, i) - qy), s.r[i], K, false);
      }
  }
  return e;
}

double Simulation::kinetic_energy() const {
  double e = 0;
  for (int i : s_->free_idx) e += 0.5 * s_->m[i] * s_->v.col(i).squaredNorm();
  return e;
}

}  // namespace tridem::dem
