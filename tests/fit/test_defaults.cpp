// Each mode's default parameters (fit/defaults.hpp, docs/fit.md "Parameters"): values, bounds
// and free sets from plain arrays, the one degree conversion they use, and the fit vector's
// trishear fold.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <set>

#include <fit/defaults.hpp>
#include <trishear/angles.hpp>

using namespace tridem::fit;
using tridem::trishear::radians_from_degrees;

namespace {

std::set<Param> free_set(const ParameterSet& set) {
  std::set<Param> out;
  for (int i = 0; i < kParamCount; ++i)
    if (set.spec[static_cast<std::size_t>(i)].free) out.insert(static_cast<Param>(i));
  return out;
}

void check_spec(const ParameterSet& set, Param p, double value, double lower, double upper) {
  INFO(param_name(p));
  CHECK(set.spec[p].value == Approx(value));
  CHECK(set.spec[p].lower == Approx(lower));
  CHECK(set.spec[p].upper == Approx(upper));
}

Eigen::Matrix2Xd points(std::initializer_list<std::pair<double, double>> xy) {
  Eigen::Matrix2Xd m(2, static_cast<Eigen::Index>(xy.size()));
  Eigen::Index k = 0;
  for (const auto& [x, y] : xy) m.col(k++) << x, y;
  return m;
}

}  // namespace

TEST_CASE("defaults: the one degree conversion multiplies by pi / 180 rounded once",
          "[fit][defaults]") {
  // The form of every conversion it replaced (x * (pi / 180)); x * pi / 180 differs in the last
  // bit for some x, which is why the form is part of the contract.
  for (double d : {1.0, 10.0, 33.0, 45.0, 60.0, 89.5, 150.0})
    CHECK(radians_from_degrees(d) == d * (std::numbers::pi / 180.0));
  CHECK(tridem::trishear::degrees_from_radians(std::numbers::pi / 3) ==
        (std::numbers::pi / 3) * (180.0 / std::numbers::pi));
  int differ = 0;
  for (int d = 1; d < 180; ++d)
    differ += radians_from_degrees(d) != d * std::numbers::pi / 180.0 ? 1 : 0;
  CHECK(differ > 0);
}

TEST_CASE("defaults: every mode starts from p/s, apex, the fault at the dip and s",
          "[fit][defaults]") {
  const ParameterSet set = common_defaults(45, 1.0);
  CHECK(set.spec[kPs].value == 1.0);
  CHECK(set.spec[kPs].lower == 0.0);
  CHECK(set.spec[kPs].upper == 5.0);
  // Bitwise the radians of whole degrees, as the flags' conversion gives them.
  CHECK(set.spec[kApex].value == radians_from_degrees(60));
  CHECK(set.spec[kApex].lower == radians_from_degrees(10));
  CHECK(set.spec[kApex].upper == radians_from_degrees(150));
  CHECK(set.spec[kFaultAngle].value == radians_from_degrees(45));
  CHECK(set.spec[kFaultAngle].lower == radians_from_degrees(15));
  CHECK(set.spec[kFaultAngle].upper == radians_from_degrees(75));
  check_spec(set, kConcentration, 1.0, 0.3, 5.0);
  CHECK(free_set(set).empty());

  // The fault's bounds are clipped to [5, 90] degrees; s's widen to hold s.
  const ParameterSet steep = common_defaults(70, 8.0);
  CHECK(steep.spec[kFaultAngle].lower == radians_from_degrees(40));
  CHECK(steep.spec[kFaultAngle].upper == radians_from_degrees(90));
  check_spec(steep, kConcentration, 8.0, 0.3, 8.0);
  const ParameterSet shallow = common_defaults(20, 0.1);
  CHECK(shallow.spec[kFaultAngle].lower == radians_from_degrees(5));
  CHECK(shallow.spec[kFaultAngle].upper == radians_from_degrees(50));
  check_spec(shallow, kConcentration, 0.1, 0.1, 5.0);
}

TEST_CASE("defaults: pairs search the tip over the points and the slip by their motion",
          "[fit][defaults]") {
  Pairs pairs;
  pairs.initial = points({{-10, 0}, {10, 0}, {0, 4}});
  pairs.observed = pairs.initial;
  pairs.observed.col(2) += Eigen::Vector2d(3, 4);  // the largest displacement: 5, to the right
  const ParameterSet reverse = pairs_defaults(pairs, 45, 1.0);
  check_spec(reverse, kTipX, 0, -10, 10);
  check_spec(reverse, kTipY, 0, -2, 4);  // half the height (4) below the base
  check_spec(reverse, kSlip, 2.5, 0, 7.5);
  const std::set<Param> tip_and_slip{kPs, kApex, kTipX, kTipY, kSlip};
  CHECK(free_set(reverse) == tip_and_slip);
  CHECK(reverse.spec[kFaultAngle].value == radians_from_degrees(45));

  pairs.observed = pairs.initial;
  pairs.observed.col(0) += Eigen::Vector2d(-6, -8);  // moves left: a normal fault, slip < 0
  const ParameterSet normal = pairs_defaults(pairs, 60, 1.0);
  check_spec(normal, kSlip, -5, -15, 0);
  CHECK(normal.spec[kFaultAngle].value == radians_from_degrees(60));

  pairs.initial = points({{0, 1}, {8, 1}});  // flat: the tip's depth range is at least 1
  pairs.observed = pairs.initial;
  const ParameterSet flat = pairs_defaults(pairs, 45, 1.0);
  check_spec(flat, kTipY, 1, 0.5, 1);
  check_spec(flat, kSlip, 1e-6 / 3, 0, 1e-6);  // no motion: the smallest slip search
}

TEST_CASE("defaults: traces bound the slip by their height, growth beds by their deposition",
          "[fit][defaults]") {
  Traces traces;
  traces.xy = points({{-20, 2}, {0, 5}, {20, 10}});
  traces.bed = {0, 0, 0};
  const ParameterSet pre = traces_defaults(traces, 45, 1.0);
  check_spec(pre, kTipX, 0, -20, 20);
  check_spec(pre, kTipY, 2, -2, 10);
  check_spec(pre, kSlip, 4, 0, 8);
  const std::set<Param> tip_and_slip{kPs, kApex, kTipX, kTipY, kSlip};
  CHECK(free_set(pre) == tip_and_slip);

  // A growth bed laid at slip 12: the slip search starts there and spans max(8, 12 / 2).
  traces.deposition_slip[1] = 12;
  traces.deposition_slip[2] = 3;
  const ParameterSet growth = traces_defaults(traces, 45, 1.0);
  check_spec(growth, kSlip, 16, 12, 20);
  CHECK(growth.spec[kSlip].free);

  // A normal fault's growth beds carry negative slips; the largest by magnitude sets the search.
  traces.deposition_slip = {{1, -30}, {2, 10}};
  ParameterSet normal = traces_defaults(traces, 45, 1.0);
  check_spec(normal, kSlip, -37.5, -45, -30);

  // Applied again to bounds it already moved, it widens from those (the order apps/ keeps).
  traces.deposition_slip = {{1, 12}};
  ParameterSet twice = traces_defaults(traces, 45, 1.0);
  traces.deposition_slip[3] = 40;
  growth_slip_defaults(twice, traces);
  check_spec(twice, kSlip, 50, 40, 60);

  // Without growth beds nothing moves.
  ParameterSet same = pre;
  traces.deposition_slip.clear();
  growth_slip_defaults(same, traces);
  check_spec(same, kSlip, 4, 0, 8);
}

TEST_CASE("defaults: a run's frames hold the tip at the basement corner", "[fit][defaults]") {
  RunReference run;
  run.dip_deg = 60;
  run.tip_x = 150;
  run.tip_y = 2;
  run.cover_thickness = 40;
  run.slip = 26.4;
  const ParameterSet set = frames_defaults(run, 1.0);
  check_spec(set, kTipX, 150, 110, 190);
  check_spec(set, kTipY, 2, -38, 22);
  check_spec(set, kSlip, 26.4, 13.2, 39.6);
  CHECK(set.spec[kFaultAngle].value == radians_from_degrees(60));
  const std::set<Param> tip_held{kPs, kApex, kSlip};
  CHECK(free_set(set) == tip_held);

  run.slip = -10;  // a normal run: the bounds keep their order
  check_spec(frames_defaults(run, 1.0), kSlip, -10, -15, -5);

  const Eigen::Matrix2Xd initial = points({{0, 3}, {1, 42}, {2, 50}, {3, 0}});
  const std::vector<Eigen::Index> cover{0, 1, 3};  // disc 2 is not a cover disc
  CHECK(cover_thickness(initial, cover, 2.0) == 40.0);
  const std::vector<Eigen::Index> low{3};
  CHECK(cover_thickness(initial, low, 2.0) == 1.0);  // at least 1
}

TEST_CASE("defaults: a window's tip is the tracked tip nearest its middle, clamped",
          "[fit][defaults]") {
  VelocityField field;
  field.position = points({{100, 4}, {200, 30}});
  field.displacement = Eigen::Matrix2Xd::Zero(2, 2);
  WindowReference w;
  w.dip_deg = 45;
  w.start = 1000;
  w.end = 2000;
  w.tip_x = 150;
  w.tip_y = 2;
  w.basement_top_y = 2;
  w.slip_increment = 0.5;
  w.tip_track = {{1000, 120, 3}, {1400, 130, 8}, {1600, 140, 9}, {3000, 300, 40}};
  const ParameterSet set = window_defaults(field, w, 1.0);
  check_spec(set, kTipX, 130, 100, 200);  // 1400 and 1600 are as near: the first
  check_spec(set, kTipY, 8, 2, 30);
  check_spec(set, kSlip, 0.5, 0.25, 0.75);
  const std::set<Param> tip_and_apex{kTipX, kTipY, kApex};
  CHECK(free_set(set) == tip_and_apex);

  w.tip_track = {{2000, 300, -5}};  // outside the box: clamped into it
  const ParameterSet clamped = window_defaults(field, w, 1.0);
  CHECK(clamped.spec[kTipX].value == 200);
  CHECK(clamped.spec[kTipY].value == 2);

  w.tip_track.clear();  // no tracked tip: the basement corner
  w.slip_increment = 0;
  const ParameterSet corner = window_defaults(field, w, 1.0);
  CHECK(corner.spec[kTipX].value == 150);
  CHECK(corner.spec[kTipY].value == 2);
  check_spec(corner, kSlip, 0, 0, 1);
}

TEST_CASE("defaults: the fit vector's trishear fold takes each parameter from its index",
          "[fit][defaults]") {
  Vector v{};
  v[kPs] = 1.5;
  v[kApex] = 1.1;
  v[kTipX] = 3;
  v[kTipY] = -4;
  v[kSlip] = 20;
  v[kFaultAngle] = 0.7;
  v[kConcentration] = 2;
  const tridem::trishear::Params<double> p = trishear_params(v);
  CHECK(p.ps == 1.5);
  CHECK(p.apex_angle == 1.1);
  CHECK(p.tip_x == 3);
  CHECK(p.tip_y == -4);
  CHECK(p.fault_angle == 0.7);
  CHECK(p.s == 2);
}
