// Study measures of a run file (apps/study/measure.cpp, the adapter of dem/measures.hpp): the
// undeformed levels feed the zone width between the hinges and the forelimb mean dip; the
// post-hoc fault front; the fit measures (per-bed rms of the history fit, velocity-tip advance);
// the ensembles over packings and the statement rules (study/ensemble, study/statements).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <sstream>

#include "simulate_test_util.hpp"
#include "study/ensemble.hpp"
#include "study/measure.hpp"
#include "study/statements.hpp"
#include "trishear/kinematics.hpp"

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

TEST_CASE("zone width between the hinges ignores a hanging-wall sag the 1-unit threshold catches",
          "[sweep][measures]") {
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

TEST_CASE(
    "fault front: a straight broken-bond chain at 30 deg gives its end and p/s 1 + 2 cos 15 deg",
    "[sweep][measures][front]") {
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

TEST_CASE(
    "fault front: a disconnected cluster up-dip and a higher back-thrust branch do not move the "
    "front",
    "[sweep][measures][front]") {
  FrontRun r;
  r.add_chain(45);
  // A cluster that broke before the first frame, 30 to 34 units up-dip of the corner: its
  // nearest point is 14 units beyond the chain's top at slip 8, far more than the link 2.5.
  const Eigen::Vector2d up(std::cos(45 / kDeg), std::sin(45 / kDeg));
  for (int k = 0; k < 5; ++k)
    r.add_bond(100,
               [&r, up, k](double s) { return Eigen::Vector2d(r.corner(s) + (30.0 + k) * up); });
  // A back-thrust branch from the chain's 3rd bond, rising at 135 deg (normal to the fault) to
  // 10 units: 3 sin 45 + 10 sin 45 = 9.2 above the corner, higher than the chain's top
  // (2 S sin 45) up to slip 6, but never farther up-dip (3 against 2 S >= 4).
  const Eigen::Vector2d back(std::cos(135 / kDeg), std::sin(135 / kDeg));
  for (int k = 1; k <= 10; ++k)
    r.add_bond(1000, [&r, up, back, k](double s) {
      return Eigen::Vector2d(r.corner(s) + 3.0 * up + k * back);
    });
  const CaseMeasures m = measure_run(r.run, MeasureOptions{});
  REQUIRE(m.fronts.size() == 4);
  for (const auto& f : m.fronts) {
    const Eigen::Vector2d expected = r.corner(f.slip) + 2 * f.slip * up;
    CHECK(f.x == Approx(expected.x()).margin(1e-9));
    CHECK(f.y == Approx(expected.y()).margin(1e-9));
    CHECK(f.bonds ==
          static_cast<int>(std::lround(2 * f.slip)) + 10);  // chain + branch, not the cluster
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

TEST_CASE("fault front: no broken bonds leaves the front at the moved corner and p/s n/a",
          "[sweep][measures][front]") {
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

TEST_CASE("fault front: a front at the surface is breached and its frame leaves the slope",
          "[sweep][measures][front]") {
  FrontRun r;
  r.add_chain(45);
  // Last frame (slip 8): the chain's top is at corner y + 16 sin 45 = 24 sin 45; a surface 1.0
  // above it puts the front within breach_margin (1.5). The frame at slip 6 keeps its flat 60.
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
  CHECK(m.front_height_fraction ==
        Approx((top_y - corner_y) / (top_y + 1.0 - corner_y)).epsilon(1e-9));
}

// ---- fit measures: per-bed rms of the history fit, velocity-tip advance (measure_fits) --------

namespace {

// A run whose last frame is exactly the trishear forward model of its initial positions
// (fault 45 deg, apex 60, p/s 1.5, tip (50, -5), slip 10), with a history fit record holding
// those parameters; three beds of free discs, one welded disc.
struct ModelRun {
  tridem::app::RunData run;
  tridem::app::FitRecord fit;
  ModelRun() {
    run.width = 100;
    run.fault_dip_deg = 45;
    run.tip_x = 50;
    run.slip_per_step = 0.01;
    const int n = 90;
    run.initial_position.resize(2, n + 1);
    for (int i = 0; i < n; ++i) {
      run.initial_position.col(i) << 30 + (i % 30) * 1.5, 2 + 4 * (i / 30) + 0.1 * (i % 6);
      run.bed.push_back(i / 30);
      run.kind.push_back(0);
    }
    run.initial_position.col(n) << 5, 0.5;
    run.bed.push_back(0);
    run.kind.push_back(1);
    run.radius = Eigen::VectorXd::Constant(n + 1, 0.5);
    const tridem::trishear::Params<double> p{45 / kDeg, 60 / kDeg, 1.5, 1.0, 50, -5};
    tridem::app::RunFrame last;
    last.step = 1000;
    last.slip = 10;
    last.position =
        tridem::trishear::forward(p, 10.0, run.initial_position, tridem::trishear::Integration{24});
    last.position.col(n) = run.initial_position.col(n);
    run.frames[1000] = last;
    fit.present = true;
    using namespace tridem::fit;
    for (const auto& [param, value] : {std::pair{kPs, 1.5},
                                       {kApex, 60.0},
                                       {kTipX, 50.0},
                                       {kTipY, -5.0},
                                       {kSlip, 10.0},
                                       {kFaultAngle, 45.0},
                                       {kConcentration, 1.0}})
      fit.param[param].value = value;  // interface units: degrees
  }
};

}  // namespace

TEST_CASE(
    "history fit per bed: exact model gives zero rms, a misfit growing upward gives a positive "
    "slope",
    "[sweep][measures][fits]") {
  ModelRun r;
  CaseMeasures m;
  m.history = r.fit;
  tridem::app::study::measure_fits(r.run, m);
  REQUIRE(m.hist_bed_rms.size() == 3);
  for (double v : m.hist_bed_rms) CHECK(v == Approx(0).margin(1e-9));
  // Bed k's discs displaced by 0.5 k: rms 0.5 k, against mean heights 4 apart: slope 0.125.
  for (int i = 0; i < 90; ++i) r.run.frames[1000].position(0, i) += 0.5 * (i / 30);
  CaseMeasures shifted;
  shifted.history = r.fit;
  tridem::app::study::measure_fits(r.run, shifted);
  CHECK(shifted.hist_bed_rms[2] == Approx(1.0).epsilon(1e-6));
  CHECK(shifted.hist_bed_rms_slope == Approx(0.125).epsilon(1e-3));
  // No history fit: nothing measured.
  CaseMeasures none;
  tridem::app::study::measure_fits(r.run, none);
  CHECK(none.hist_bed_rms.empty());
  CHECK(std::isnan(none.hist_bed_rms_slope));
  const std::vector<double> rms = tridem::app::study::rms_per_bed({3, 4, NAN, 1}, {0, 0, 1, 2}, 4);
  CHECK(rms[0] == Approx(std::sqrt(12.5)));
  CHECK(std::isnan(rms[1]));  // only a NaN residual
  CHECK(rms[2] == Approx(1));
  CHECK(std::isnan(rms[3]));  // empty bed
}

TEST_CASE("velocity-tip advance between the first and the last window, against the front's",
          "[sweep][measures][fits]") {
  ModelRun r;
  CaseMeasures m;
  for (const char* w : {"100_200", "700_800"}) {
    tridem::app::study::VelocityWindowFit v;
    v.window = w;
    v.fit.present = true;
    const bool late = std::string(w) == "700_800";
    v.fit.param[tridem::fit::kTipX].value = late ? 60 : 50;
    v.fit.param[tridem::fit::kTipY].value = late ? 10 : 0;
    m.velocity.push_back(v);
  }
  tridem::app::study::FrontSample early, late;
  early.step = 100, early.up_dip_distance = 3;
  late.step = 700, late.up_dip_distance = 13;
  m.fronts = {early, late};
  tridem::app::study::measure_fits(r.run, m);
  CHECK(m.vel_tip_advance ==
        Approx(20 / std::sqrt(2.0)).epsilon(1e-12));  // (10, 10) along (cos 45, sin 45)
  CHECK(m.front_window_advance == Approx(10));
}

// ---- ensembles and the statement rules --------------------------------------------------------

TEST_CASE("ensemble statistics and columns: mean, sample sd, n over finite values",
          "[sweep][ensemble]") {
  using tridem::app::study::stats_of;
  const double v[] = {1, 2, NAN, 3};
  const auto s = stats_of(v);
  CHECK(s.n == 3);
  CHECK(s.mean == Approx(2));
  CHECK(s.sd == Approx(1));
  const double one[] = {5};
  CHECK(std::isnan(stats_of(one).sd));
  CHECK(stats_of(std::span<const double>{}).n == 0);
  // table.csv: the ensemble of two runs; integer columns stay integers while the mean is whole,
  // text columns join differing values.
  CaseMeasures a, b;
  a.name = b.name = "c";
  a.breaking_strain = b.breaking_strain = 0.05;
  a.bonds = b.bonds = 100;
  a.broken_bonds = 10, b.broken_bonds = 13;
  a.forelimb_dip_deg = 20, b.forelimb_dip_deg = 24;
  b.history.present = true;
  const std::string csv =
      tridem::app::study::ensemble_csv(tridem::app::study::table_columns(), {{a, b}});
  const std::vector<std::string> rows = [&] {
    std::vector<std::string> out;
    std::istringstream in(csv);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  }();
  REQUIRE(rows.size() == 2);
  auto field = [&](const std::string& name) {
    std::vector<std::string> h, r;
    std::stringstream hs(rows[0]), rs(rows[1]);
    for (std::string x; std::getline(hs, x, ',');) h.push_back(x);
    for (std::string x; std::getline(rs, x, ',');) r.push_back(x);
    for (std::size_t k = 0; k < h.size(); ++k)
      if (h[k] == name) return r[k];
    FAIL("no column " << name);
    return std::string();
  };
  CHECK(field("bonds") == "100");
  CHECK(field("broken_bonds") == "11.5");
  CHECK(field("broken_bonds_sd") == tridem::app::study::num(std::sqrt(4.5)));
  CHECK(field("forelimb_dip_deg") == "22");
  CHECK(field("forelimb_dip_deg_n") == "2");
  CHECK(field("fit_ps_n") == "0");
  CHECK(field("fit_ps") == "n/a");
  CHECK(field("hist_at_bound") == "n/a/none");
  CHECK(field("packings") == "2");
}

TEST_CASE("statements.md: every statement S1-S35 is a row, its verdict following the ensembles",
          "[sweep][statements]") {
  using namespace tridem::app::study;
  // The paper's seven models, three packings each, every measure n/a but the surface dip and
  // the zone width: the standard dips 24.5-25.5 (S4 agrees), the zone narrows with strength
  // (S15 agrees), the p/s of the weakest sits at 3 (S20 differs).
  const double zone[] = {40, 30, 20, 10};  // by breaking strain 0.01 ... 0.1
  std::vector<CaseEnsemble> cases;
  auto add = [&](double eps, double dip, double width) {
    CaseEnsemble e{"breaking_strain=" + num(eps) + ",dip=" + num(dip), 3, {}};
    for (int k = 0; k < 3; ++k) {
      CaseMeasures m;
      m.name = e.name;
      m.packing = k + 1;
      m.breaking_strain = eps;
      m.dip_deg = dip;
      m.forelimb_dip_deg = 24.5 + 0.5 * k;
      m.zone_width = width + k;
      m.history.present = true;
      m.history.param[tridem::fit::kPs].value = 3 + 0.1 * k;
      // The study's estimator (robust), which S20, S24, S33 and S34 rest on: the same p/s.
      EstimatorFit robust{"robust", m.history, 1.0};
      m.estimates.push_back(robust);
      e.runs.push_back(m);
    }
    cases.push_back(e);
  };
  for (double dip : {30.0, 45.0, 60.0, 80.0}) add(0.05, dip, zone[2]);
  add(0.01, 45, zone[0]);
  add(0.025, 45, zone[1]);
  add(0.1, 45, zone[3]);
  const std::string md = statements_markdown(cases);
  for (int s = 1; s <= 35; ++s)
    CHECK(md.find("\n| S" + std::to_string(s) + " | ") != std::string::npos);
  auto verdict = [&](const std::string& id) {
    const auto at = md.find("\n| " + id + " | ");
    const std::string row = md.substr(at + 1, md.find('\n', at + 1) - at - 1);
    std::vector<std::string> cells;  // ..., verdict, p, Holm p
    std::stringstream in(row);
    for (std::string c; std::getline(in, c, '|');) cells.push_back(c);
    const std::string v = cells[cells.size() - 3];
    return v.substr(1, v.size() - 2);
  };
  CHECK(verdict("S4") == "agrees");
  CHECK(verdict("S15") == "agrees");
  CHECK(verdict("S16") == "undetermined");  // equal dips in every case
  CHECK(verdict("S20") == "differs");
  CHECK(verdict("S29") == "undetermined");  // no velocity window
  CHECK(md.find("`forelimb_dip_deg`: standard: 25 ± 0.5 (3)") != std::string::npos);
  CHECK(md.find("agree, ") != std::string::npos);
  // S3 reads the paper's frames only: a frame at a window start (132,000, no relief yet: n/a)
  // does not break the trend of the four.
  for (CaseMeasures& m : cases[1].runs) {
    m.steps = 1056000;
    for (long step : {132000L, 330000L, 660000L, 858000L, 1056000L}) {
      FrameMeasures f;
      f.step = step;
      f.slip = static_cast<double>(step) * 2.5e-5;
      f.limb_dip_deg = step == 132000 ? NAN : static_cast<double>(step) / 40000.0 + 0.1 * m.packing;
      m.frame_measures.push_back(f);
    }
  }
  const std::string with_frames = statements_markdown(cases);
  const auto s3 = with_frames.find("\n| S3 | ");
  const std::string s3_row = with_frames.substr(s3, with_frames.find('\n', s3 + 1) - s3);
  CHECK(s3_row.find("| agrees |") != std::string::npos);
  CHECK(s3_row.find("slip 3.3") == std::string::npos);  // 132,000 x 2.5e-5
  // A history fit known not to have converged gives no determined p/s; unknown keeps it. The
  // same for the study's estimator, which S20 rests on.
  for (CaseMeasures& m : cases[4].runs) {
    m.hist_converged = 0;
    m.estimates.front().converged = 0;
  }
  CHECK(std::isnan(determined_history_ps(cases[4].runs[0])));
  CHECK(determined_history_ps(cases[5].runs[0]) == Approx(3));
  const std::string md2 = statements_markdown(cases);
  const auto s20 = md2.find("\n| S20 | ");
  CHECK(md2.substr(s20, md2.find('\n', s20 + 1) - s20)
            .find("`robust_ps_determined`: eps_b 0.01: n/a") != std::string::npos);
  CHECK(md2.substr(s20, md2.find('\n', s20 + 1) - s20).find("| undetermined |") !=
        std::string::npos);

  // statements.csv: one row per point of each check; S4's single check on the standard case.
  const std::string csv = statements_csv(cases);
  CHECK(csv.rfind("id,verdict,check,column,cases,rule,check_verdict,point,mean,sd,n,p,p_holm\n",
                  0) == 0);
  // S4: 25 +- 0.5 (3) against 20 and 30, T = 17.3 with 2 df: p = 1 - t / sqrt(2 + t^2).
  const double t4 = 5 / (0.5 / std::sqrt(3.0));
  CHECK(csv.find("\nS4,agrees,1,forelimb_dip_deg,standard,within 20 to 30 (t tests at both "
                 "ends),agrees,standard,25,0.5,3," +
                 tridem::app::fmt::general(1 - t4 / std::sqrt(2 + t4 * t4), 6) + ",") !=
        std::string::npos);
  CHECK(csv.find("\nS15,agrees,1,zone_width,strength series (dip 45),\"decreasing with eps_b "
                 "(Welch, first vs last)\",agrees,eps_b 0.01,41,1,3,") != std::string::npos);
  CHECK(csv.find("\nS29,undetermined,1,dem_hw_boundary_antithetic_deg,strongest at dip 45,within "
                 "15 to 35 (t tests at both ends),undetermined,eps_b 0.1,n/a,n/a,0," +
                 tridem::app::fmt::general(NAN, 6) + ",") != std::string::npos);
}

TEST_CASE("a fit file's converged key: 1, 0, or NaN when absent", "[sweep][statements]") {
  tridem_test::TempDir dir("fit-converged");
  std::ofstream(dir.path / "yes.json") << R"({"converged": true, "rms": 1})";
  std::ofstream(dir.path / "no.json") << R"({"converged": false})";
  std::ofstream(dir.path / "old.json") << R"({"rms": 1})";
  std::ofstream(dir.path / "bad.json") << "{";
  using tridem::app::study::fit_converged;
  CHECK(fit_converged(dir.path / "yes.json") == 1.0);
  CHECK(fit_converged(dir.path / "no.json") == 0.0);
  CHECK(std::isnan(fit_converged(dir.path / "old.json")));
  CHECK(std::isnan(fit_converged(dir.path / "bad.json")));
  CHECK(std::isnan(fit_converged(dir.path / "missing.json")));
}
