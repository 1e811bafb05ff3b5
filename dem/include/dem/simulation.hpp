#pragma once
// The bonded-disc DEM (Finch, Hardy & Gawthorpe 2003, section 2): pair force law eq. 1
// (dem/force_law.hpp), total force eq. 3 with damping -nu v and gravity, velocity Verlet eq. 4,
// rigid basement blocks with a fault of dip delta through the tip at the basement top (DESIGN
// section 3 conventions: X right, Y up, fault rising to the right, hanging wall on the left
// moving up-dip).
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <iosfwd>
#include <map>
#include <memory>
#include <vector>

#include "dem/assembly.hpp"
#include "dem/params.hpp"

namespace tridem::dem {

struct Bonds {                        // i < j, ORIGINAL particle ids
  std::vector<int> i, j;
  std::vector<double> rest_length;    // R_ij [length]
  std::vector<long> break_step;       // -1 while intact
};

struct Geometry {
  double width = 0;                   // [length]
  double basement_top_y = 0;          // initial basement top (0)
  double tip_x = 0, tip_y = 0;        // initial fault tip, on the basement top mid-model
  double fault_dip_rad = 0;
  // Hanging-wall motion per unit slip: up-dip, (cos dip, sin dip).
  Eigen::Vector2d up_dip() const { return Eigen::Vector2d(std::cos(fault_dip_rad), std::sin(fault_dip_rad)); }
};

// What the constructor sets up (tests switch parts off; runs use the defaults).
struct SetupOptions {
  bool bond = true;                   // bond settled neighbours
  bool weld = true;                   // weld discs near the basement top and the side walls
  bool walls = true;                  // basement surfaces and side walls repel discs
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
  double slip() const;                 // hanging-wall displacement along the fault [length]
  double time() const;                 // step * dt
  int particle_count() const;

  // All per-particle accessors use ORIGINAL ids (internal spatial renumbering undone).
  Eigen::Matrix2Xd positions() const;
  Eigen::Matrix2Xd velocities() const;
  Eigen::Matrix2Xd forces() const;     // total force incl. gravity, excl. damping, at step()
  Eigen::Matrix2Xd initial_positions() const;
  Eigen::VectorXd radii() const;
  Eigen::VectorXd masses() const;
  std::vector<Kind> kinds() const;
  std::vector<int> beds() const;
  Bonds bonds() const;                 // with current break steps
  std::size_t broken_bond_count() const;
  std::size_t bond_count() const;
  double mean_bonds_per_particle() const;   // 2 * bonds / particles
  int max_coordination() const;             // most bonds on one disc
  double critical_dt() const;               // 2 / sqrt(z_max K / m_min) for this assembly [time]
  double kinetic_energy() const;            // sum m v^2 / 2 (free discs)
  double potential_energy() const;          // springs + contacts + walls + gravity (free discs)
  double max_free_speed() const;
  long neighbour_rebuilds() const;

  // Tests: set velocities of free discs (original ids); welded ones keep their block velocity.
  void set_velocities(const Eigen::Matrix2Xd&);
  void set_threads(int threads);       // results do not depend on it (bitwise)

  void advance(long n);                // n velocity-Verlet steps, breaking checked every step

  // Rigid blocks at the current slip, as closed polygons (counter-clockwise), for plots/tests.
  // The basement is drawn down to y = -basement_depth.
  std::vector<Eigen::Vector2d> hanging_wall_outline() const;
  std::vector<Eigen::Vector2d> footwall_outline() const;
  double basement_depth() const;
  // Signed distance of a point above the basement surface (negative = inside the basement).
  double height_above_basement(const Eigen::Vector2d&) const;

  // Observer state kept with the simulation so that a resumed run reproduces windows that
  // started before the resume point (see run()).
  void record_window_start(long start_step);           // stores positions() under start_step
  const Eigen::Matrix2Xd* window_start(long start_step) const;   // nullptr if absent
  void forget_window_start(long start_step);

  // Checkpoint: bitwise-exact resume.
  void save_checkpoint(std::ostream&) const;
  static Simulation load_checkpoint(std::istream&, const Params&);  // std::invalid_argument if
                                       // truncated, foreign, or written with other Params

  // Reference all-pairs contact search (tests): ORIGINAL-id pairs (i<j) of discs that are
  // unbonded and overlap (r < r_i + r_j), computed by brute force / from the Verlet list.
  std::vector<std::pair<int, int>> overlapping_contacts_all_pairs() const;
  std::vector<std::pair<int, int>> overlapping_contacts_verlet() const;

  struct State;                        // internal (dem/src)
 private:
  Simulation();
  std::unique_ptr<State> s_;
};

}  // namespace tridem::dem
