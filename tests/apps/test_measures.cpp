// Study measures of a run file (apps/study/measure.cpp, the adapter of dem/measures.hpp): the
// undeformed levels feed the zone width between the hinges and the forelimb mean dip; the
// post-hoc fault front.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "study/measure.hpp"

using tridem::app::study::CaseMeasures;
using tridem::app::study::measure_run;
using tridem::app::study::MeasureOptions;

namespace {

constexpr double kDeg = 180.0 / M_PI;

// Width 200, 1-unit bins. Hanging-wall flat at 60 that sags linearly by `sag` between x = 80 and
// 100 (the gentle tilt the DEM hanging wall shows next to the fold), a planar limb dipping
// 30 deg from x = 100 down to the footwall flat at 40.
tridem::app::RunData sagging_fold(double sag) {
  tridem::app::RunData run;
  run.width = 200;
  run.fault_dip_deg = 45;
  tridem::app::SurfaceSample s;
  const double slope = std::tan(30 / kDeg);
  for (int k = 0; k < 200; ++k) {
    const double x = k + 0.5;
    const double flat = x < 80 ? 60.0 : 60.0 - sag * std::min(1.0, (x - 80) / 20);
    s.x.push_back(x);
    s.y.push_back(x < 100 ? flat : std::max(40.0, 60.0 - sag - slope * (x - 100)));
  }
  run.surface[1] = s;
  run.initial_position.resize(2, 0);
  return run;
}

}  // namespace

TEST_CASE("zone width between the hinges ignores a hanging-wall sag the 1-unit threshold catches", "[sweep][measures]") {
  const double slope = std::tan(30 / kDeg);
  // Sag 0.9: below both thresholds, the edges are on the limb. 10 % of the relief 20 is 2:
  // the limb is 2 below the sagged flat at x = 100 + 1.1 / slope, 2 above the footwall at
  // x = 100 + (19.1 - 2) / slope.
  const CaseMeasures m = measure_run(sagging_fold(0.9), MeasureOptions{});
  CHECK(m.hanging_wall_level == Approx(60));
  CHECK(m.footwall_level == Approx(40));
  CHECK(m.zone_width == Approx((19.1 - 2 - 1.1) / slope).margin(1.5));
  CHECK(m.zone_width_threshold == Approx((19.1 - 1 - 0.1) / slope).margin(1.5));
  // Sag 1.2: the 1-unit zone now starts where the sag passes 1, at x = 80 + 20 / 1.2 = 96.7,
  // far from the fold; the zone between the hinges keeps its width (both edges move 0.3 / slope).
  const CaseMeasures s = measure_run(sagging_fold(1.2), MeasureOptions{});
  CHECK(s.zone_width == Approx((18.8 - 2 - 0.8) / slope).margin(1.5));
  CHECK(s.zone_width_threshold == Approx(100 + (18.8 - 1) / slope - (80 + 20 / 1.2)).margin(1.5));
  // The limb's mean dip is the plane's; the limb between 25 % and 75 % of the relief is
  // 10 / slope = 17.3 long (first to last bin centre: one bin less).
  CHECK(m.forelimb_dip_deg == Approx(30).margin(0.01));
  CHECK(m.forelimb_limb_width == Approx(10 / slope - 1).margin(1.0));
  CHECK(m.forelimb_max_dip_deg == 0);  // the attribute the sample carries (not set here)
}

TEST_CASE("relief-relative surface measures are n/a without relief", "[sweep][measures]") {
  tridem::app::RunData run;
  run.width = 100;
  run.fault_dip_deg = 45;
  tridem::app::SurfaceSample s;
  for (int k = 0; k < 100; ++k) s.x.push_back(k + 0.5), s.y.push_back(k < 50 ? 40.5 : 40.0);
  s.forelimb_dip_deg = 12.5;
  run.surface[1] = s;
  run.initial_position.resize(2, 0);
  const CaseMeasures m = measure_run(run, MeasureOptions{});  // relief 0.5 < zone_threshold 1
  CHECK(std::isnan(m.zone_width));
  CHECK(std::isnan(m.forelimb_dip_deg));
  CHECK(std::isnan(m.forelimb_limb_width));
  CHECK(m.zone_width_threshold == 0);  // the surface never departs by more than 1
  CHECK(m.forelimb_max_dip_deg == 12.5);
}

// ---- post-hoc fault front (CaseMeasures::front_*) ---------------------------------------------

namespace {

// A run with fault dip 45 deg, initial tip (100, 0), slip_per_step 0.001 and frames at slip 2,
// 4, 6 and 8 (steps 2000 ... 8000), each with a flat surface at y = 60. Bonds are added with
// add_bond: two discs per bond, placed in every frame at +-0.3 normal to `dir` about the
// midpoint `mid(slip)`, so a bond's midpoint in a frame is exactly mid(slip). Rest length 1,
// so the front's link is 2.5.
struct FrontRun {
  tridem::app::RunData run;
  std::vector<double> slips{2, 4, 6, 8};
  FrontRun() {
    run.width = 300;
    run.fault_dip_deg = 45;
    run.tip_x = 100;
    run.tip_y = 0;
    run.slip_per_step = 0.001;
    for (double s : slips) {
      const long step = static_cast<long>(std::lround(s / run.slip_per_step));
      tridem::app::RunFrame f;
      f.step = step;
      f.slip = s;
      f.position.resize(2, 0);
      run.frames[step] = f;
      tridem::app::SurfaceSample surface;
      for (int k = 0; k < 300; ++k) surface.x.push_back(k + 0.5), surface.y.push_back(60);
      run.surface[step] = surface;
    }
    run.initial_position.resize(2, 0);
  }
  Eigen::Vector2d corner(double slip) const {
    const double d = run.fault_dip_deg / kDeg;
    return Eigen::Vector2d(run.tip_x, run.tip_y) + slip * Eigen::Vector2d(std::cos(d), std::sin(d));
  }
  // mid(slip): the bond's midpoint in the frame at that slip; breaks at `break_step` (-1 intact).
  template <class Mid>
  void add_bond(long break_step, Mid mid) {
    const Eigen::Index n = run.initial_position.cols();
    auto place = [&](Eigen::Matrix2Xd& pos, const Eigen::Vector2d& m) {
      pos.conservativeResize(2, n + 2);
      pos.col(n) = m + Eigen::Vector2d(0.3, -0.3);
      pos.col(n + 1) = m - Eigen::Vector2d(0.3, -0.3);
    };
    for (auto& [step, frame] : run.frames) place(frame.position, mid(frame.slip));
    place(run.initial_position, mid(0.0));
    run.radius.conservativeResize(n + 2);
    run.radius.tail(2).setConstant(0.5);
    run.kind.push_back(0), run.kind.push_back(0);
    run.bond_i.push_back(static_cast<std::int32_t>(n));
    run.bond_j.push_back(static_cast<std::int32_t>(n + 1));
    run.rest_length.push_back(1.0);
    run.break_step.push_back(break_step);
  }
  // A straight chain from the corner at `angle_deg` from +x: bond k (k = 1 ... 2 * 8) sits k
  // units from the corner and breaks at slip k / 2, so at slip S the chain is 2 S long.
  void add_chain(double angle_deg) {
    const Eigen::Vector2d dir(std::cos(angle_deg / kDeg), std::sin(angle_deg / kDeg));
    for (int k = 1; k <= 16; ++k)
      add_bond(k * 500, [this, dir, k](double s) { return Eigen::Vector2d(corner(s) + k * dir); });
  }
};

}  // namespace

TEST_CASE("fault front: a straight broken-bond chain at 30 deg gives its end and p/s 1 + 2 cos 15 deg", "[sweep][measures][front]") {
  FrontRun r;
  r.add_chain(30);
  const CaseMeasures m = measure_run(r.run, MeasureOptions{});
  CHECK(m.front_link == Approx(2.5));
  REQUIRE(m.fronts.size() == 4);
  const Eigen::Vector2d dir(std::cos(30 / kDeg), std::sin(30 / kDeg));
  for (const auto& f : m.fronts) {
    const Eigen::Vector2d expected = r.corner(f.slip) + 2 * f.slip * dir;
    CHECK(f.x == Approx(expected.x()).margin(1e-9));
    CHECK(f.y == Approx(expected.y()).margin(1e-9));
    CHECK(f.bonds == static_cast<int>(std::lround(2 * f.slip)));
    CHECK(f.in_cover);
  }
  // Up-dip distance from the initial tip: S (the corner) + 2 S cos(45 - 30 deg).
  CHECK(m.front_ps == Approx(1 + 2 * std::cos(15 / kDeg)).epsilon(1e-9));
  CHECK(m.front_ps_samples == 4);
  // Last frame: front 16 sin 30 = 8 above the corner, whose y is 8 sin 45; surface at 60.
  const double corner_y = 8 * std::sin(45 / kDeg);
  CHECK(m.front_height_fraction == Approx(8 / (60 - corner_y)).epsilon(1e-9));
  CHECK(m.front_depth == Approx(60 - corner_y - 8).epsilon(1e-9));
  CHECK_FALSE(m.front_breached);
  CHECK(m.final_front_bonds == 16);
}

TEST_CASE("fault front: a disconnected cluster up-dip and a higher back-thrust branch do not move the front", "[sweep][measures][front]") {
  FrontRun r;
  r.add_chain(45);
  // A cluster that broke before the first frame, 30 to 34 units up-dip of the corner: its
  // nearest point is 14 units beyond the chain's top at slip 8, far more than the link 2.5.
  const Eigen::Vector2d up(std::cos(45 / kDeg), std::sin(45 / kDeg));
  for (int k = 0; k < 5; ++k)
    r.add_bond(100, [&r, up, k](double s) { return Eigen::Vector2d(r.corner(s) + (30.0 + k) * up); });
  // A back-thrust branch from the chain's 3rd bond, rising at 135 deg (normal to the fault) to
  // 10 units: 3 sin 45 + 10 sin 45 = 9.2 above the corner, higher than the chain's top
  // (2 S sin 45) up to slip 6, but never farther up-dip (3 against 2 S >= 4).
  const Eigen::Vector2d back(std::cos(135 / kDeg), std::sin(135 / kDeg));
  for (int k = 1; k <= 10; ++k)
    r.add_bond(1000, [&r, up, back, k](double s) { return Eigen::Vector2d(r.corner(s) + 3.0 * up + k * back); });
  const CaseMeasures m = measure_run(r.run, MeasureOptions{});
  REQUIRE(m.fronts.size() == 4);
  for (const auto& f : m.fronts) {
    const Eigen::Vector2d expected = r.corner(f.slip) + 2 * f.slip * up;
    CHECK(f.x == Approx(expected.x()).margin(1e-9));
    CHECK(f.y == Approx(expected.y()).margin(1e-9));
    CHECK(f.bonds == static_cast<int>(std::lround(2 * f.slip)) + 10);  // chain + branch, not the cluster
  }
  CHECK(m.front_ps == Approx(3.0).epsilon(1e-9));  // S + 2 S
  // Bridge the gap with bonds 17-29 units along the line that break at slip 7: from the frame at
  // slip 8 the cluster belongs to the zone and its top (34 units) becomes the front, as the
  // tracker's jump does.
  for (int k = 17; k <= 29; ++k)
    r.add_bond(7000, [&r, up, k](double s) { return Eigen::Vector2d(r.corner(s) + k * up); });
  const CaseMeasures bridged = measure_run(r.run, MeasureOptions{});
  REQUIRE(bridged.fronts.size() == 4);
  const Eigen::Vector2d top = r.corner(8) + 34.0 * up;
  CHECK(bridged.final_front_x == Approx(top.x()).margin(1e-9));
  CHECK(bridged.final_front_y == Approx(top.y()).margin(1e-9));
  CHECK(bridged.fronts[2].bonds == 12 + 10);  // slip 6: gap still open
}

TEST_CASE("fault front: no broken bonds leaves the front at the moved corner and p/s n/a", "[sweep][measures][front]") {
  FrontRun r;
  const Eigen::Vector2d up(std::cos(45 / kDeg), std::sin(45 / kDeg));
  for (int k = 1; k <= 5; ++k)  // intact bonds along the fault count for nothing
    r.add_bond(-1, [&r, up, k](double s) { return Eigen::Vector2d(r.corner(s) + k * up); });
  const CaseMeasures m = measure_run(r.run, MeasureOptions{});
  REQUIRE(m.fronts.size() == 4);
  for (const auto& f : m.fronts) {
    CHECK(f.bonds == 0);
    CHECK(f.x == Approx(r.corner(f.slip).x()));
    CHECK(f.y == Approx(r.corner(f.slip).y()));
  }
  CHECK(std::isnan(m.front_ps));
  CHECK(m.front_ps_samples == 0);
  CHECK(m.final_front_bonds == 0);
  CHECK(m.front_height_fraction == Approx(0).margin(1e-12));
  CHECK_FALSE(m.front_breached);
}

TEST_CASE("fault front: a bond index outside the frame is refused", "[sweep][measures][front]") {
  FrontRun r;
  r.add_chain(45);
  r.run.bond_j[3] = 999;  // outside the frames' 32 discs
  CHECK_THROWS_AS(measure_run(r.run, MeasureOptions{}), std::invalid_argument);
}

TEST_CASE("fault front: a front at the surface is breached and its frame leaves the slope", "[sweep][measures][front]") {
  FrontRun r;
  r.add_chain(45);
  // Last frame (slip 8): the chain's top is at corner y + 16 sin 45 = 24 sin 45; a surface 1.0 above
  // it puts the front within breach_margin (1.5). The frame at slip 6 keeps its flat 60.
  const double top_y = 24 * std::sin(45 / kDeg);
  for (double& y : r.run.surface.rbegin()->second.y) y = top_y + 1.0;
  const CaseMeasures m = measure_run(r.run, MeasureOptions{});
  REQUIRE(m.fronts.size() == 4);
  CHECK_FALSE(m.fronts.back().in_cover);
  CHECK(m.fronts[2].in_cover);
  CHECK(m.front_ps_samples == 3);
  CHECK(m.front_ps == Approx(3.0).epsilon(1e-9));  // the three frames below the surface
  CHECK(m.front_breached);
  CHECK(m.front_depth == Approx(1.0).epsilon(1e-9));
  const double corner_y = 8 * std::sin(45 / kDeg);
  CHECK(m.front_height_fraction == Approx((top_y - corner_y) / (top_y + 1.0 - corner_y)).epsilon(1e-9));
}
