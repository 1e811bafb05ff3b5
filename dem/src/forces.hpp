#pragma once
// Forces on the discs, paper eq. 3: the pair law (dem/force_law.hpp) over each disc's neighbour
// slots, the walls, gravity. Internal to dem/src.
#include <Eigen/Core>
#include <algorithm>
#include <cfloat>

#include "basement.hpp"
#include "dem/force_law.hpp"
#include "lanes.hpp"
#include "state.hpp"

namespace tridem::dem {

static_assert(Lanes::kWidth == 1 || Lanes::kWidth == kLanes, "a vector of lanes is one block");

// Discs of block b (the last block may be partial).
inline int block_lanes(const Simulation::State& s, int b) {
  return std::min(kLanes, s.n - b * kLanes);
}

// Calls body(i0, slot0, valid) for each group of Lanes::kWidth discs of block b: first disc i0,
// its first slot, the mask of lanes that hold discs. Slot rows are kLanes apart.
template <class Body>
[[gnu::always_inline]] inline void for_lane_groups(const Simulation::State& s, int b, Body&& body) {
  const int base = b * kLanes, lanes = block_lanes(s, b), slot0 = s.block_offset[b];
  if constexpr (Lanes::kWidth == kLanes) {
    body(base, slot0, Lanes::lanes(lanes));
  } else {
    for (int l = 0; l < lanes; ++l) body(base + l, slot0 + l, Lanes::lanes(1));
  }
}

struct LaneForces {
  Lanes::Real fx, fy;  // [mass length/time^2]
  bool broke;          // a bond broke in this step
};

// Sum of the pair forces on the discs i0.. (a lane group, `valid` lanes) at positions x (current
// order, x y interleaved), in slot order, then of the walls' forces. No branch per pair: padding
// slots (j = the disc itself, R = 0) give exactly 0. A bond breaks here (pair_law) and its slot
// becomes -R; its partner's slot breaks in the same step, as it sees the same distance.
// kPerPair (State::per_pair, a layered cover): each slot's K and eps_b R come from slot_K /
// slot_break, the walls use the disc's K; otherwise Params' K and eps_b are broadcast (the
// homogeneous loop, two loads per slot fewer). kExternal (State::has_external, laboratory loading
// only): adds each disc's external force; a template flag, as a per-block test cost the runs 3 %.
template <bool kPerPair, bool kExternal>
[[gnu::always_inline]] inline LaneForces lane_forces(Simulation::State& s,
                                                     const double* __restrict x, int i0, int slot0,
                                                     Lanes::Mask valid, const Segment* seg,
                                                     int nseg) {
  using L = Lanes;
  const L::Real K_all = L::broadcast(s.p.spring_constant), eps = L::broadcast(s.p.breaking_strain);
  const L::Real one = L::broadcast(1.0), tiny = L::broadcast(DBL_MIN);
  const int nk = s.block_slots(i0 / kLanes);
  const int* __restrict sj = s.slot_j.data() + slot0;
  double* __restrict sR = s.slot_R.data() + slot0;
  const double* __restrict sK = kPerPair ? s.slot_K.data() + slot0 : nullptr;
  const double* __restrict sB = kPerPair ? s.slot_break.data() + slot0 : nullptr;
  L::Real xi, yi;
  L::load_xy(x + 2 * i0, valid, xi, yi);
  L::Real fx = L::zero(), fy = L::zero();
  bool broke = false;
  for (int k = 0; k < nk; ++k, sj += kLanes, sR += kLanes) {
    L::Real xj, yj;
    L::gather_xy(x, sj, xj, yj);
    const L::Real dx = xj - xi, dy = yj - yi;
    const L::Real r2 = L::max(dx * dx + dy * dy, tiny);
    const L::Real r = L::sqrt(r2), inv_r = r * (one / r2);  // the divide runs beside the sqrt
    const L::Real stored = L::load(sR), R = L::abs(stored);
    const L::Real intact = L::select(L::greater(stored, L::zero()), one, L::zero());
    L::Real K = K_all, break_extension;
    if constexpr (kPerPair) {
      K = L::load(sK);
      break_extension = L::load(sB);
      sK += kLanes;
      sB += kLanes;
    } else {
      break_extension = eps * R;
    }
    const PairForceOf<L::Real> f = pair_law<L>(r, R, break_extension, K, intact);
    const L::Mask now_broken = L::not_equal(f.intact, intact);
    if (L::any(now_broken)) [[unlikely]] {
      L::store(sR, -R, now_broken);
      broke = true;
    }
    const L::Real over_r = f.force * inv_r;  // > 0 pulls i towards j
    fx = fx + over_r * dx;
    fy = fy + over_r * dy;
  }
  if (s.block_near_wall[i0 / kLanes]) [[unlikely]] {
    double ax[L::kWidth], ay[L::kWidth];
    L::store(ax, fx, valid);
    L::store(ay, fy, valid);
    for (int l = 0; l < L::kWidth; ++l) {
      const int i = i0 + l;
      if (i >= s.n || !s.near_wall[i]) continue;
      const double K_wall = kPerPair ? s.disc_K[i] : s.p.spring_constant;
      const Eigen::Vector2d w = wall_force(x[2 * i], x[2 * i + 1], s.r[i], K_wall, seg, nseg);
      ax[l] += w.x();
      ay[l] += w.y();
    }
    fx = L::load(ax, valid);
    fy = L::load(ay, valid);
  }
  if constexpr (kExternal) {  // laboratory loading only (dem/lab.hpp)
    double ax[L::kWidth], ay[L::kWidth];
    L::store(ax, fx, valid);
    L::store(ay, fy, valid);
    for (int l = 0; l < L::kWidth && i0 + l < s.n; ++l) {
      const int o = s.orig[i0 + l];
      ax[l] += s.external(0, o);
      ay[l] += s.external(1, o);
    }
    fx = L::load(ax, valid);
    fy = L::load(ay, valid);
  }
  return {fx, fy, broke};
}

// Calls f.template operator()<kPerPair, kExternal>() with the State's flags (per_pair,
// has_external) as template arguments: the loops over blocks are instantiated per combination so
// that neither flag is tested inside them.
template <class F>
void with_force_flags(const Simulation::State& s, F&& f) {
  if (s.has_external && s.per_pair)
    f.template operator()<true, true>();
  else if (s.has_external)
    f.template operator()<false, true>();
  else if (s.per_pair)
    f.template operator()<true, false>();
  else
    f.template operator()<false, false>();
}

// Records the break step of the bonds of block b's slots that broke this step (on the slot that
// owns the pair; the counter is shared by the threads).
void record_breaks(Simulation::State& s, int b, long step);

// a = F/m + g (eq. 3, gravity along -y, damping excluded) of every free disc at the current
// positions (set-up; the integrator fuses this with its half kicks).
void compute_forces(Simulation::State& s);

}  // namespace tridem::dem
