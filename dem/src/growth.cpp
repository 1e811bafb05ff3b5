// Growth strata (dem/growth.hpp): deposition events that append discs above the surface up to the
// rising base level, and the bonding of each event's discs once they have settled. The hot loop
// (integrator.cpp) is not touched: a growth run splits advance() at the event steps, and each event
// renumbers and rebuilds the lists with the new discs and bonds.
#include "growth.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "dem/measures.hpp"
#include "forces.hpp"
#include "integrator.hpp"
#include "neighbours.hpp"

namespace tridem::dem {

long growth_event_step(const Params& p, long k) {
  if (!grows(p) || !(p.slip_per_step > 0) || k < 1) return kNever;
  const double step =
      std::ceil(static_cast<double>(k) * p.growth_layer / (p.growth_rate * p.slip_per_step));
  return step < static_cast<double>(kNever) / 2 ? static_cast<long>(step) : kNever;
}

long growth_bond_step(const Params& p, long k) {
  const long e = growth_event_step(p, k);
  return e == kNever ? kNever : e + p.growth_settle_steps;
}

namespace {

// The first event k whose step (deposition, or bonding with `bonding`) lies after `step`.
long first_event_after(const Params& p, long step, bool bonding) {
  const double per_event = p.growth_layer / (p.growth_rate * p.slip_per_step);  // steps
  long k = std::max(
      1L, static_cast<long>((step - (bonding ? p.growth_settle_steps : 0)) / per_event) - 1);
  while ((bonding ? growth_bond_step(p, k) : growth_event_step(p, k)) <= step) ++k;
  return k;
}

// Grid of the deposition: columns 2 r_max + kGap apart, discs stacked kGap apart in a column,
// each moved by up to kJitter in x and y (kGap >= 2 kJitter: new discs never overlap); both at
// k = 1, divided by the resolution k like the radii.
constexpr double kGap = 0.2, kJitter = 0.1;

// The event's random numbers from the assembly seed and the event index only (thread counts and
// resumes see the same): 53-bit uniforms in [0, 1).
struct EventRandom {
  std::mt19937_64 rng;
  EventRandom(std::uint64_t seed, long k) {
    std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                      static_cast<std::uint32_t>(k), 0x67726f77u /* "grow" */};
    rng.seed(seq);
  }
  double uniform() { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
  double jitter(double resolution) { return kJitter / resolution * (2.0 * uniform() - 1.0); }
};

// The initial cover level: the median height of the pre-growth discs' envelope at set-up.
double initial_level(const Simulation::State& s) {
  std::vector<int> pre;
  for (int k = 0; k < s.n; ++k)
    if (s.deposited_step.empty() || s.deposited_step[s.orig[k]] < 0) pre.push_back(k);
  Eigen::Matrix2Xd x0(2, static_cast<Eigen::Index>(pre.size()));
  Eigen::VectorXd r(static_cast<Eigen::Index>(pre.size()));
  for (std::size_t q = 0; q < pre.size(); ++q) {
    x0.col(static_cast<Eigen::Index>(q)) = s.x0.col(pre[q]);
    r[static_cast<Eigen::Index>(q)] = s.r[pre[q]];
  }
  return cover_level(x0, r, s.geo.width);
}

// Appends m discs (radii r, positions x, at rest) to the state: original ids n .. n + m - 1.
void append_discs(Simulation::State& s, const std::vector<double>& r,
                  const std::vector<Eigen::Vector2d>& x, int bed) {
  const int n = s.n, m = static_cast<int>(r.size()), total = n + m;
  for (Eigen::Matrix2Xd* a : {&s.x, &s.v, &s.a, &s.x0, &s.xref}) a->conservativeResize(2, total);
  for (Eigen::VectorXd* a : {&s.r, &s.m, &s.inv_m, &s.disc_K}) a->conservativeResize(total);
  for (int q = 0; q < m; ++q) {
    const int k = n + q;
    s.x.col(k) = s.x0.col(k) = s.xref.col(k) = x[q];
    s.v.col(k).setZero();
    s.a.col(k) = Eigen::Vector2d(0.0, -s.p.gravity);
    s.r[k] = r[q];
    s.m[k] = s.p.disc_mass(r[q]);
    s.inv_m[k] = 1.0 / s.m[k];
    // growth beds take the run's K; a layered run counts them in its top layer
    s.disc_K[k] = s.p.spring_constant;
    s.layer.push_back(s.p.layers.empty() ? 0 : static_cast<int>(s.p.layers.size()) - 1);
    s.kind.push_back(static_cast<std::int8_t>(Kind::free));
    s.bed.push_back(bed);
    s.orig.push_back(k);
    s.cur.push_back(k);
    s.partners.push_back(0);
    s.deposited_step.push_back(s.step);
  }
  s.n = total;
  set_damping(s);
}

// Event k: the level L = initial level + k growth_layer. Columns of width w = 2 r_max + kGap
// between the side walls; column c's surface H_c is the highest disc top over it. The deficit
// sum_c max(0, L - H_c) w, times the cover's packing fraction (Params::packing_fraction_estimate)
// over the mean disc area, is the number of discs (rounded to a multiple of 4: the four radii in
// equal numbers, shuffled), shared among the columns in proportion to their deficits and stacked
// w apart from just above the highest disc that reaches into the column. Nothing where H_c >= L
// (onlap). The discs then fall under gravity and damping, with contacts only, until bonded.
void deposit(Simulation::State& s, long k) {
  const Params& p = s.p;
  const double level = initial_level(s) + static_cast<double>(k) * p.growth_layer;
  const double r_max = p.max_radius(), jitter = kJitter / p.resolution;
  const double w = 2.0 * r_max + kGap / p.resolution;
  Segment seg[kWallSegments];
  const int nseg = wall_segments(s.geo, slip_at(s, s.step), wall_height(s), seg);
  const double left = seg[nseg - 2].a.x() + r_max + jitter, right = s.geo.width - r_max - jitter;
  const int columns = std::max(0, static_cast<int>(std::floor((right - left) / w)) + 1);
  std::vector<double> top(columns, s.geo.basement_top_y), reach(columns, s.geo.basement_top_y);
  for (int i = 0; i < s.n; ++i) {
    const double xi = s.x(0, i), ti = s.x(1, i) + s.r[i];
    const double span = s.r[i] + r_max + jitter;  // columns whose discs it could touch
    // clamped before the conversion: a disc thrown far out (a blow-up on its way to overflow)
    // would be beyond the int range; the same first column for every other
    for (int c =
             static_cast<int>(std::clamp(std::ceil((xi - span - left) / w), 0.0, 1.0 * columns));
         c < columns && left + c * w < xi + span; ++c) {
      reach[c] = std::max(reach[c], ti);
      if (std::abs(left + c * w - xi) <= 0.5 * w) top[c] = std::max(top[c], ti);
    }
  }
  std::vector<double> cumulative(columns + 1, 0.0);
  for (int c = 0; c < columns; ++c)
    cumulative[c + 1] = cumulative[c] + std::max(0.0, level - top[c]) * w;
  const double wanted = p.packing_fraction_estimate * cumulative[columns] / p.mean_disc_area();
  const int m = 4 * static_cast<int>(std::lround(wanted / 4));
  EventRandom rnd(p.seed, k);
  std::vector<double> radii;
  for (int q = 0; q < m; ++q) radii.push_back(p.disc_radius(q % 4));
  for (int q = m - 1; q > 0; --q)
    std::swap(radii[q], radii[static_cast<int>(rnd.uniform() * (q + 1))]);  // Fisher-Yates
  std::vector<Eigen::Vector2d> at;
  for (int c = 0; c < columns && m > 0; ++c) {
    const auto share = [&](int cc) {
      return static_cast<int>(std::lround(m * cumulative[cc] / cumulative[columns]));
    };
    for (int q = 0, count = share(c + 1) - share(c); q < count; ++q) {
      const double y = reach[c] + r_max + jitter + q * w;
      at.emplace_back(left + c * w + rnd.jitter(p.resolution), y + rnd.jitter(p.resolution));
    }
  }
  s.growth_beds.push_back({p.beds + static_cast<int>(k) - 1, s.step, slip_at(s, s.step), level, m});
  if (m == 0) return;
  if (s.deposited_step.empty()) s.deposited_step.assign(s.n, -1);
  if (s.bond_formed_step.empty()) s.bond_formed_step.assign(s.bi.size(), -1);
  append_discs(s, radii, at, p.beds + static_cast<int>(k) - 1);
  rebuild(s);
  compute_forces(s);
}

// Bonds event k's discs to their neighbours, new and old, by the set-up's rule (setup.cpp
// bond_neighbours: gap < bond_gap (r_i + r_j), R_ij by Params::equilibrium), each pair once;
// their positions now become their initial positions (the deposition position of the fit).
void bond_event(Simulation::State& s, long k) {
  const Params& p = s.p;
  if (s.deposited_step.empty()) return;  // no event has deposited a disc yet
  const long deposited = growth_event_step(p, k);
  const auto deposited_at = [&](int i) { return s.deposited_step[s.orig[i]]; };
  const auto is_new = [&](int i) { return deposited_at(i) == deposited; };
  const double reach = 2.0 * p.max_radius() * (1.0 + p.bond_gap);
  const CellGrid g = make_grid(s.x, reach);
  const CellBins bins = bin_discs(g, s.x);
  std::vector<std::pair<int, int>> pairs;  // original ids, i < j
  for (int i = 0; i < s.n; ++i) {
    if (!is_new(i)) continue;
    s.x0.col(i) = s.x.col(i);
    for_each_near(g, bins, bins.cell[i], [&](int j) {
      // partners: discs deposited before (bonded already: the same delay for every event), and
      // this event's discs once per pair; later events' discs bond to these at their own turn
      if (j == i || deposited_at(j) > deposited || (is_new(j) && s.orig[j] < s.orig[i])) return;
      const double d = (s.x.col(j) - s.x.col(i)).norm(), sum = s.r[i] + s.r[j];
      if (d - sum < p.bond_gap * sum)
        pairs.emplace_back(std::min(s.orig[i], s.orig[j]), std::max(s.orig[i], s.orig[j]));
    });
  }
  if (pairs.empty()) return;
  std::sort(pairs.begin(), pairs.end());
  for (const auto& [i, j] : pairs) {
    const int ci = s.cur[i], cj = s.cur[j];
    const double d = (s.x.col(cj) - s.x.col(ci)).norm();
    s.bi.push_back(i);
    s.bj.push_back(j);
    s.brest.push_back(bond_rest_length(p.equilibrium, d, s.r[ci] + s.r[cj]));
    s.bbreak.push_back(-1);
    s.bond_formed_step.push_back(s.step);
    s.bstrain.push_back(growth_bond_strain(p));
    s.bK.push_back(pair_K(s.disc_K[ci], s.disc_K[cj]));
  }
  // bonds of another strength than Params' need the per-pair loop (forces.hpp lane_forces<true>)
  if (growth_bond_strain(p) != p.breaking_strain) s.per_pair = true;
  std::vector<int> nbonds(s.n, 0);
  for (std::size_t b = 0; b < s.bi.size(); ++b) ++nbonds[s.bi[b]], ++nbonds[s.bj[b]];
  s.max_bonds = *std::max_element(nbonds.begin(), nbonds.end());
  rebuild(s);
  compute_forces(s);
}

}  // namespace

long next_growth_step(const Params& p, long step) {
  if (growth_event_step(p, 1) == kNever) return kNever;
  return std::min(growth_event_step(p, first_event_after(p, step, false)),
                  growth_bond_step(p, first_event_after(p, step, true)));
}

void advance_growing(Simulation::State& s, long n) {
  const long end = s.step + n;
  while (s.step < end) {
    advance_steps(s, std::min(end, next_growth_step(s.p, s.step)) - s.step);
    // deposition first, so that with growth_settle_steps = 0 an event bonds at once
    for (long k = first_event_after(s.p, s.step - 1, false); growth_event_step(s.p, k) == s.step;
         ++k)
      deposit(s, k);
    for (long k = first_event_after(s.p, s.step - 1, true); growth_bond_step(s.p, k) == s.step; ++k)
      bond_event(s, k);
  }
}

// ---- accessors (simulation.hpp) ---------------------------------------------------------------

std::vector<long> Simulation::deposited_steps() const {
  return s_->deposited_step.empty() ? std::vector<long>(s_->n, -1) : s_->deposited_step;
}
std::vector<long> Simulation::bond_formed_steps() const {
  return s_->bond_formed_step.empty() ? std::vector<long>(s_->bi.size(), -1) : s_->bond_formed_step;
}
std::vector<GrowthBed> Simulation::growth_beds() const {
  return s_->growth_beds;
}

}  // namespace tridem::dem
