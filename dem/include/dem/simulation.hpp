#pragma once
// The bonded-disc DEM (Finch, Hardy & Gawthorpe 2003, section 2): pair force law eq. 1
// (dem/force_law.hpp), total force eq. 3 with damping -nu v and gravity, velocity Verlet eq. 4,
// rigid basement blocks with a fault of dip delta through the tip at the basement top (the
// conventions of docs/ARCHITECTURE.md: X right, Y up, fault rising to the right, hanging wall on
// the left moving up-dip, or down-dip with Params::sense = normal).
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <iosfwd>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "dem/assembly.hpp"
#include "dem/errors.hpp"
#include "dem/growth.hpp"
#include "dem/params.hpp"

namespace tridem::dem {

struct Bonds {  // i < j, ORIGINAL particle ids
  std::vector<int> i, j;
  std::vector<double> rest_length;  // R_ij [length]
  std::vector<long> break_step;     // -1 while intact
  std::vector<double>
      breaking_strain;  // eps_b of each bond (Params' or its layers', setup.cpp) [-]
  std::vector<double> spring_constant;  // K of each bond [mass/time^2]
};

struct Geometry {
  double width = 0;             // [length]
  double basement_top_y = 0;    // initial basement top (0)
  double tip_x = 0, tip_y = 0;  // initial fault tip, on the basement top mid-model
  double fault_dip_rad = 0;
  // Hanging-wall motion per unit (signed) slip: up-dip, (cos dip, sin dip).
  Eigen::Vector2d up_dip() const {
    return Eigen::Vector2d(std::cos(fault_dip_rad), std::sin(fault_dip_rad));
  }
  // The basement's convex corner on the fault after a signed slip s (> 0 reverse, < 0 normal):
  // the upper end of the exposed fault face, where the cover's fault roots. Reverse: the
  // hanging-wall corner, moved up-dip to tip + s (cos d, sin d); normal: the footwall corner at
  // the initial tip (the hanging wall drops away from it and exposes the footwall's face).
  Eigen::Vector2d fault_corner(double s) const {
    return Eigen::Vector2d(tip_x, tip_y) + (s > 0 ? s : 0.0) * up_dip();
  }
};

// What the constructor sets up (tests switch parts off; runs use the defaults).
struct SetupOptions {
  bool bond = true;   // bond settled neighbours
  bool weld = true;   // weld discs near the basement top and the side walls
  bool walls = true;  // basement surfaces and side walls repel discs
  // Laboratory grips (dem/lab.hpp) when > 0 [length]: instead of the basement welding (`weld` is
  // then ignored), discs whose centre lies within grip_height of the lowest centre are welded to
  // a fixed bottom grip (Kind::welded_footwall), those within grip_height of the highest centre to
  // the top grip (Kind::welded_hanging_wall), which moves along +y by the signed slip.
  double grip_height = 0;
};

class Simulation {
 public:
  Simulation(const Params&, const Assembly&);
  Simulation(const Params&, const Assembly&, const SetupOptions&);
  Simulation(const Simulation&);
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(const Simulation&);
  Simulation& operator=(Simulation&&) noexcept;
  ~Simulation();

  const Params& params() const;
  const Geometry& geometry() const;
  long step() const;
  double slip() const;  // hanging-wall displacement along the fault, up-dip
                        // positive: > 0 reverse, < 0 normal [length]
  double time() const;  // step * dt
  int particle_count() const;

  // All per-particle accessors use ORIGINAL ids (internal spatial renumbering undone).
  Eigen::Matrix2Xd positions() const;
  Eigen::Matrix2Xd velocities() const;
  Eigen::Matrix2Xd forces() const;  // total force incl. gravity, excl. damping, at step()
  Eigen::Matrix2Xd initial_positions() const;
  Eigen::VectorXd radii() const;
  Eigen::VectorXd masses() const;
  std::vector<Kind> kinds() const;
  std::vector<int> beds() const;
  std::vector<int> layers()
      const;                 // Params::layers index by initial centre height (0: homogeneous)
  double cover_top() const;  // the cover's top at set-up, above the basement top: where
                             // the top layer ends [length]
  Bonds bonds() const;       // with current break steps
  Eigen::Vector2d position(int id) const;  // of one disc (ORIGINAL id), no copy of the rest
  std::vector<int> broken_bonds() const;   // ids of the broken bonds, in id order
  std::pair<int, int> bond(int b) const;   // ORIGINAL ids of bond b's discs, i < j
  std::size_t broken_bond_count() const;
  std::size_t bond_count() const;
  double mean_bonds_per_particle() const;  // 2 * bonds / particles
  // Overburden against bond strength, G = (M g / W) / (K eps_b): the cover's weight per unit
  // width at its base (M the total disc mass, W the width; force per unit length in 2D) over the
  // tensile force per unit length at which bonds break, K eps_b (eq. 1: a bond of rest length R
  // breaks at K eps_b R; about one bond per R crosses a unit length). G << 1: cohesion holds
  // cliffs against gravity; G >> 1: gravity dominates. [-] A layered cover (Params::layers):
  // the largest over its layers of (mass of the layer and those above it) g / W / (K_l eps_l).
  double gravity_number() const;
  int max_coordination() const;     // most bonds on one disc
  double critical_dt() const;       // 2 / sqrt(z_max K_max / m_min) for this assembly [time]
  double kinetic_energy() const;    // sum m v^2 / 2 (free discs)
  double potential_energy() const;  // springs + contacts + walls + gravity (free discs)
  double max_free_speed() const;
  long neighbour_rebuilds() const;

  // Growth strata (dem/growth.hpp; none unless Params::growth_rate > 0). Discs and bonds of a
  // growth bed are appended at its event: ids n, n+1, ... and bond ids after the last.
  std::vector<long> deposited_steps() const;    // per disc: -1 pre-growth, else its deposition step
  std::vector<long> bond_formed_steps() const;  // per bond: -1 initial, else the step it formed
  std::vector<GrowthBed> growth_beds() const;   // the events so far, in order

  // Laboratory loading (dem/lab.hpp): a constant external force on each disc (original ids,
  // [mass length/time^2]), added to its pair forces from the next step on; a 0-column matrix
  // removes it. Not checkpointed; runs never set it.
  void set_external_forces(const Eigen::Matrix2Xd&);
  // The force the free discs exert on the welded discs of `block` through their bonds and
  // contacts at the current positions (the reaction a grip or block feels) [mass length/time^2].
  Eigen::Vector2d block_reaction(Kind block) const;

  // Tests: set velocities of free discs (original ids); welded ones keep their block velocity.
  void set_velocities(const Eigen::Matrix2Xd&);
  void set_threads(int threads);  // results do not depend on it (bitwise)

  // n velocity-Verlet steps, breaking checked every step. A position or velocity that becomes
  // NaN or infinite stops it with NonFiniteState (dem/errors.hpp) within a step: at the first
  // step whose positions are not finite (docs/dem.md "Blow-up"); the simulation stays at that
  // step.
  void advance(long n);
  // Throws NonFiniteState if a position or velocity is not finite now (dem::run calls it before
  // the observers of every event step, so that no frame records a blown-up state).
  void check_finite() const;

  // Rigid blocks at the current slip, as closed polygons (counter-clockwise), for plots/tests.
  // The basement is drawn down to y = -basement_depth.
  std::vector<Eigen::Vector2d> hanging_wall_outline() const;
  std::vector<Eigen::Vector2d> footwall_outline() const;
  double basement_depth() const;
  // Signed distance of a point above the basement surface (negative = inside the basement).
  double height_above_basement(const Eigen::Vector2d&) const;

  // Observer state kept with the simulation so that a resumed run reproduces windows that
  // started before the resume point (see run()).
  void record_window_start(long start_step);  // stores positions() under start_step
  const Eigen::Matrix2Xd* window_start(long start_step) const;  // nullptr if absent
  void forget_window_start(long start_step);

  // Checkpoint: bitwise-exact resume.
  void save_checkpoint(std::ostream&) const;
  static Simulation load_checkpoint(
      std::istream&, const Params&);  // std::invalid_argument if
                                      // truncated, foreign, or written with other Params

  // Reference all-pairs contact search (tests): ORIGINAL-id pairs (i<j) of discs that are
  // unbonded and overlap (r < r_i + r_j), computed by brute force / from the Verlet list.
  std::vector<std::pair<int, int>> overlapping_contacts_all_pairs() const;
  std::vector<std::pair<int, int>> overlapping_contacts_verlet() const;

  struct State;  // internal (dem/src)
 private:
  Simulation();
  std::unique_ptr<State> s_;
};

}  // namespace tridem::dem
