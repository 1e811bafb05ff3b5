// Set-up of a Simulation from an assembly (paper section 2.1): masses, marker beds, welding of
// the discs next to the basement and the side walls, bonding of settled neighbours, the time-step
// check, the first list and forces.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>

#include "dem/simulation.hpp"
#include "forces.hpp"
#include "growth.hpp"
#include "integrator.hpp"
#include "neighbours.hpp"
#include "state.hpp"

namespace tridem::dem {

namespace {

// Refuses a dt above dt_safety x the assembly's critical step (Simulation::critical_dt).
void check_dt(const Simulation::State& s, double critical) {
  const double limit = s.p.dt_safety * critical;
  if (s.p.dt > limit) {
    std::ostringstream msg;
    msg.precision(6);
    msg << "dt = " << s.p.dt << ": unstable for this assembly: must be <= dt_safety * "
        << "2/sqrt(z K/m_min) = " << limit << " (z = " << s.max_bonds + 1
        << " = most bonds on one disc + 1, m_min = " << s.m.minCoeff() << ")";
    throw std::invalid_argument(msg.str());
  }
}

// Welded: centre within weld_distance of the basement top or of a side wall; base discs belong
// to the block on their side of the fault line. Also sets the marker beds (by initial height).
void weld_and_mark_beds(Simulation::State& s, double width) {
  const Params& p = s.p;
  const double grip = s.opt.grip_height;
  const double y_low = grip > 0 ? s.x.row(1).minCoeff() : 0.0;
  const double y_high = grip > 0 ? s.x.row(1).maxCoeff() : 0.0;
  const double c = std::cos(s.geo.fault_dip_rad), sn = std::sin(s.geo.fault_dip_rad);
  for (int i = 0; i < s.n; ++i) {
    const double xi = s.x(0, i), yi = s.x(1, i);
    const double layer = s.thickness / p.beds;
    s.bed[i] = std::clamp(static_cast<int>(std::floor(yi / layer)), 0, p.beds - 1);
    if (grip > 0) {  // laboratory grips (dem/lab.hpp)
      if (yi - y_low < grip) s.kind[i] = static_cast<std::int8_t>(Kind::welded_footwall);
      if (y_high - yi < grip) s.kind[i] = static_cast<std::int8_t>(Kind::welded_hanging_wall);
      continue;
    }
    if (!s.opt.weld) continue;
    const bool near_base = yi - s.geo.basement_top_y < p.weld_distance;
    const bool near_left = xi<p.weld_distance, near_right = xi> width - p.weld_distance;
    if (near_left)
      s.kind[i] = static_cast<std::int8_t>(Kind::welded_hanging_wall);
    else if (near_right)
      s.kind[i] = static_cast<std::int8_t>(Kind::welded_footwall);
    else if (near_base) {
      // hanging wall = left of / above the fault line through the tip (fault-normal FY > 0)
      const double fy = -(xi - s.geo.tip_x) * sn + (yi - s.geo.tip_y) * c;
      s.kind[i] =
          static_cast<std::int8_t>(fy > 0 ? Kind::welded_hanging_wall : Kind::welded_footwall);
    }
  }
}

// Bonds between settled neighbours with gap < bond_gap (r_i + r_j), R_ij = their distance d
// (paper), r_i + r_j (Equilibrium::radii) or max(d, r_i + r_j) (Equilibrium::contact: an
// overlapping pair's bond pushes with the contact force K (d - r_i - r_j) it replaces, a gapped
// pair's bond starts unloaded); pairs of two welded discs are left unbonded (both
// are prescribed, such a bond would never be evaluated).
void bond_neighbours(Simulation::State& s) {
  const Params& p = s.p;
  const int n = s.n;
  const double reach = 2.0 * p.max_radius() * (1.0 + p.bond_gap);
  const CellGrid g = make_grid(s.x, reach);
  const CellBins bins = bin_discs(g, s.x);
  std::vector<int> nbonds(n, 0);
  for (int i = 0; i < n; ++i) {
    std::vector<int> partners;
    for_each_near(g, bins, bins.cell[i], [&](int j) {
      if (j <= i || (s.kind[i] != 0 && s.kind[j] != 0)) return;
      const double d = (s.x.col(j) - s.x.col(i)).norm(), sum = s.r[i] + s.r[j];
      if (d - sum < p.bond_gap * sum) partners.push_back(j);
    });
    std::sort(partners.begin(), partners.end());
    for (int j : partners) {
      const double d = (s.x.col(j) - s.x.col(i)).norm(), sum = s.r[i] + s.r[j];
      s.bi.push_back(i);
      s.bj.push_back(j);
      s.brest.push_back(bond_rest_length(p.equilibrium, d, sum));
      s.bbreak.push_back(-1);
      ++nbonds[i];
      ++nbonds[j];
    }
  }
  s.max_bonds = n ? *std::max_element(nbonds.begin(), nbonds.end()) : 0;
}

// Layers (Params::layers, bottom to top from the basement top y = 0): a disc belongs to the layer
// holding its initial centre height, the top layer reaching up to the cover top; a layer whose
// base lies at or above the cover top would hold no disc and is refused. Homogeneous: layer 0 of
// Params' K.
void assign_layers(Simulation::State& s) {
  const std::vector<Layer>& layers = s.p.layers;
  s.layer.assign(s.n, 0);
  s.disc_K = Eigen::VectorXd::Constant(s.n, s.p.spring_constant);
  if (layers.empty()) return;
  std::vector<double> base(layers.size(), 0.0);
  for (std::size_t k = 1; k < layers.size(); ++k) base[k] = base[k - 1] + layers[k - 1].thickness;
  if (base.back() >= s.thickness) {
    std::ostringstream msg;
    msg << "layers[" << layers.size() - 1 << "] base = " << base.back()
        << ": must lie below the cover top " << s.thickness
        << " (the layers below it are thicker than the cover; it would hold no disc)";
    throw std::invalid_argument(msg.str());
  }
  for (int i = 0; i < s.n; ++i) {
    const int k =
        static_cast<int>(std::upper_bound(base.begin(), base.end(), s.x(1, i)) - base.begin()) - 1;
    s.layer[i] = std::max(k, 0);
    s.disc_K[i] = layers[s.layer[i]].spring_constant;
  }
}

// Each bond's eps_b and K: its layer's eps_b inside a layer; across a boundary the interface
// strain if set, else the weaker layer's (a boundary is no stronger than the beds it joins); K
// the series constant of its discs (pair_K).
void set_bond_strengths(Simulation::State& s) {
  const Params& p = s.p;
  const std::size_t nb = s.bi.size();
  s.bstrain.assign(nb, p.breaking_strain);
  s.bK.assign(nb, p.spring_constant);
  if (p.layers.empty()) return;
  for (std::size_t b = 0; b < nb; ++b) {
    const int i = s.bi[b], j = s.bj[b], li = s.layer[i], lj = s.layer[j];
    s.bK[b] = pair_K(s.disc_K[i], s.disc_K[j]);
    s.bstrain[b] = li == lj ? p.layers[li].breaking_strain
                   : p.interface_breaking_strain > 0
                       ? p.interface_breaking_strain
                       : std::min(p.layers[li].breaking_strain, p.layers[lj].breaking_strain);
  }
  s.per_pair = true;
}

}  // namespace

Simulation::Simulation() : s_(std::make_unique<State>()) {}
Simulation::Simulation(const Params& p, const Assembly& a) : Simulation(p, a, SetupOptions{}) {}

Simulation::Simulation(const Params& p, const Assembly& asmb, const SetupOptions& opt)
    : s_(std::make_unique<State>()) {
  p.validate();
  const int n = static_cast<int>(asmb.radius.size());
  if (n <= 0 || asmb.position.cols() != n)
    throw std::invalid_argument("assembly = " + std::to_string(asmb.position.cols()) +
                                " positions / " + std::to_string(n) +
                                " radii: needs the same number (> 0) of each");
  if (!(asmb.width > 0))
    throw std::invalid_argument("assembly.width = " + std::to_string(asmb.width) + ": must be > 0");
  for (int i = 0; i < n; ++i)
    if (!asmb.position.col(i).allFinite() || !std::isfinite(asmb.radius[i]))
      throw std::invalid_argument("assembly.position[" + std::to_string(i) + "] = (" +
                                  std::to_string(asmb.position(0, i)) + ", " +
                                  std::to_string(asmb.position(1, i)) + "), radius " +
                                  std::to_string(asmb.radius[i]) + ": must be finite");
  State& s = *s_;
  s.p = p;
  s.opt = opt;
  s.n = n;
  s.geo.width = asmb.width;
  s.geo.basement_top_y = 0.0;
  s.geo.tip_x = 0.5 * asmb.width;
  s.geo.tip_y = 0.0;
  s.geo.fault_dip_rad = p.fault_dip;
  s.thickness = asmb.thickness > 0 ? asmb.thickness
                                   : (asmb.position.row(1).transpose() + asmb.radius).maxCoeff();
  s.x = asmb.position;
  s.x0 = asmb.position;
  s.v = Eigen::Matrix2Xd::Zero(2, n);
  s.a = Eigen::Matrix2Xd::Zero(2, n);
  s.r = asmb.radius;
  s.m.resize(n);
  for (int i = 0; i < n; ++i) s.m[i] = p.disc_mass(s.r[i]);
  s.inv_m = s.m.cwiseInverse();
  set_damping(s);
  s.kind.assign(n, static_cast<std::int8_t>(Kind::free));
  s.bed.assign(n, 0);
  s.partners.assign(n, 0);
  s.orig.resize(n);
  s.cur.resize(n);
  std::iota(s.orig.begin(), s.orig.end(), 0);
  std::iota(s.cur.begin(), s.cur.end(), 0);
  weld_and_mark_beds(s, asmb.width);
  assign_layers(s);
  if (opt.bond) bond_neighbours(s);
  set_bond_strengths(s);
  check_dt(s, critical_dt());
  rebuild(s);
  rebuild(s);  // the second numbering sorts each column by the partner counts the first found
  s.rebuilds = 1;
  place_welded(s);
  compute_forces(s);
}

}  // namespace tridem::dem
