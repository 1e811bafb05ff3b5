// Study measures of the final surface (apps/study/measure.cpp): the undeformed levels feed the
// zone width between the hinges and the forelimb mean dip.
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
