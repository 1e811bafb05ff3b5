#pragma once
// Parameters of the 2D bonded-disc DEM of Finch, Hardy & Gawthorpe (2003), section 2.
// Model ("lattice") units throughout: 1 length unit = 250 m (paper); time and mass units are the
// model's own (mass = density * pi * r^2, density 1). Every field is validated once by validate().
#include <cstdint>
#include <utility>
#include <vector>

namespace tridem::dem {

// Equilibrium separation R_ij of a bond.
enum class Equilibrium {
  settled,  // R_ij = distance in the settled assembly (paper, section 2.1)
  radii     // R_ij = r_i + r_j (lattice-solid / ESyS-Particle convention)
};

// How a disc moves: integrated, or prescribed with one of the rigid basement blocks.
enum class Kind : std::int8_t { free = 0, welded_footwall = 1, welded_hanging_wall = 2 };

struct Params {
  // ---- assembly --------------------------------------------------------------------------
  int particles = 5925;               // discs in the cover (paper: 5,925)
  std::uint64_t seed = 1;             // assembly RNG seed
  double cover_thickness = 40.0;      // target cover thickness [length]; 1 unit = 250 m
  double density = 1.0;               // areal density: mass = density * pi * r^2 [mass/length^2]
  bool unit_mass = false;             // option: every disc has mass 1
  // Radii are drawn from {0.5, 0.7, 0.9, 1.0} [length] (paper) in equal numbers (the paper
  // gives no fractions; documented in docs/dem.md); trimming the deposit to `particles` discs
  // with one flat cut leaves the four counts equal to within a few per cent.
  double settle_gravity = 0.05;       // gravity while the assembly is deposited [length/time^2]
  double settle_viscosity = 0.5;      // mass-proportional damping while depositing [1/time]
  double packing_fraction_estimate = 0.835; // used to choose the width from the particle count

  // ---- force law, paper eq. 1 and 3 ---------------------------------------------------------
  double spring_constant = 20.0;      // K [mass/time^2]
  double breaking_strain = 0.05;      // eps_b: bond breaks when r - R_ij > eps_b R_ij
  double viscosity = 3.0;             // nu: damping force -nu v [mass/time]
  double gravity = 0.008;             // g [length/time^2], -y; ~1 % compaction at the cover base
  Equilibrium equilibrium = Equilibrium::settled;
  double bond_gap = 0.05;             // neighbours with gap < bond_gap*(r_i+r_j) are bonded [-]

  // ---- basement, welding, loading and time ------------------------------------------------
  double fault_dip_deg = 45.0;        // basement fault dip [deg], in (0, 90)
  double weld_distance = 1.5;         // discs whose centre lies within this distance of the
                                      // basement top or a side wall are welded [length]
  long steps = 1056000;               // total steps (paper: 1,056,000)
  double slip_per_step = 2.5e-5;      // hanging-wall displacement along the fault per step [length]
  double dt = 0.05;                   // time step [time]; must be <= dt_safety * critical dt
  double dt_safety = 0.5;             // accepted fraction of the critical step 2/omega_max
  double skin = 0.4;                  // Verlet-list skin [length]

  // ---- observers --------------------------------------------------------------------------
  std::vector<long> frame_steps = {330000, 660000, 858000, 1056000};
  std::vector<std::pair<long, long>> displacement_windows = {{132000, 165000}, {660000, 693000}};
  int beds = 10;                      // marker beds by initial height (visual only)
  long tip_every = 1000;              // fault-tip sample interval [steps]
  double tip_band = 3.0;              // half-width of the band around the fault line [length]
  double tip_link = 2.5;              // max gap between broken bonds of one zone [length]

  int threads = 1;                    // OpenMP threads; results are bitwise identical for any count

  // Throws std::invalid_argument("<field> = <value>: <rule>") on the first bad field.
  void validate() const;

  // Mass of the lightest possible disc (r = 0.5) [mass].
  double min_mass() const;
  // Critical Verlet step 2/omega_max, omega_max = sqrt(z K / m_min), for coordination z [time].
  double critical_dt(int max_coordination) const;
};

// Radii of the four disc sizes (paper, section 2.1) [length].
inline constexpr double kRadii[4] = {0.5, 0.7, 0.9, 1.0};
inline constexpr double kMaxRadius = 1.0;
// Coordination assumed by Params::validate() before an assembly exists (dense 2D packing).
inline constexpr int kAssumedMaxCoordination = 7;

}  // namespace tridem::dem
