// Bad input: one clear message naming field, value and rule.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <limits>

#include "dem/params.hpp"

using namespace tridem::dem;

namespace {
std::string message_for(const std::function<void(Params&)>& edit) {
  Params p;
  edit(p);
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}
}  // namespace

TEST_CASE("defaults are valid", "[dem][params]") {
  CHECK_NOTHROW(Params{}.validate());
}

TEST_CASE("bad parameters name field, value and rule", "[dem][params]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(message_for([](Params& p) { p.breaking_strain = 0; }) ==
        "breaking_strain = 0: must be a finite number > 0");
  CHECK(message_for([](Params& p) { p.breaking_strain = -0.1; }) ==
        "breaking_strain = -0.1: must be a finite number > 0");
  CHECK(message_for([](Params& p) { p.fault_dip = radians_from_degrees(90); }) ==
        "fault_dip_deg = 90: must lie in (0, 90) degrees");
  CHECK(message_for([](Params& p) { p.fault_dip = radians_from_degrees(0); }) ==
        "fault_dip_deg = 0: must lie in (0, 90) degrees");
  CHECK(message_for([&](Params& p) { p.fault_dip = nan; }) ==
        "fault_dip_deg = nan: must lie in (0, 90) degrees");
  CHECK(message_for([](Params& p) { p.spring_constant = -20; }) ==
        "spring_constant = -20: must be a finite number > 0");
  CHECK(message_for([](Params& p) { p.viscosity = -3; }) ==
        "viscosity = -3: must be a finite number >= 0");
  CHECK(message_for([&](Params& p) { p.viscosity = nan; }) ==
        "viscosity = nan: must be a finite number >= 0");
  CHECK(message_for([](Params& p) { p.steps = 0; }) == "steps = 0: must be > 0");
  CHECK(message_for([](Params& p) { p.particles = -5; }) == "particles = -5: must be > 0");
  CHECK(message_for([&](Params& p) { p.gravity = nan; }) ==
        "gravity = nan: must be a finite number >= 0");
  CHECK(message_for([&](Params& p) { p.dt = nan; }) == "dt = nan: must be a finite number > 0");
  CHECK(message_for([](Params& p) { p.threads = 0; }) == "threads = 0: must be >= 1");
  CHECK(message_for([](Params& p) {
          p.frame_steps = {5, 2000000};
        }) == "frame_steps = 2000000: every frame step must lie in [0, steps]");
  CHECK(message_for([](Params& p) {
          p.displacement_windows = {{10, 5}};
        }) == "displacement_windows = 10_5: each window a_b needs 0 <= a < b <= steps");
  const std::string dt = message_for([](Params& p) { p.dt = 0.1; });
  CHECK(dt.rfind("dt = 0.1: unstable: must be <= dt_safety * 2/sqrt(z K/m_min) = ", 0) == 0);
}

TEST_CASE("critical dt follows 2/sqrt(z K / m_min)", "[dem][params]") {
  Params p;
  CHECK(p.critical_dt(6) == Approx(2.0 / std::sqrt(6 * 20.0 / (M_PI * 0.25))));
  p.unit_mass = true;
  CHECK(p.critical_dt(4) == Approx(2.0 / std::sqrt(4 * 20.0)));
}
