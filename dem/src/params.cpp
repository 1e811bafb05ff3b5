#include "dem/params.hpp"
#include "dem/force_law.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace tridem::dem {
namespace {

template <class V>
[[noreturn]] void fail(const std::string& field, const V& value, const std::string& rule) {
  std::ostringstream msg;
  msg.precision(10);
  msg << field << " = " << value << ": " << rule;
  throw std::invalid_argument(msg.str());
}

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

bool Rule::holds(double v) const {
  switch (test) {
    case Test::none:
      return true;
    case Test::greater:
      return v > lo && v <= hi;
    case Test::at_least:
      return v >= lo;
    case Test::positive:
      return std::isfinite(v) && v > 0 && v <= hi;
    case Test::non_negative:
      return std::isfinite(v) && v >= 0;
    case Test::interval:
      return (open == '[' ? v >= lo : v > lo) && (close == ']' ? v <= hi : v < hi);
  }
  return false;
}

std::string Rule::text(double v) const {
  const std::string why = note.empty() ? std::string() : " " + std::string(note);
  switch (test) {
    case Test::none:
      return {};
    case Test::greater:
      return v > lo ? "must be <= " + number(hi) + why : "must be > " + number(lo);
    case Test::at_least:
      return "must be >= " + number(lo);
    case Test::positive:
      if (std::isfinite(v) && v > 0) return "must be <= " + number(hi) + why;
      return "must be a finite number > 0";
    case Test::non_negative:
      return "must be a finite number >= 0";
    case Test::interval:
      return "must lie in " + std::string(1, open) + number(lo) + ", " + number(hi) +
             std::string(1, close) + why;
  }
  return {};
}

double Params::disc_mass(double r) const {
  return unit_mass ? 1.0 : density * std::numbers::pi * r * r;
}

double Params::min_mass() const {
  return disc_mass(disc_radius(0));
}

double Params::disc_radius(int size_class) const {
  return kRadii[size_class] / resolution;
}

double Params::max_radius() const {
  return kMaxRadius / resolution;
}

double Params::mean_disc_area() const {
  double s = 0;
  for (int c = 0; c < 4; ++c) s += disc_radius(c) * disc_radius(c);
  return std::numbers::pi * s / 4.0;
}

double Params::min_cover_width() const {
  return 8.0 * max_radius();
}

double Params::stiffest_spring_constant() const {
  double K = spring_constant;
  for (const Layer& layer : layers) K = std::max(K, layer.spring_constant);
  return K;
}

// The critical step of the lightest disc on the stiffest springs (force_law.hpp: 2 / sqrt(z K /
// m_min)).
double Params::critical_dt(int max_coordination) const {
  return dem::critical_dt(max_coordination, stiffest_spring_constant(), min_mass());
}

void check_stable_dt(const Params& p) {
  const double limit = p.dt_safety * p.critical_dt(kAssumedMaxCoordination);
  if (p.dt > limit) {
    std::ostringstream rule;
    rule.precision(4);
    rule << "unstable: must be <= dt_safety * 2/sqrt(z K/m_min) = " << limit
         << " (z = " << kAssumedMaxCoordination << ", K = " << p.stiffest_spring_constant()
         << ", m_min = " << p.min_mass() << ")";
    fail("dt", p.dt, rule.str());
  }
}

// The cover's compaction under its own weight at its base, strain = phi rho g H / C with the
// affine modulus C = 0.85 K of the bonded packing (phi = 0.83; docs/dem.md "Gravity"; unit mass:
// rho = 1 / mean disc area). The paper's values give 1.6 % (measured 0.95 %). Measured beyond
// the 25 % allowed: 49 % (g = 1, H = 10) settles into a heap with discs thrown 1,000 units away,
// 490 % (g = 10) does not settle in minutes.
void check_gravity_load(const Params& p) {
  const double mean_area = p.mean_disc_area();
  // n discs of mean area A fill the narrowest cover (8 r_max) at packing fraction phi to a
  // thickness of at most n A / (phi 8 r_max).
  const double thickest =
      p.particles * mean_area / (p.packing_fraction_estimate * p.min_cover_width());
  if (!(p.cover_thickness <= thickest)) {
    std::ostringstream rule;
    rule.precision(4);
    rule << "must be <= " << thickest << ": " << p.particles
         << " discs fill no thicker cover over the narrowest "
         << "domain (n A / (phi 8 r_max), A = " << mean_area
         << ", phi = " << p.packing_fraction_estimate << ")";
    fail("cover_thickness", p.cover_thickness, rule.str());
  }
  const double rho = p.unit_mass ? 1.0 / mean_area : p.density;
  const double strain = 0.83 * rho * p.gravity * p.cover_thickness / (0.85 * p.spring_constant);
  if (!(strain <= 0.25)) {
    std::ostringstream rule;
    rule.precision(3);
    rule << "the cover would compact by " << 100 * strain
         << " % under its own weight (0.83 rho g H / (0.85 K) with rho = " << rho
         << ", H = " << p.cover_thickness << ", K = " << p.spring_constant
         << "; docs/dem.md \"Gravity\"); must give at most 25 %";
    fail("gravity", p.gravity, rule.str());
  }
}

void check_frame_steps(const Params& p) {
  for (long s : p.frame_steps)
    if (s < 0 || s > p.steps) fail("frame_steps", s, "every frame step must lie in [0, steps]");
}

void check_displacement_windows(const Params& p) {
  for (const auto& [a, b] : p.displacement_windows)
    if (!(a >= 0 && a < b && b <= p.steps))
      fail("displacement_windows", std::to_string(a) + "_" + std::to_string(b),
           "each window a_b needs 0 <= a < b <= steps");
}

void check_layers(const Params& p) {
  const Rule rule = positive();
  for (std::size_t k = 0; k < p.layers.size(); ++k) {
    const Layer& layer = p.layers[k];
    const std::string name = "layers[" + std::to_string(k) + "].";
    for (const auto& [field, value] : {std::pair{"thickness", layer.thickness},
                                       std::pair{"breaking_strain", layer.breaking_strain},
                                       std::pair{"spring_constant", layer.spring_constant}})
      if (!rule.holds(value)) fail(name + field, value, rule.text(value));
  }
  const double eps_i = p.interface_breaking_strain;
  if (!non_negative().holds(eps_i))
    fail("interface_breaking_strain", eps_i, "must be a finite number > 0 (0: none)");
  if (eps_i > 0 && p.layers.empty())
    fail("interface_breaking_strain", eps_i,
         "needs layers (only a layered cover has layer boundaries)");
}

// The layers first: the dt rule reads their stiffest K.
void Params::validate() const {
  check_layers(*this);
  for_each_param([this](const auto& spec) {
    using T = std::remove_cvref_t<decltype(this->*spec.member)>;
    if constexpr (std::is_arithmetic_v<T>) {
      const T value = this->*spec.member;
      const std::string broken = spec.broken_by(static_cast<double>(value));
      if (!broken.empty()) {
        if (spec.in_degrees()) fail(spec.message_name(), degrees_from_radians(value), broken);
        fail(spec.message_name(), value, broken);
      }
    }
    if (spec.rule.also != nullptr) spec.rule.also(*this);
  });
}

std::vector<double> trajectory_values(const Params& p) {
  std::vector<double> values;
  for_each_param([&](const auto& spec) {
    using T = std::remove_cvref_t<decltype(p.*spec.member)>;
    if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
      if (spec.effect == Effect::trajectory && listed(p, spec.field))
        values.push_back(static_cast<double>(p.*spec.member));
    }
  });
  return values;
}

}  // namespace tridem::dem
