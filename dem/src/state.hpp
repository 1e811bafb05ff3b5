#pragma once
// Internal state of a Simulation: struct of arrays in CURRENT (spatially renumbered) order.
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <vector>

#include "dem/simulation.hpp"

namespace tridem::dem {

// Discs per block of the neighbour slots: one AVX-512 vector of doubles.
inline constexpr int kLanes = 8;
// Entries of the mass-class tables at least (padding): a lookup in up to 16 is one register
// permute (Lanes::lookup).
inline constexpr int kMassTableMin = 16;

struct Simulation::State {
  Params p;
  Geometry geo;
  SetupOptions opt;
  int n = 0;
  long step = 0;
  double thickness = 0;

  // per particle, current order
  Eigen::Matrix2Xd x, v, a;  // a = F/m + g (damping excluded) at `step`
  Eigen::Matrix2Xd x0;       // initial positions (welded discs move rigidly from here)
  Eigen::Matrix2Xd xref;     // positions at the last neighbour-list build
  Eigen::VectorXd r, m, inv_m;
  Eigen::VectorXd damp_explicit;  // nu / m
  Eigen::VectorXd damp_implicit;  // 1 / (1 + dt nu / (2 m))
  // The step's per-disc factors by class (index_mass_classes): discs with the same 1/m, nu/m and
  // 1/(1 + dt nu/(2m)) share a class, so a step streams a 4-byte class per disc instead of 24
  // bytes of factors. The tables hold the classes' exact values, padded with 0 to at least
  // kMassTableMin entries (Lanes::lookup).
  std::vector<std::int32_t> mass_class;  // per disc
  std::vector<double> class_inv_m, class_damp_explicit, class_damp_implicit;
  int mass_classes = 0;
  std::vector<std::int8_t> kind;
  std::vector<int> bed;
  std::vector<int> layer;  // layer of the cover (Params::layers; 0 when homogeneous)
  Eigen::VectorXd disc_K;  // the disc's spring constant [mass/time^2]
  std::vector<int> orig;   // original id of current index
  std::vector<int> cur;    // current index of original id
  std::vector<int> free_idx, welded_idx;

  // bonds (original ids, i < j), fixed for the run
  std::vector<int> bi, bj;
  std::vector<double> brest;
  std::vector<long> bbreak;
  std::vector<double> bstrain, bK;  // each bond's eps_b [-] and K [mass/time^2]
  // Whether pairs differ in K or eps_b (a layered cover): then the slots carry each pair's K and
  // break extension eps_b R; otherwise the pair loop broadcasts Params' (the homogeneous loop).
  bool per_pair = false;
  long nbroken = 0;
  int max_bonds = 0;

  // Neighbour slots (docs/dem.md, Speed; built by build_list): every free disc lists all its
  // partners, each bond and each unbonded pair within r_i + r_j + skin at the last build, so that
  // it sums its own forces with no scatter and no pair-force array. Discs go in blocks of
  // kLanes consecutive (current) indices; block b gives each lane block_slots(b) slots, slot k of
  // lane l at block_offset[b] + k * kLanes + l (lanes with fewer partners are padded).
  std::vector<int> block_offset;   // per block, and one past the last
  std::vector<int> slot_j;         // partner, current id (padding: the disc itself)
  std::vector<double> slot_R;      // +R intact bond (tension allowed), -R broken bond or
                                   // contact (R = r_i + r_j), 0 padding [length]
  std::vector<int> slot_bond;      // bond id; -1 contact, -2 padding (cold: breaks, energy)
  std::vector<double> slot_K;      // per_pair only: the pair's K (pair_K) [mass/time^2]
  std::vector<double> slot_break;  // per_pair only: the bond's eps_b R, 0 contact/padding [length]
  std::vector<std::uint8_t> block_near_wall;  // some lane is a wall candidate
  std::vector<std::uint8_t> block_welded;     // some lane is a welded disc (its drift reads x0)
  std::vector<long> block_work_end;           // running sum of the blocks' work (thread slabs)
  std::vector<std::uint8_t> near_wall;  // per disc: free and within r + skin of a wall at the build
  std::vector<int> partners;            // per disc: its slots at the last build (0: welded)
  Eigen::Matrix2Xd x_next;              // integrator scratch: positions of the next step
  int block_slots(int b) const { return (block_offset[b + 1] - block_offset[b]) / kLanes; }
  double slip_ref = 0;
  long rebuilds = 0;

  std::map<long, Eigen::Matrix2Xd> window_starts;  // original order

  // Laboratory loading (Simulation::set_external_forces), original order; runs leave it empty.
  Eigen::Matrix2Xd external;
  bool has_external = false;

  // Growth strata (growth.cpp), empty in a run without growth: per disc (original id) and bond.
  std::vector<long> deposited_step;    // -1 pre-growth
  std::vector<long> bond_formed_step;  // -1 initial
  std::vector<GrowthBed> growth_beds;
};

// Spring constant of a pair of discs of constants a and b: the series constant 2 a b / (a + b),
// two half-springs, one in each disc, in series (the contact acts at the mid-point); exactly a
// when a == b, so a homogeneous cover keeps its K to the bit.
inline double pair_K(double a, double b) {
  return a == b ? a : 2.0 * a * b / (a + b);
}

// Motion of the hanging-wall block per unit signed slip: up-dip, or straight up for the top grip
// of a laboratory sample (SetupOptions::grip_height > 0, dem/lab.hpp).
inline Eigen::Vector2d block_direction(const Simulation::State& s) {
  return s.opt.grip_height > 0 ? Eigen::Vector2d(0.0, 1.0) : s.geo.up_dip();
}

// Signed slip at a step: step x slip_per_step up-dip (reverse) or down-dip (normal) [length].
inline double slip_at(const Simulation::State& s, long step) {
  return step * s.p.slip_per_step * slip_sign(s.p.sense);
}

}  // namespace tridem::dem
