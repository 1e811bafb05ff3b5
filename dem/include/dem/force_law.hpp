#pragma once
// The pair force law of the bonded-disc DEM, Finch, Hardy & Gawthorpe (2003) eq. 1, as one pure
// function of the pair's geometry: the vectorised pair loop (dem/src/forces.cpp), the potential
// energy and the tests all call it (the architecture notes in docs/ARCHITECTURE.md: HOOMD-blue's
// evaluator, JAX-MD's soft_sphere). Branch-free and generic in its number type, so that the pair
// loop runs it on a vector of pairs at once.
#include <cmath>
#include <limits>

namespace tridem::dem {

// Comparisons and selection on doubles, as pair_law needs them; the integrator passes its own for
// a vector of pairs (dem/src/lanes.hpp).
struct ScalarMath {
  using Real = double;
  using Mask = bool;
  static Real zero() { return 0.0; }
  static Mask greater(Real a, Real b) { return a > b; }
  static Mask less(Real a, Real b) { return a < b; }
  static Real select(Mask m, Real a, Real b) { return m ? a : b; }
};

// Force along the line of centres, F = K (r - R), positive = attraction (pulls the pair
// together), negative = repulsion [mass length/time^2]; and the bond's state after this step.
template <class Real = double>
struct PairForceOf {
  Real force;
  Real intact;  // 1 intact bond, 0 broken bond or plain contact
};
using PairForce = PairForceOf<double>;

// Paper eq. 1 and section 2.1. r: distance of the centres, R: equilibrium separation (R_ij of a
// bond, r_i + r_j of a contact) [length]; break_extension = eps_b R [length]; K [mass/time^2];
// intact: 1 for an intact bond, 0 for a broken bond or a contact. An intact bond acts both ways
// and breaks, irreversibly, the first time r - R > eps_b R (tension only); a broken bond or a
// contact only repels, while r < R. Math::Real is a double or a vector of them (one pair a lane).
template <class Math = ScalarMath, class Real = typename Math::Real>
inline PairForceOf<Real> pair_law(Real r, Real R, Real break_extension, Real K, Real intact) {
  const Real extension = r - R;
  const Real broke = Math::select(Math::greater(extension, break_extension), intact, Math::zero());
  const Real still_intact = intact - broke;
  const Real f = K * extension;
  return {Math::select(Math::less(f, Math::zero()), f, still_intact * f), still_intact};
}

// Energy of the pair_law spring, K (r - R)^2 / 2 while it acts (intact, or r < R) [mass
// length^2/time^2].
inline double pair_energy(double r, double R, double K, bool intact) {
  const double extension = r - R;
  return intact || extension < 0 ? 0.5 * K * extension * extension : 0.0;
}

// pair_law without breaking: the force of an intact bond (tension_allowed) or of a broken bond /
// contact.
inline double pair_force(double r, double R, double K, bool tension_allowed) {
  return pair_law(r, R, std::numeric_limits<double>::infinity(), K, tension_allowed ? 1.0 : 0.0)
      .force;
}
// pair_law's break criterion: r - R > eps_b R.
inline bool bond_breaks(double r, double R, double eps_b) {
  return pair_law(r, R, eps_b * R, 1.0, 1.0).intact == 0.0;
}

// Critical velocity-Verlet step 2/omega_max of discs held by these springs: velocity Verlet is
// stable for omega_max dt < 2, and a disc of mass m_min held by z springs K has
// omega_max <= sqrt(z K / m_min) (Allen & Tildesley 1987, sec. 3.2) [time].
inline double critical_dt(int coordination, double K, double min_mass) {
  return 2.0 / std::sqrt(coordination * K / min_mass);
}

}  // namespace tridem::dem
