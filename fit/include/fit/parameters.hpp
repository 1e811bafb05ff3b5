#pragma once
// The trishear parameters a fit can estimate, each fixed or free within bounds, and the affine
// map between physical values and the order-1 values the optimisers see.
//
// Units inside the library: lengths in model units, angles in radians. apps/ converts degrees.
#include <array>
#include <string>
#include <string_view>

#include "trishear/params.hpp"

namespace tridem::fit {

// Index of every parameter in a parameter vector (physical or scaled).
enum Param : int {
  kPs = 0,         // propagation-to-slip ratio p/s [-], >= 0
  kApex,           // full apical angle of the trishear zone [rad], in (0, pi)
  kTipX,           // initial fault tip x [length] (velocity mode: tip during the window)
  kTipY,           // initial fault tip y [length]
  kSlip,           // slip on the fault [length], > 0 reverse (velocity mode: slip increment)
  kFaultAngle,     // fault (ramp) angle in the cover [rad], in (0, pi/2]
  kConcentration,  // concentration factor s [-], > 0 (1 = linear velocity across the zone)
  kParamCount
};

// Short public names used on the command line and in output files: ps, apex, tip_x, tip_y,
// slip, fault, s.
[[nodiscard]] std::string_view param_name(Param p);
// Inverse of param_name; throws std::invalid_argument naming `field` for an unknown name.
[[nodiscard]] Param param_from_name(std::string_view name, const std::string& field);
// True for the two angles (reported in degrees at interfaces).
[[nodiscard]] constexpr bool is_angle(Param p) {
  return p == kApex || p == kFaultAngle;
}

struct ParamSpec {
  double value = 0;  // fixed value, or the reference value of a free parameter [physical]
  double lower = 0;  // bounds of a free parameter [physical]; lower < upper
  double upper = 0;
  bool free = false;
};

using Vector = std::array<double, kParamCount>;

// The trishear fold of physical values `v` (angles in radians); the slip, v[kSlip], is not part
// of it. The one conversion from a fit vector (the fit's evaluator, its figures, the sweep).
[[nodiscard]] trishear::Params<double> trishear_params(const Vector& v);

struct ParameterSet {
  std::array<ParamSpec, kParamCount> spec{};

  [[nodiscard]] int free_count() const;
  // Physical values: fixed parameters at their value, free ones at `value`.
  [[nodiscard]] Vector values() const;
  // Throws std::invalid_argument("<name> = <value>: <rule>") when a bound pair is inverted or
  // empty, a bound or fixed value leaves the parameter's domain (ps >= 0, apex in (0, 180) deg,
  // fault in (0, 90] deg, s > 0), a value is not finite, or nothing is free.
  void validate() const;
};

// Free parameters are scaled to u in [-1, 1] over their bounds: p = mid + half * u. Fixed
// parameters map to u = 0 with half = 0, so they never move whatever the optimiser does.
struct Scaling {
  Vector mid{};
  Vector half{};

  explicit Scaling(const ParameterSet& set);
  template <class T>
  [[nodiscard]] T physical(Param p, const T* u) const {
    return T(mid[p]) + T(half[p]) * u[p];
  }
  [[nodiscard]] Vector to_scaled(const Vector& physical) const;
  [[nodiscard]] Vector to_physical(const Vector& scaled) const;
};

}  // namespace tridem::fit
