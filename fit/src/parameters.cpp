#include "fit/parameters.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "trishear/angles.hpp"

namespace tridem::fit {
namespace {

constexpr std::array<std::string_view, kParamCount> kNames = {"ps",   "apex",  "tip_x", "tip_y",
                                                              "slip", "fault", "s"};

[[noreturn]] void fail(std::string_view field, double value, std::string_view rule) {
  std::ostringstream msg;
  msg << field << " = " << value << ": " << rule;
  throw std::invalid_argument(msg.str());
}

double to_reported(Param p, double v) {
  return is_angle(p) ? trishear::degrees_from_radians(v) : v;
}

// Domain of each parameter, checked on fixed values and on both bounds of free ones.
void check_domain(Param p, std::string_view field, double v) {
  const double shown = to_reported(p, v);
  if (!std::isfinite(v)) fail(field, shown, "must be finite");
  switch (p) {
    case kPs:
      if (v < 0) fail(field, shown, "p/s must be >= 0");
      break;
    case kApex:
      if (!(v > 0 && v < std::numbers::pi))
        fail(field, shown, "apex angle must lie in (0, 180) degrees");
      break;
    case kFaultAngle:
      if (!(v > 0 && v <= std::numbers::pi / 2))
        fail(field, shown, "fault angle must lie in (0, 90] degrees");
      break;
    case kConcentration:
      if (!(v > 0)) fail(field, shown, "concentration factor s must be > 0");
      break;
    default:
      break;
  }
}

}  // namespace

std::string_view param_name(Param p) {
  return kNames.at(static_cast<std::size_t>(p));
}

Param param_from_name(std::string_view name, const std::string& field) {
  for (int i = 0; i < kParamCount; ++i)
    if (kNames[static_cast<std::size_t>(i)] == name) return static_cast<Param>(i);
  throw std::invalid_argument(
      field + " = " + std::string(name) +
      ": unknown parameter (known: ps, apex, tip, tip_x, tip_y, slip, fault, s)");
}

int ParameterSet::free_count() const {
  int n = 0;
  for (const auto& s : spec) n += s.free ? 1 : 0;
  return n;
}

Vector ParameterSet::values() const {
  Vector v{};
  for (int i = 0; i < kParamCount; ++i)
    v[static_cast<std::size_t>(i)] = spec[static_cast<std::size_t>(i)].value;
  return v;
}

void ParameterSet::validate() const {
  for (int i = 0; i < kParamCount; ++i) {
    const auto p = static_cast<Param>(i);
    const ParamSpec& s = spec[static_cast<std::size_t>(i)];
    const std::string name(param_name(p));
    if (s.free) {
      check_domain(p, name + " lower bound", s.lower);
      check_domain(p, name + " upper bound", s.upper);
      if (!(s.lower < s.upper)) {
        std::ostringstream value;
        value << to_reported(p, s.lower) << ":" << to_reported(p, s.upper);
        throw std::invalid_argument(name + " bounds = " + value.str() +
                                    ": lower bound must be below the upper bound");
      }
      if (std::isfinite(s.value) && (s.value < s.lower || s.value > s.upper))
        fail(name, to_reported(p, s.value), "reference value must lie within the bounds");
    } else {
      check_domain(p, name, s.value);
    }
  }
  if (free_count() == 0)
    throw std::invalid_argument("free parameters = none: at least one parameter must be free");
}

trishear::Params<double> trishear_params(const Vector& v) {
  trishear::Params<double> p;
  p.fault_angle = v[kFaultAngle];
  p.apex_angle = v[kApex];
  p.ps = v[kPs];
  p.s = v[kConcentration];
  p.tip_x = v[kTipX];
  p.tip_y = v[kTipY];
  return p;
}

Scaling::Scaling(const ParameterSet& set) {
  for (std::size_t i = 0; i < kParamCount; ++i) {
    const ParamSpec& s = set.spec[i];
    if (s.free) {
      mid[i] = 0.5 * (s.lower + s.upper);
      half[i] = 0.5 * (s.upper - s.lower);
    } else {
      mid[i] = s.value;
      half[i] = 0;
    }
  }
}

Vector Scaling::to_scaled(const Vector& physical) const {
  Vector u{};
  for (std::size_t i = 0; i < kParamCount; ++i)
    u[i] = half[i] > 0 ? (physical[i] - mid[i]) / half[i] : 0.0;
  return u;
}

Vector Scaling::to_physical(const Vector& scaled) const {
  Vector p{};
  for (std::size_t i = 0; i < kParamCount; ++i) p[i] = mid[i] + half[i] * scaled[i];
  return p;
}

}  // namespace tridem::fit
