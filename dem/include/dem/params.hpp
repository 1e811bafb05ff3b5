#pragma once
// Parameters of the 2D bonded-disc DEM of Finch, Hardy & Gawthorpe (2003), section 2.
// Model ("lattice") units throughout: 1 length unit = 250 m (paper); time and mass units are the
// model's own (mass = density * pi * r^2, density 1). Angles are radians here; every interface
// outside the library (CLI, files, messages) uses degrees.
//
// kParamTable below declares every field once: its key (CLI flag and TOML key of `tridem
// simulate`), unit, rule (validate()), what it changes (checkpoint fingerprint, config hash,
// assembly cache key) and help text. apps/config generates flags, config keys, the resolved
// config and the cache key from it.
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

namespace tridem::dem {

// Equilibrium separation R_ij of a bond.
enum class Equilibrium {
  settled,  // R_ij = distance in the settled assembly (paper, section 2.1)
  radii,    // R_ij = r_i + r_j (lattice-solid / ESyS-Particle convention)
  contact   // R_ij = max(d, r_i + r_j): each bond takes over the force its contact carried, so the
            // bonded cover starts in the settled force balance and does not compact a second time
};
inline constexpr std::pair<std::string_view, Equilibrium> kEquilibriumNames[] = {
    {"settled", Equilibrium::settled},
    {"radii", Equilibrium::radii},
    {"contact", Equilibrium::contact}};

// Which way the hanging wall moves along the basement fault: up-dip (reverse, the paper's
// contraction) or down-dip (normal, extension). Slips are signed by it: > 0 reverse, < 0 normal
// (the trishear convention, docs/trishear.md).
enum class Sense { reverse, normal };
inline constexpr std::pair<std::string_view, Sense> kSenseNames[] = {{"reverse", Sense::reverse},
                                                                     {"normal", Sense::normal}};
// +1 (reverse) or -1 (normal): the sign of the slip. Multiplying by it is exact, so a reverse
// run's numbers are those of a run that never heard of a sense.
constexpr double slip_sign(Sense sense) {
  return sense == Sense::normal ? -1.0 : 1.0;
}

// How a disc moves: integrated, or prescribed with one of the rigid basement blocks.
enum class Kind : std::int8_t { free = 0, welded_footwall = 1, welded_hanging_wall = 2 };

// The one degree <-> radian conversion (degrees at the interfaces, radians inside), so a run's
// numbers do not depend on where an angle was converted.
constexpr double radians_from_degrees(double deg) {
  return deg * 3.14159265358979323846 / 180.0;
}
constexpr double degrees_from_radians(double rad) {
  return rad * 180.0 / 3.14159265358979323846;
}

// One bed of a mechanically layered cover (docs/dem.md "Layered cover"), listed bottom to top in
// Params::layers: its discs (by initial centre height) bond with this breaking strain and
// stiffness.
struct Layer {
  double thickness = 0;  // [length]; the top layer reaches the cover top whatever its thickness
  double breaking_strain = 0;  // eps_b of the bonds inside the layer [-]
  double spring_constant = 0;  // K of its discs [mass/time^2]
};

struct Params {
  // ---- assembly --------------------------------------------------------------------------
  int particles = 5925;           // discs in the cover (paper: 5,925)
  std::uint64_t seed = 1;         // assembly RNG seed
  double cover_thickness = 40.0;  // target cover thickness [length]; 1 unit = 250 m
  double density = 1.0;           // areal density: mass = density * pi * r^2 [mass/length^2]
  bool unit_mass = false;         // option: every disc has mass 1
  // Radii are drawn from {0.5, 0.7, 0.9, 1.0} [length] (paper) in equal numbers (the paper
  // gives no fractions; documented in docs/dem.md); trimming the deposit to `particles` discs
  // with one flat cut leaves the four counts equal to within a few per cent.
  double settle_gravity = 0.05;   // gravity while the assembly is deposited [length/time^2]
  double settle_viscosity = 0.5;  // nu while depositing: damping force -nu v [mass/time]
  double packing_fraction_estimate = 0.835;  // used to choose the width from the particle count
  // Disc refinement k: the radii are kRadii / k [-]. Set by dem::refined() (resolution.hpp), which
  // scales the other numerical parameters so that the continuum material stays the same.
  double resolution = 1.0;

  // ---- force law, paper eq. 1 and 3 ---------------------------------------------------------
  double spring_constant = 20.0;  // K [mass/time^2]
  double breaking_strain = 0.05;  // eps_b: bond breaks when r - R_ij > eps_b R_ij
  double viscosity = 3.0;         // nu: damping force -nu v [mass/time]
  // g [length/time^2], -y. Not given by the paper; calibrated on the standard model (45 deg,
  // eps_b 0.05, 3 packings per value, docs/calibration.md): 0.032, gravity number G = 1.16.
  double gravity = 0.032;
  // Calibrated with gravity (docs/calibration.md): `settled` compacts the bonded cover a second
  // time under g (40 -> 37.8 units at g 0.064), `contact` keeps it ca. 40 units thick.
  Equilibrium equilibrium = Equilibrium::contact;
  double bond_gap = 0.05;  // neighbours with gap < bond_gap*(r_i+r_j) are bonded [-]

  // ---- basement, welding, loading and time ------------------------------------------------
  double fault_dip = radians_from_degrees(45.0);  // basement fault dip [rad], in (0, pi/2)
  Sense sense = Sense::reverse;   // the hanging wall moves up (reverse) or down (normal) the fault
  double weld_distance = 1.5;     // discs whose centre lies within this distance of the
                                  // basement top or a side wall are welded [length]
  long steps = 1056000;           // total steps (paper: 1,056,000)
  double slip_per_step = 2.5e-5;  // hanging-wall displacement along the fault per step, in the
                                  // direction `sense` gives [length]
  double dt = 0.05;               // time step [time]; must be <= dt_safety * critical dt
  double dt_safety = 0.5;         // accepted fraction of the critical step 2/omega_max
  double skin = 0.4;              // Verlet-list skin [length]

  // ---- observers --------------------------------------------------------------------------
  std::vector<long> frame_steps = {330000, 660000, 858000, 1056000};
  std::vector<std::pair<long, long>> displacement_windows = {{132000, 165000}, {660000, 693000}};
  int beds = 10;          // marker beds by initial height (visual only)
  long tip_every = 1000;  // fault-tip sample interval [steps]
  double tip_band = 3.0;  // half-width of the band around the fault line [length]
  double tip_link = 2.5;  // max gap between broken bonds of one zone [length]

  // ---- growth strata (docs/dem.md "Growth strata") -----------------------------------------
  // Base-level mode: the depositional level starts at the cover's initial thickness and rises by
  // growth_rate per unit |slip|, by growth_layer per deposition event; each event fills the space
  // between the surface and the level with new discs (one marker bed), bonded after
  // growth_settle_steps. growth_rate = 0: no growth, and no growth field is listed or hashed.
  double growth_rate = 0.0;           // sediment thickness per unit |slip| [length/length]
  double growth_layer = 2.0;          // level rise per deposition event [length]
  long growth_settle_steps = 25000;   // steps from a deposition to the bonding of its discs
  double growth_breaking_strain = 0;  // eps_b of the growth beds' bonds; 0: breaking_strain

  int threads = 1;  // OpenMP threads; results are bitwise identical for any count

  // ---- layered cover (not rows of kParamTable: a list of tables; docs/dem.md "Layered cover") ---
  // Bottom to top from the basement top; empty: a homogeneous cover of breaking_strain and
  // spring_constant. A bond inside a layer takes the layer's eps_b; a bond across a boundary
  // takes interface_breaking_strain, or without it (0) the smaller of its two layers' eps_b. A pair
  // of discs of stiffness K_a, K_b acts with the series constant 2 K_a K_b / (K_a + K_b).
  std::vector<Layer> layers;
  double interface_breaking_strain = 0;  // [-]; 0: none (the weaker layer's eps_b)

  // Throws std::invalid_argument("<field> = <value>: <rule>") on the first bad field, in table
  // order (angles quoted in degrees as "<field>_deg").
  void validate() const;

  // Mass of a disc of radius r: density pi r^2, or 1 with unit_mass [mass].
  double disc_mass(double r) const;
  // Mass of the lightest possible disc (r = 0.5 / resolution) [mass].
  double min_mass() const;
  // Radius of size class c (0..3): kRadii[c] / resolution [length].
  double disc_radius(int size_class) const;
  double max_radius() const;  // kMaxRadius / resolution [length]
  // Mean area of the four radii drawn in equal numbers, pi sum r^2 / 4 [length^2].
  double mean_disc_area() const;
  // The narrowest cover a deposition makes: 8 r_max wide [length] (dem/src/assembly.cpp).
  double min_cover_width() const;
  // Critical Verlet step 2/omega_max, omega_max = sqrt(z K / m_min), for coordination z and the
  // stiffest K (spring_constant, or the stiffest layer's) [time].
  double critical_dt(int max_coordination) const;
  // The largest K of the run: spring_constant, or the stiffest layer's when layered.
  double stiffest_spring_constant() const;
};

// Radii of the four disc sizes (paper, section 2.1) [length].
inline constexpr double kRadii[4] = {0.5, 0.7, 0.9, 1.0};
inline constexpr double kMaxRadius = 1.0;
// Coordination assumed by Params::validate() before an assembly exists (dense 2D packing).
inline constexpr int kAssumedMaxCoordination = 7;

// ---- the parameter table ---------------------------------------------------------------------

// A field's rule. Numbers must also be finite where the text says so; NaN fails every rule.
struct Rule {
  enum class Test : std::uint8_t { none, greater, at_least, positive, non_negative, interval };
  Test test = Test::none;
  double lo = 0, hi = std::numeric_limits<double>::infinity();  // interval, or the upper bound
  char open = '(', close = ')';           // interval ends: '(' / ')' open, '[' / ']' closed
  std::string_view note = {};             // after the rule: unit of the bounds, or why
  void (*also)(const Params&) = nullptr;  // a rule on several fields, checked after this one

  // Whether `value` (in the unit of the bounds) obeys the rule, and if not, what it breaks:
  // "must be > 0", "must be a finite number >= 0", "must lie in (0, 90) degrees", ...
  bool holds(double value) const;
  std::string text(double value) const;
  constexpr Rule and_also(void (*rule)(const Params&)) const {
    Rule r = *this;
    r.also = rule;
    return r;
  }
};
constexpr Rule greater_than(double n, double at_most = std::numeric_limits<double>::infinity(),
                            std::string_view why = {}) {
  return {.test = Rule::Test::greater, .lo = n, .hi = at_most, .note = why};
}
constexpr Rule at_least(double n) {
  return {.test = Rule::Test::at_least, .lo = n};
}
constexpr Rule positive(double at_most = std::numeric_limits<double>::infinity(),
                        std::string_view why = {}) {
  return {.test = Rule::Test::positive, .hi = at_most, .note = why};
}
constexpr Rule non_negative() {
  return {.test = Rule::Test::non_negative};
}
constexpr Rule within(char open, double lo, double hi, char close, std::string_view note = {}) {
  return {
      .test = Rule::Test::interval, .lo = lo, .hi = hi, .open = open, .close = close, .note = note};
}
constexpr Rule checked_by(void (*rule)(const Params&)) {
  return Rule{}.and_also(rule);
}

// Rules on several fields (defined in params.cpp).
void check_stable_dt(const Params&);
// Not a rule of validate() (unit tests load tiny models hard on purpose): what a deposition
// needs (the discs fill the cover's thickness, and the cover settles under its own weight),
// checked by the commands that deposit a cover (simulate, bench).
void check_gravity_load(const Params&);
void check_frame_steps(const Params&);
void check_displacement_windows(const Params&);
// layers and interface_breaking_strain: "layers[k].breaking_strain = -1: must be a finite number >
// 0".
void check_layers(const Params&);

// What a parameter changes.
enum class Effect : std::uint8_t {
  none,        // nothing in the results (threads): not hashed
  output,      // what a run records, not its trajectory: in the config hash only
  trajectory,  // the numbers: in the checkpoint fingerprint and the config hash
};

template <class T>
struct ParamSpec {
  T Params::*member;
  std::string_view field;  // struct field (validate()'s messages; angles add "_deg")
  std::string_view key;    // `tridem simulate` flag (--key) and config key; "" = library only
  std::string_view unit;   // at the interface; "deg": a radian field given in degrees
  Rule rule;
  Effect effect;
  int assembly_key;  // position in the assembly cache key (1, 2, ...); 0: not in it
  std::string_view help;

  constexpr bool in_degrees() const { return unit == "deg"; }
  // "" if `value` (in the field's unit) obeys the rule, else what it breaks. An angle's bounds
  // are written in degrees and compared in radians: radians_from_degrees(90) itself is refused.
  std::string broken_by(double value) const {
    if (!in_degrees()) return rule.holds(value) ? std::string() : rule.text(value);
    Rule radians = rule;
    radians.lo = radians_from_degrees(rule.lo);
    radians.hi = radians_from_degrees(rule.hi);
    return radians.holds(value) ? std::string() : rule.text(degrees_from_radians(value));
  }
  // The field as messages name it: angles are quoted in degrees as "<field>_deg".
  std::string message_name() const { return std::string(field) + (in_degrees() ? "_deg" : ""); }
};

template <class T>
constexpr ParamSpec<T> param(T Params::*member, std::string_view field, std::string_view key,
                             std::string_view unit, Rule rule, Effect effect, int assembly_key,
                             std::string_view help) {
  return {member, field, key, unit, rule, effect, assembly_key, help};
}

// In this order: validate() checks, the resolved config lists, the fingerprint holds.
inline constexpr std::tuple kParamTable{
    //    member, field, key, unit, rule, effect, assembly key position, help
    param(&Params::particles, "particles", "particles", "",
          greater_than(0, 1e7,
                       "(1e7 discs x the paper's 1e6 steps take a day at 1e8 particle-steps/s)"),
          Effect::trajectory, 1, "discs in the cover (paper: 5925)"),
    param(&Params::seed, "seed", "seed", "", Rule{}, Effect::trajectory, 2, "assembly random seed"),
    param(&Params::cover_thickness, "cover_thickness", "cover-thickness", "length", positive(),
          Effect::trajectory, 3, "cover thickness (1 length unit = 250 m)"),
    param(&Params::density, "density", "density", "mass/length^2", positive(), Effect::trajectory,
          5, "disc mass = density*pi*r^2"),
    param(&Params::unit_mass, "unit_mass", "unit-mass", "", Rule{}, Effect::trajectory, 6,
          "every disc has mass 1"),
    param(&Params::spring_constant, "spring_constant", "K", "mass/time^2", positive(),
          Effect::trajectory, 7, "spring constant K (paper eq. 1)"),
    param(&Params::settle_gravity, "settle_gravity", "", "length/time^2", non_negative(),
          Effect::trajectory, 8, "gravity while the assembly is deposited"),
    param(&Params::settle_viscosity, "settle_viscosity", "", "mass/time", positive(),
          Effect::trajectory, 9, "damping coefficient nu while depositing (rate nu/m)"),
    param(&Params::packing_fraction_estimate, "packing_fraction_estimate", "", "",
          within('(', 0.3, 0.95, ')'), Effect::trajectory, 10,
          "packing fraction that chooses the width from the particle count"),
    param(&Params::resolution, "resolution", "resolution", "", within('[', 1, 8, ']'),
          Effect::trajectory, 12,
          "disc refinement k: radii divided by k in the same geometry, every other parameter "
          "scaled so that the material stays the same (docs/dem.md \"Resolution\"); the other "
          "keys are given at k = 1"),
    param(&Params::breaking_strain, "breaking_strain", "breaking-strain", "", positive(),
          Effect::trajectory, 0, "bond breaking strain eps_b (paper eq. 1)"),
    param(&Params::viscosity, "viscosity", "viscosity", "mass/time", non_negative(),
          Effect::trajectory, 0, "damping nu (paper eq. 3)"),
    param(&Params::gravity, "gravity", "gravity", "length/time^2", non_negative(),
          Effect::trajectory, 4, "gravitational acceleration g"),
    param(&Params::equilibrium, "equilibrium", "equilibrium", "", Rule{}, Effect::trajectory, 0,
          "bond rest length: settled (pair distance after settling, paper) | radii (r_i + r_j) | "
          "contact "
          "(max of the two: the bond carries its contact's load)"),
    param(&Params::bond_gap, "bond_gap", "bond-gap", "",
          within('[', 0, 0.5, ')', "(fraction of r_i + r_j)"), Effect::trajectory, 0,
          "bond neighbours with gap < bond-gap*(r_i + r_j)"),
    param(&Params::fault_dip, "fault_dip", "dip", "deg", within('(', 0, 90, ')', "degrees"),
          Effect::trajectory, 0, "basement fault dip, in (0, 90)"),
    param(&Params::sense, "sense", "sense", "", Rule{}, Effect::trajectory, 0,
          "fault sense: reverse (the hanging wall moves up the fault) | normal (down the fault)"),
    param(&Params::steps, "steps", "steps", "", greater_than(0), Effect::output, 0,
          "time steps to run"),
    param(&Params::slip_per_step, "slip_per_step", "slip-per-step", "length",
          within('[', 0, 0.05, ']', "(a tenth of the smallest disc radius per step)"),
          Effect::trajectory, 0, "hanging-wall slip per step"),
    param(&Params::dt_safety, "dt_safety", "", "", within('(', 0, 1, ']'), Effect::trajectory, 0,
          "accepted fraction of the critical step 2/omega_max"),
    param(&Params::dt, "dt", "dt", "time", positive().and_also(check_stable_dt), Effect::trajectory,
          11, "time step"),
    param(&Params::skin, "skin", "", "length", positive(2.0, "(one disc diameter)"),
          Effect::trajectory, 0, "Verlet-list skin"),
    param(&Params::beds, "beds", "beds", "", at_least(1), Effect::trajectory, 0,
          "marker beds (visual only)"),
    param(&Params::tip_every, "tip_every", "tip-every", "steps", greater_than(0), Effect::output, 0,
          "fault-tip sample interval"),
    param(&Params::tip_band, "tip_band", "tip-band", "length", positive(), Effect::output, 0,
          "fault-tip tracker: half-width of the band around the fault"),
    param(&Params::tip_link, "tip_link", "tip-link", "length", positive(), Effect::output, 0,
          "fault-tip tracker: max gap between broken bonds of one zone"),
    param(&Params::weld_distance, "weld_distance", "weld-distance", "length", non_negative(),
          Effect::trajectory, 0,
          "discs within this distance of the basement top or a side wall are welded"),
    param(&Params::frame_steps, "frame_steps", "frames", "", checked_by(check_frame_steps),
          Effect::output, 0,
          "steps to store as frames, comma list (default: paper frames up to --steps; the last "
          "step is always "
          "stored)"),
    param(&Params::displacement_windows, "displacement_windows", "windows", "",
          checked_by(check_displacement_windows), Effect::output, 0,
          "displacement windows a_b, comma list, or none (default: 132000_165000,660000_693000 up "
          "to --steps)"),
    param(&Params::growth_rate, "growth_rate", "growth-rate", "length/length", at_least(0),
          Effect::trajectory, 0,
          "growth strata: sediment thickness deposited per unit of slip (0: no growth)"),
    param(
        &Params::growth_layer, "growth_layer", "growth-layer", "length", greater_than(0),
        Effect::trajectory, 0,
        "growth strata: rise of the depositional level per deposition event (one growth bed each)"),
    param(&Params::growth_settle_steps, "growth_settle_steps", "growth-settle-steps", "steps",
          at_least(0), Effect::trajectory, 0,
          "growth strata: steps from a deposition to the bonding of its discs"),
    param(&Params::growth_breaking_strain, "growth_breaking_strain", "growth-breaking-strain", "",
          at_least(0), Effect::trajectory, 0,
          "growth strata: breaking strain of the growth beds' bonds (0: --breaking-strain)"),
    param(&Params::threads, "threads", "threads", "", at_least(1), Effect::none, 0,
          "OpenMP threads (results do not depend on it)"),
};

// Calls f(spec) for every row of kParamTable, in order.
template <class F>
constexpr void for_each_param(F&& f) {
  std::apply([&](const auto&... spec) { (f(spec), ...); }, kParamTable);
}

// Whether a run deposits growth strata (Params::growth_rate > 0).
inline bool grows(const Params& p) {
  return p.growth_rate > 0;
}
// The breaking strain of the bonds formed in growth beds.
inline double growth_bond_strain(const Params& p) {
  return p.growth_breaking_strain > 0 ? p.growth_breaking_strain : p.breaking_strain;
}
// Whether a table row is listed (resolved config, config hash, fingerprint) for these Params: the
// growth rows only in a growth run, so that runs without growth keep the hashes and checkpoints
// of the runs made before growth existed;
// `resolution` only when refined (k != 1), so the standard model keeps its hashes and cached
// assemblies.
inline bool listed(const Params& p, std::string_view field) {
  if (field == "resolution") return p.resolution != 1.0;
  return grows(p) || !field.starts_with("growth_");
}

// The values of every listed Effect::trajectory parameter, in table order, as doubles (the
// checkpoint fingerprint: a resumed run must have the same).
std::vector<double> trajectory_values(const Params&);

}  // namespace tridem::dem
