#pragma once
// Internal state of a Simulation: struct of arrays in CURRENT (spatially renumbered) order.
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <vector>

#include "dem/simulation.hpp"

namespace tridem::dem {

struct Simulation::State {
  Params p;
  Geometry geo;
  SetupOptions opt;
  int n = 0;
  long step = 0;
  double thickness = 0;

  // per particle, current order
  Eigen::Matrix2Xd x, v, a;           // a = F/m + g (damping excluded) at `step`
  Eigen::Matrix2Xd x0;                // initial positions (welded discs move rigidly from here)
  Eigen::Matrix2Xd xref;              // positions at the last neighbour-list build
  Eigen::VectorXd r, m, inv_m;
  Eigen::VectorXd damp_explicit;      // nu / m
  Eigen::VectorXd damp_implicit;      // 1 / (1 + dt nu / (2 m))
  std::vector<std::int8_t> kind;
  std::vector<int> bed;
  std::vector<int> orig;              // original id of current index
  std::vector<int> cur;               // current index of original id
  std::vector<int> free_idx, welded_idx;

  // bonds (original ids, i < j), fixed for the run
  std::vector<int> bi, bj;
  std::vector<double> brest;
  std::vector<long> bbreak;
  long nbroken = 0;
  int max_bonds = 0;

  // pair list (each pair once): every bond and every unbonded pair within r_i + r_j + skin at
  // the last build, ordered by the lower disc index (see build_list)
  std::vector<int> pi, pj, pbond;      // current ids; pbond = bond id, -1 for a contact
  std::vector<double> pR, pepsR;       // R (R_ij or r_i + r_j), eps_b R
  std::vector<double> ptension;        // 1 = intact bond (tension allowed), 0 otherwise
  std::vector<double> pfx, pfy;        // pair force on pi (pj gets minus), this step
  // per free disc: its pairs (CSR over current index, empty rows for welded discs)
  std::vector<int> estart, epair;
  std::vector<double> esign;           // +1 if the disc is pi, -1 if pj
  std::vector<int> wall_candidates;    // free discs within r + skin of a wall at the last build
  std::vector<std::uint8_t> near_wall; // per disc: in wall_candidates
  double slip_ref = 0;
  long rebuilds = 0;

  std::map<long, Eigen::Matrix2Xd> window_starts;   // original order
};

}  // namespace tridem::dem
