#pragma once
// The pair force law of the bonded-disc DEM, Finch, Hardy & Gawthorpe (2003) eq. 1, as one pure
// function of the pair's geometry: the vectorised pair loop (dem/src/forces.cpp), the potential
// energy and the tests all call it (DESIGN section 7: HOOMD-blue's evaluator, JAX-MD's
// soft_sphere). Branch-free, so that the pair loop vectorises.
#include <cmath>
#include <limits>

namespace tridem::dem {

// Force along the line of centres, F = K (r - R), positive = attraction (pulls the pair
// together), negative = repulsion [mass length/time^2]; and the bond's state after this step.
struct PairForce {
  double force;
  double intact;   // 1 intact bond, 0 broken bond or plain contact
};

// Paper eq. 1 and section 2.1. r: distance of the centres, R: equilibrium separation (R_ij of a
// bond, r_i + r_j of a contact) [length]; break_extension = eps_b R [length]; K [mass/time^2];
// intact: 1 for an intact bond, 0 for a broken bond or a contact. An intact bond acts both ways
// and breaks, irreversibly, the first time r - R > eps_b R (tension only); a broken bond or a
// contact only repels, while r < R.
inline PairForce pair_law(double r, double R, double break_extension, double K, double intact) {
  const double extension = r - R;
  const double broke = extension > break_extension ? intact : 0.0;
  const double still_intact = intact - broke;
  const double f = K * extension;
  return {f < 0.0 ? f : still_intact * f, still_intact};
}

// Energy of the pair_law spring, K (r - R)^2 / 2 while it acts (intact, or r < R) [mass length^2/time^2].
inline double pair_energy(double r, double R, double K, bool intact) {
  const double extension = r - R;
  return intact || extension < 0 ? 0.5 * K * extension * extension : 0.0;
}

// pair_law without breaking: the force of an intact bond (tension_allowed) or of a broken bond /
// contact.
inline double pair_force(double r, double R, double K, bool tension_allowed) {
  return pair_law(r, R, std::numeric_limits<double>::infinity(), K, tension_allowed ? 1.0 : 0.0).force;
}
// pair_law's break criterion: r - R > eps_b R.
inline bool bond_breaks(double r, double R, double eps_b) { return pair_law(r, R, eps_b * R, 1.0, 1.0).intact == 0.0; }

// Critical velocity-Verlet step 2/omega_max of discs held by these springs: velocity Verlet is
// stable for omega_max dt < 2, and a disc of mass m_min held by z springs K has
// omega_max <= sqrt(z K / m_min) (Allen & Tildesley 1987, sec. 3.2) [time].
inline double critical_dt(int coordination, double K, double min_mass) {
  return 2.0 / std::sqrt(coordination * K / min_mass);
}

}  // namespace tridem::dem
