// The measures behind the sweep's tables against analytic cases: tip propagation p/s, the
// deformed zone of a ramp surface, the velocity transition's boundary on a synthetic DEM field.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "io/run_file.hpp"
#include "simulate_test_util.hpp"
#include "study/cases.hpp"
#include "study/folder.hpp"
#include "study/measure.hpp"
#include "study/runner.hpp"
#include "study/tables.hpp"
#include "sweep_test_util.hpp"

namespace fs = std::filesystem;
using namespace tridem::app::study;
using namespace sweep_test;
using tridem_test::run_tridem;
using tridem_test::slurp;
using tridem_test::TempDir;

TEST_CASE("measured p/s is the slope of tip propagation against slip", "[sweep]") {
  // Analytic track: the tip leaves the basement tip along the fault at 2.5 x the slip.
  tridem::app::RunData run;
  run.fault_dip_deg = 45;
  run.tip_x = 50;
  run.tip_y = 0;
  run.width = 100;
  const double d = 45.0 * M_PI / 180.0;
  for (int k = 0; k <= 20; ++k) {
    const double s = 0.5 * k;
    run.tip.step.push_back(k * 1000);
    run.tip.slip.push_back(s);
    run.tip.x.push_back(50 + 2.5 * s * std::cos(d));
    run.tip.y.push_back(2.5 * s * std::sin(d));
  }
  // Flat cover 40 units thick: the track stays below it (max tip height 17.7).
  tridem::app::SurfaceSample top;
  for (int k = 0; k < 100; ++k) top.x.push_back(k + 0.5), top.y.push_back(40.0);
  run.surface[20000] = top;
  run.initial_position.resize(2, 100);
  run.radius.resize(100);
  for (int k = 0; k < 100; ++k) {
    run.initial_position.col(k) << k + 0.5, 39.5;
    run.radius[k] = 0.5;
  }
  const CaseMeasures m = measure_run(run, MeasureOptions{});
  CHECK(m.ps_samples == 20);  // slip 0 excluded
  CHECK(m.measured_ps == Approx(2.5).epsilon(1e-12));
  CHECK(m.tip_height_fraction ==
        Approx((2.5 * 10 - 10) * std::sin(d) / (40 - 10 * std::sin(d))).epsilon(1e-9));
  CHECK_FALSE(m.tip_breached);
}

TEST_CASE("deformed-zone width of a ramp surface", "[sweep]") {
  // Hanging-wall level 10 on the left, footwall level 0 on the right, a linear ramp from x = 40
  // to 60 (slope 0.5). With threshold 1 the zone is where the surface is more than 1 from both
  // levels: 42 < x < 58, 16 units, within a bin (1 unit) of sampling.
  tridem::app::RunData run;
  run.width = 100;
  run.fault_dip_deg = 45;
  tridem::app::SurfaceSample s;
  for (int k = 0; k < 100; ++k) {
    const double x = k + 0.5;
    s.x.push_back(x);
    s.y.push_back(x < 40 ? 10.0 : x > 60 ? 0.0 : 10.0 - 0.5 * (x - 40));
  }
  run.surface[1] = s;
  run.initial_position.resize(2, 0);
  const CaseMeasures m = measure_run(run, MeasureOptions{});
  CHECK(m.hanging_wall_level == Approx(10));
  CHECK(m.footwall_level == Approx(0));
  CHECK(m.zone_width == Approx(16).margin(1.0));            // 10 % of the relief 10: threshold 1
  CHECK(m.zone_width_threshold == Approx(16).margin(1.0));  // the absolute 1-unit threshold
  MeasureOptions wide;
  wide.zone_threshold = 0.25;  // 40.5 < x < 59.5
  CHECK(measure_run(run, wide).zone_width_threshold == Approx(19).margin(1.0));
  CHECK(measure_run(run, wide).zone_width == Approx(16).margin(1.0));  // relative: unchanged
  MeasureOptions relative;
  relative.zone_relief_fraction = 0.025;  // 0.25 of the relief 10
  CHECK(measure_run(run, relative).zone_width == Approx(19).margin(1.0));
  // The limb is the ramp: slope 0.5 between the hinges.
  CHECK(m.forelimb_dip_deg == Approx(std::atan(0.5) * 180 / M_PI).margin(0.01));
}

TEST_CASE("velocity transition boundary measured on a synthetic DEM field", "[sweep]") {
  // Rigid hanging wall left of a boundary rising to the left from the corner at 25 deg (an
  // antithetic dip of 25 deg), half speed in the zone, footwall at rest right of a 70 deg line.
  tridem::app::RunData run;
  run.fault_dip_deg = 45;
  run.tip_x = 100;
  run.tip_y = 0;
  run.width = 200;
  run.slip_per_step = 1e-4;
  const long a = 1000, b = 2000;
  const double slip_a = 0.1, increment = (b - a) * run.slip_per_step;
  const double d = 45.0 * M_PI / 180.0;
  const Eigen::Vector2d up(std::cos(d), std::sin(d));
  const Eigen::Vector2d corner = Eigen::Vector2d(run.tip_x, run.tip_y) + slip_a * up;
  std::vector<Eigen::Vector2d> points;
  for (double y = 0.25; y < 40; y += 0.5)
    for (double x = 0.25; x < 200; x += 0.5) points.emplace_back(x, y);
  const auto n = static_cast<Eigen::Index>(points.size());
  tridem::app::RunFrame frame;
  frame.step = a;
  frame.slip = slip_a;
  frame.position.resize(2, n);
  Eigen::Matrix2Xd disp(2, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector2d p = points[static_cast<std::size_t>(i)];
    frame.position.col(i) = p;
    const double h = p.y() - corner.y();
    const double hw_edge = corner.x() - h / std::tan(25.0 * M_PI / 180.0);
    const double fw_edge = corner.x() + h / std::tan(70.0 * M_PI / 180.0);
    const double f = h <= 0            ? (p.x() < corner.x() ? 1.0 : 0.0)
                     : p.x() < hw_edge ? 1.0
                     : p.x() < fw_edge ? 0.5
                                       : 0.0;
    disp.col(i) = f * increment * up;
  }
  run.kind.assign(static_cast<std::size_t>(n), 0);
  run.particles = n;
  run.steps = b;
  run.complete = true;
  run.mass = Eigen::VectorXd::Ones(n);
  run.bed.assign(static_cast<std::size_t>(n), 0);
  frame.velocity = Eigen::Matrix2Xd::Zero(2, n);
  run.frames[a] = frame;
  run.displacement[{a, b}] = disp;
  run.initial_position = frame.position;
  run.radius = Eigen::VectorXd::Constant(n, 0.25);
  tridem::app::SurfaceSample top;
  for (int k = 0; k < 200; ++k) top.x.push_back(k + 0.5), top.y.push_back(40.0);
  run.surface[b] = top;
  const TempDir dir("sweep-transition");
  tridem::app::write_run_file(dir.path / "run.h5", run);
  const CaseMeasures m = measure_case(dir.path, "synthetic", MeasureOptions{});
  REQUIRE(m.velocity.size() == 1);
  const VelocityWindowFit& v = m.velocity.front();
  CHECK(v.window == "1000_2000");
  CHECK(v.dem_boundary_rows > 10);
  CHECK(v.dem_hw_boundary_antithetic);
  CHECK(v.dem_hw_boundary_dip_deg == Approx(25).margin(1.5));
  CHECK_FALSE(v.fit.present);
  CHECK(std::isnan(v.hw_boundary_dip_deg));  // no fit: n/a, never a guess
}
