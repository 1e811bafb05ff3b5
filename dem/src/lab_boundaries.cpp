// The Simulation's hooks for laboratory tests (dem/lab.hpp): external forces on discs (the
// confining load) and the reaction of a welded block (a grip) to the free discs.
#include <cmath>
#include <stdexcept>
#include <string>

#include "dem/force_law.hpp"
#include "dem/simulation.hpp"
#include "state.hpp"

namespace tridem::dem {

void Simulation::set_external_forces(const Eigen::Matrix2Xd& f) {
  State& s = *s_;
  if (f.cols() == 0) {
    s.external.resize(2, 0);
    s.has_external = false;
    return;
  }
  if (f.cols() != s.n)
    throw std::invalid_argument("external forces = " + std::to_string(f.cols()) +
                                " columns: must equal the particle count " + std::to_string(s.n));
  if (!f.allFinite()) throw std::invalid_argument("external forces: must be finite");
  s.external = f;
  s.has_external = true;
}

// Every free disc lists all its welded partners in its slots (neighbours.cpp), so the sum over
// the free discs' slots of the pair forces on the welded partner is the whole reaction. The pair
// force is pair_law's without breaking (a bond breaks in the step, not here): F = K (r - R) along
// the line of centres, attraction > 0, acting on the partner j towards i.
Eigen::Vector2d Simulation::block_reaction(Kind block) const {
  const State& s = *s_;
  const auto want = static_cast<std::int8_t>(block);
  Eigen::Vector2d total = Eigen::Vector2d::Zero();
  const int nblocks = static_cast<int>(s.block_offset.size()) - 1;
  for (int b = 0; b < nblocks; ++b)
    for (int k = s.block_offset[b]; k < s.block_offset[b + 1]; ++k) {
      const int i = b * kLanes + (k - s.block_offset[b]) % kLanes, j = s.slot_j[k];
      if (s.slot_bond[k] == -2 || s.kind[i] != static_cast<std::int8_t>(Kind::free) ||
          s.kind[j] != want)
        continue;
      const double stored = s.slot_R[k];
      const double K = s.per_pair ? s.slot_K[k] : s.p.spring_constant;
      const Eigen::Vector2d d = s.x.col(j) - s.x.col(i);
      const double r = d.norm();
      if (!(r > 0)) continue;
      const double f = pair_force(r, std::abs(stored), K, stored > 0);
      total -= f * d / r;
    }
  return total;
}

}  // namespace tridem::dem
