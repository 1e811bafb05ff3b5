// Forces and energies: the pair law over the neighbour slots (forces.hpp: one branch-free vector
// loop; -fno-math-errno lets sqrt vectorise), the walls, gravity (paper eqs. 1 and 3); the
// potential energy of the same terms.
#include "forces.hpp"

#include <cmath>

#include "dem/force_law.hpp"
#include "neighbours.hpp"

namespace tridem::dem {

void record_breaks(Simulation::State& s, int b, long step) {
  const int base = b * kLanes;
  for (int k = s.block_offset[b]; k < s.block_offset[b + 1]; ++k) {
    const int bond = s.slot_bond[k], i = base + (k - s.block_offset[b]) % kLanes;
    if (bond >= 0 && s.slot_R[k] < 0.0 && owns_pair(s, i, s.slot_j[k]) && s.bbreak[bond] < 0) {
      s.bbreak[bond] = step;
#pragma omp atomic
      ++s.nbroken;
    }
  }
}

namespace {

template <bool kPerPair, bool kExternal>
void compute_forces_of(Simulation::State& s) {
  Segment seg[kWallSegments];
  const int nseg = segments_now(s, seg);
  const int nblocks = static_cast<int>(s.block_offset.size()) - 1;
  for (int b = 0; b < nblocks; ++b) {
    bool broke = false;
    for_lane_groups(s, b, [&](int i0, int slot0, Lanes::Mask valid) {
      const LaneForces f =
          lane_forces<kPerPair, kExternal>(s, s.x.data(), i0, slot0, valid, seg, nseg);
      broke |= f.broke;
      double fx[Lanes::kWidth], fy[Lanes::kWidth];
      Lanes::store(fx, f.fx, valid);
      Lanes::store(fy, f.fy, valid);
      for (int l = 0; l < Lanes::kWidth && i0 + l < s.n; ++l) {
        const int i = i0 + l;
        if (s.kind[i] == static_cast<std::int8_t>(Kind::free))
          s.a.col(i) = Eigen::Vector2d(fx[l] * s.inv_m[i], fy[l] * s.inv_m[i] - s.p.gravity);
      }
    });
    if (broke) record_breaks(s, b, s.step);
  }
}

}  // namespace

void compute_forces(Simulation::State& s) {
  with_force_flags(
      s, [&]<bool kPerPair, bool kExternal>() { compute_forces_of<kPerPair, kExternal>(s); });
}

double Simulation::potential_energy() const {
  const State& s = *s_;
  double e = 0;
  for (std::size_t b = 0; b < s.bi.size(); ++b) {
    const int i = s.cur[s.bi[b]], j = s.cur[s.bj[b]];
    e += pair_energy((s.x.col(j) - s.x.col(i)).norm(), s.brest[b], s.bK[b], s.bbreak[b] < 0);
  }
  for (int i : s.free_idx) e += s.m[i] * s.p.gravity * s.x(1, i);
  for (int b = 0; b + 1 < static_cast<int>(s.block_offset.size()); ++b)  // contacts
    for (int k = s.block_offset[b]; k < s.block_offset[b + 1]; ++k) {
      const int i = b * kLanes + (k - s.block_offset[b]) % kLanes, j = s.slot_j[k];
      if (s.slot_bond[k] == -1 && owns_pair(s, i, j))
        e += pair_energy((s.x.col(j) - s.x.col(i)).norm(), -s.slot_R[k],
                         pair_K(s.disc_K[i], s.disc_K[j]), false);
    }
  if (s.opt.walls) {  // a wall is a contact of R = r_i (wall_force)
    Segment seg[kWallSegments];
    const int ns = wall_segments(s.geo, slip(), wall_height(s), seg);
    for (int i : s.free_idx)
      for (int w = 0; w < ns; ++w) {
        double qx, qy;
        if (!closest_on_segment(seg[w], s.x(0, i), s.x(1, i), qx, qy)) continue;
        e += pair_energy(std::hypot(s.x(0, i) - qx, s.x(1, i) - qy), s.r[i], s.disc_K[i], false);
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
