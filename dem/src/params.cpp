#include "dem/params.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace tridem::dem {
namespace {

template <class V>
[[noreturn]] void fail(const std::string& field, const V& value, const std::string& rule) {
  std::ostringstream msg;
  msg.precision(10);
  msg << field << " = " << value << ": " << rule;
  throw std::invalid_argument(msg.str());
}

void positive(const char* field, double v) {
  if (!(std::isfinite(v) && v > 0)) fail(field, v, "must be a finite number > 0");
}
void non_negative(const char* field, double v) {
  if (!(std::isfinite(v) && v >= 0)) fail(field, v, "must be a finite number >= 0");
}

}  // namespace

double Params::min_mass() const {
  return unit_mass ? 1.0 : density * std::numbers::pi * kRadii[0] * kRadii[0];
}

// Velocity Verlet is stable for omega_max dt < 2; the stiffest mode of a disc of mass m_min
// held by z springs K has omega_max <= sqrt(z K / m_min) (Allen & Tildesley 1987, sec. 3.2).
double Params::critical_dt(int max_coordination) const {
  return 2.0 / std::sqrt(max_coordination * spring_constant / min_mass());
}

void Params::validate() const {
  if (particles <= 0) fail("particles", particles, "must be > 0");
  positive("cover_thickness", cover_thickness);
  positive("density", density);
  non_negative("settle_gravity", settle_gravity);
  positive("settle_viscosity", settle_viscosity);
  if (!(packing_fraction_estimate > 0.3 && packing_fraction_estimate < 0.95))
    fail("packing_fraction_estimate", packing_fraction_estimate, "must lie in (0.3, 0.95)");
  positive("spring_constant", spring_constant);
  positive("breaking_strain", breaking_strain);
  non_negative("viscosity", viscosity);
  non_negative("gravity", gravity);
  if (!(std::isfinite(bond_gap) && bond_gap >= 0 && bond_gap < 0.5))
    fail("bond_gap", bond_gap, "must lie in [0, 0.5) (fraction of r_i + r_j)");
  if (!(fault_dip_deg > 0 && fault_dip_deg < 90))
    fail("fault_dip_deg", fault_dip_deg, "must lie in (0, 90) degrees");
  non_negative("weld_distance", weld_distance);
  if (steps <= 0) fail("steps", steps, "must be > 0");
  non_negative("slip_per_step", slip_per_step);
  if (!(dt_safety > 0 && dt_safety <= 1)) fail("dt_safety", dt_safety, "must lie in (0, 1]");
  positive("dt", dt);
  {
    const double limit = dt_safety * critical_dt(kAssumedMaxCoordination);
    if (dt > limit) {
      std::ostringstream rule;
      rule.precision(4);
      rule << "unstable: must be <= dt_safety * 2/sqrt(z K/m_min) = " << limit << " (z = "
           << kAssumedMaxCoordination << ", K = " << spring_constant << ", m_min = " << min_mass()
           << ")";
      fail("dt", dt, rule.str());
    }
  }
  positive("skin", skin);
  if (skin > 2.0) fail("skin", skin, "must be <= 2 (one disc diameter)");
  for (long s : frame_steps)
    if (s < 0 || s > steps) fail("frame_steps", s, "every frame step must lie in [0, steps]");
  for (const auto& [a, b] : displacement_windows)
    if (!(a >= 0 && a < b && b <= steps))
      fail("displacement_windows", std::to_string(a) + "_" + std::to_string(b),
           "each window a_b needs 0 <= a < b <= steps");
  if (beds < 1) fail("beds", beds, "must be >= 1");
  if (tip_every <= 0) fail("tip_every", tip_every, "must be > 0");
  positive("tip_band", tip_band);
  positive("tip_link", tip_link);
  if (threads < 1) fail("threads", threads, "must be >= 1");
}

}  // namespace tridem::dem
