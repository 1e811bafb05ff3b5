#pragma once
// Numerical laboratory tests of the bonded cover (docs/lab.md): a rectangular bonded sample
// (deposited as a cover is, bonded with the run's equilibrium rule, tested at gravity 0) at a
// resolution k (dem::refined), pulled in uniaxial tension or compressed biaxially at a
// confining stress. Stresses are 2D: force per length [mass/time^2], as K eps_b.
#include <vector>

#include "dem/assembly.hpp"
#include "dem/params.hpp"

namespace tridem::dem {

enum class LabTest { tension, compression };

struct LabSample {
  Params params;                // the test's: refined to k, gravity 0
  Assembly assembly;            // settled, not bonded
  double width = 0;             // deposit width W [length]
  double height = 0;            // lowest disc bottom to highest disc top H [length]
  double packing_fraction = 0;  // disc area / (W H) [-]
};

// The lab sample's model at k = 1: `model` (K, nu, eps_b, equilibrium, seed, density, dt, ...)
// with a cover of width x height: cover_thickness = height, particles from the area at
// packing_fraction_estimate, gravity 0 (the deposit settles under settle_gravity and relaxes
// unloaded, so the bonded sample starts free of the overburden prestress a cover carries).
Params lab_standard(const Params& model, double width, double height);
// Deposits (build_assembly) refined(lab_standard(model, width, height), k).
LabSample make_lab_sample(const Params& model, double k, double width, double height);

// The grip velocity at which the viscous drag -nu v of the moving half of the sample is a
// fraction `drag_fraction` of K eps_b: with the linear velocity profile of quasi-static loading
// the discs' drag per unit width is nu n_A V H / 2 (n_A = packing fraction / mean disc area
// discs per area; held by dem::refined), so V = 2 f K eps_b / (nu n_A H), capped at the run's
// loading velocity slip_per_step / dt [length/time]. `p` at k = 1.
double quasi_static_velocity(const Params& p, double height, double packing_fraction,
                             double drag_fraction);

struct LabLoading {
  double velocity = 0;         // grip velocity at k = 1 units [length/time] (held by refined)
  double max_strain = 0;       // stop at this strain [-]; 0: 4 eps_b (tension), 8 eps_b (compr.)
  double stop_fraction = 0.5;  // stop when the stress falls below this x peak after the peak
  double peak_window = 0;      // or when no new peak came for this strain; 0: 2 eps_b
  double strain_step = 0;      // strain between curve points [-]; 0: eps_b / 50
  int threads = 1;
};

struct StressStrain {
  std::vector<double> strain;  // grip separation change / initial grip separation [-]
  std::vector<double> stress;  // grip reaction / width, tension or compression positive
  std::vector<long> broken;    // broken bonds
};

struct LineFit {
  double slope = 0, intercept = 0, r2 = 0;
  int points = 0;
};

struct LabResult {
  LabTest test = LabTest::tension;
  double confining = 0;  // s3 [force/length]
  StressStrain curve;
  double peak_stress = 0, strain_at_peak = 0;
  LineFit elastic;  // youngs modulus = elastic.slope
  double velocity = 0;
  long steps = 0;
  double gauge_length = 0;         // initial grip separation: the strain's length [length]
  double bonds_per_free_disc = 0;  // 2 bonds / free discs (bonds to grips included) [-]
  int particles = 0, grip_particles = 0;
  long bonds = 0, broken_at_peak = 0;
};

LabResult tension_test(const LabSample&, const LabLoading&);
// Confining stress s3 >= 0 [force/length]: a horizontal force s3 h on the outermost free disc on
// each side of every band of height h (two large diameters) of the sample, pointing inwards,
// updated at every curve point (docs/lab.md "Confinement").
LabResult compression_test(const LabSample&, double confining, const LabLoading&);

// Least squares y = slope x + intercept; r2 = 1 - SS_res / SS_tot.
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);
// Young's modulus: the least-squares slope of the curve's points before the peak whose stress
// lies in [lo, hi] x peak stress (defaults 10 % and 40 %).
LineFit elastic_slope(const StressStrain&, double lo = 0.1, double hi = 0.4);

// Mohr-Coulomb envelope through peak stresses: s1 = C0 + N s3, N = tan^2(45 deg + phi / 2)
// (Jaeger, Cook & Zimmerman 2007, eq. 4.6.3), least squares over >= 2 distinct s3.
struct MohrCoulomb {
  double ucs = 0;  // intercept C0 [force/length]
  double N = 0;
  double phi_deg = 0;  // 2 atan(sqrt N) - 90; NaN when N <= 0
  double r2 = 0;
};
MohrCoulomb fit_mohr_coulomb(const std::vector<double>& s3, const std::vector<double>& s1);

// A model stress in physical units, holding the gravity number: the model stress as a height of
// cover, sigma / (rho_bulk g_model) [length units], times L metres per unit, rho_rock and g_earth
// [Pa]. rho_bulk: the model's bulk areal density (density x packing fraction) [mass/length^2].
double physical_stress_pa(double sigma_model, double bulk_density_model, double gravity_model,
                          double metres_per_unit, double rock_density, double g_earth = 9.81);

}  // namespace tridem::dem
