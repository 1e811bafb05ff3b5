// Measures of the marker beds and of the fold's hinges (dem/measures.hpp, beds.cpp and
// surface.cpp) against constructed cases: bed-top envelopes, the orthogonal thickness of a tilted
// planar bed and of concentric arcs, the curvature of parabolas and of a breached monocline
// beside a fault, the hinges and chord dip of a planar limb, the fold's asymmetry about the
// fault, and a tanh fold whose width grows linearly with height.
#include <catch2/catch.hpp>
#include <cmath>

#include "dem/measures.hpp"

using namespace tridem::dem;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

// 1-unit bins centred at k + 0.5 over [0, width), y = f(x).
template <class F>
SurfaceProfile profile(int width, F f) {
  SurfaceProfile p;
  for (int k = 0; k < width; ++k) p.x.push_back(k + 0.5), p.y.push_back(f(k + 0.5));
  return p;
}

}  // namespace

TEST_CASE("bed tops: the surface envelope of each bed's discs, bad bed arrays are refused",
          "[dem][measures][beds]") {
  Eigen::Matrix2Xd x(2, 3);
  x << 0.5, 0.5, 3.5, 1.0, 3.0, 1.0;
  Eigen::VectorXd r(3);
  r << 0.5, 0.5, 1.0;
  const std::vector<std::int32_t> bed = {0, 1, 0};
  const std::vector<SurfaceProfile> tops = bed_tops(x, r, bed, 2, 5.0);
  REQUIRE(tops.size() == 2);
  // Bed 0: disc 0 over bin 0.5, disc 2 over 2.5 ... 4.5; bed 1: disc 1 over bin 0.5 only.
  REQUIRE(tops[0].x == std::vector<double>{0.5, 2.5, 3.5, 4.5});
  CHECK(tops[0].y[0] == Approx(1.5));
  CHECK(tops[0].y[2] == Approx(2.0));
  REQUIRE(tops[1].x == std::vector<double>{0.5});
  CHECK(tops[1].y[0] == Approx(3.5));
  // The whole cover's surface is the envelope of both.
  const SurfaceProfile all = surface_profile(x, r, 5.0);
  CHECK(all.y[0] == Approx(3.5));
  CHECK_THROWS_AS(bed_tops(x, r, std::vector<std::int32_t>{0, 1}, 2, 5.0), std::invalid_argument);
  CHECK_THROWS_AS(bed_tops(x, r, bed, 0, 5.0), std::invalid_argument);
}

TEST_CASE(
    "orthogonal thickness: a tilted planar bed and concentric arcs give their normal thickness",
    "[dem][measures][beds]") {
  // A bed 3 units thick normal to its bedding, dipping 50 deg: vertical thickness 3 / cos 50
  // = 4.67.
  const double dip = 50 / kDeg, t = 3.0;
  const SurfaceProfile base = profile(100, [&](double x) { return 10 + x * std::tan(dip); });
  const SurfaceProfile top =
      profile(100, [&](double x) { return 10 + x * std::tan(dip) + t / std::cos(dip); });
  const LayerThickness planar = layer_thickness_ratio(base, top, t);
  REQUIRE(planar.x.size() == 100);
  for (std::size_t k = 0; k < planar.x.size(); ++k)
    if (planar.x[k] > 10 && planar.x[k] < 90) CHECK(planar.ratio[k] == Approx(1.0).epsilon(1e-9));
  // Concentric arcs about (50, 0), radii 30 and 32: thickness 2 everywhere, at every dip.
  const SurfaceProfile inner =
      profile(100, [](double x) { return std::sqrt(std::max(0.0, 900 - (x - 50) * (x - 50))); });
  const SurfaceProfile outer =
      profile(100, [](double x) { return std::sqrt(std::max(0.0, 1024 - (x - 50) * (x - 50))); });
  const LayerThickness arcs = layer_thickness_ratio(inner, outer, 2.0);
  int checked = 0;
  for (std::size_t k = 0; k < arcs.x.size(); ++k)
    if (std::abs(arcs.x[k] - 50) < 22) {
      CHECK(arcs.ratio[k] == Approx(1.0).margin(0.005));
      ++checked;
    }
  CHECK(checked == 44);  // limb dips up to 47 deg
  // A top below its base (crossed envelopes) gives a negative ratio; the window mean averages.
  const LayerThickness crossed = layer_thickness_ratio(top, base, t);
  CHECK(crossed.ratio[50] == Approx(-1.0).epsilon(1e-9));
  CHECK(window_mean(planar, 40, 60) == Approx(1.0).epsilon(1e-9));
  CHECK(std::isnan(window_mean(planar, 200, 210)));
  CHECK(std::isnan(window_mean(planar, NAN, 10)));
  CHECK_THROWS_AS(layer_thickness_ratio(base, top, 0.0), std::invalid_argument);
}

TEST_CASE("curvature: a parabola's y'' and the anticline-syncline pair beside a fault",
          "[dem][measures][beds]") {
  const SurfaceProfile p = profile(60, [](double x) { return 3 + 0.5 * x + 0.02 * x * x; });
  CHECK(profile_curvature(p, 10, 20) == Approx(0.04).epsilon(1e-9));
  CHECK(std::isnan(profile_curvature(p, 10, 12)));  // fewer than 5 bins
  // A breached monocline: the hanging-wall side (left of x = 100) convex up, y'' = -0.1; the
  // footwall side concave up, y'' = +0.1; the fault from (95, 0) to (110, 30) crosses the bed
  // top at x = 100, between its two cut-offs (y 20 and 5).
  const SurfaceProfile bed = profile(200, [](double x) {
    const double u = x - 100;
    return u < 0 ? 20 - 0.05 * u * u : 5 + 0.05 * u * u;
  });
  const FaultSegment fault{Eigen::Vector2d(95, 0), Eigen::Vector2d(110, 30)};
  const FaultSideCurvature c = fault_side_curvature(bed, fault, 6.0, 1.0);
  CHECK(c.crossing_x == Approx(100).margin(1.0));
  CHECK(c.hanging_wall == Approx(-0.1).margin(0.01));
  CHECK(c.footwall == Approx(0.1).margin(0.01));
  // A fault that ends below the bed does not cut it.
  const FaultSideCurvature uncut = fault_side_curvature(
      bed, FaultSegment{Eigen::Vector2d(95, 0), Eigen::Vector2d(98, 6)}, 6.0, 1.0);
  CHECK(std::isnan(uncut.crossing_x));
  CHECK(std::isnan(uncut.hanging_wall));
  CHECK(std::isnan(fault_side_curvature(bed, FaultSegment{}, 6.0, 1.0).footwall));
}

TEST_CASE("hinges and chord dip of a planar limb, the fold's share on the hanging-wall side",
          "[dem][measures][beds]") {
  // Hanging wall at 60 (left), footwall at 40, a 30 deg limb from x = 100: the hinges lie where
  // the smoothed profile leaves its levels by 10 % of the relief (2 units).
  const double slope = std::tan(30 / kDeg);
  const SurfaceProfile p =
      profile(200, [&](double x) { return std::clamp(60 - slope * (x - 100), 40.0, 60.0); });
  const SurfaceMeasures m = measure_surface(p, 200, MeasureOptions{});
  CHECK(m.hinge_left == Approx(100 + 2 / slope).margin(1.5));
  CHECK(m.hinge_right == Approx(100 + 18 / slope).margin(1.5));
  CHECK(m.zone_width == Approx(m.hinge_right - m.hinge_left));
  CHECK(m.chord_dip_deg == Approx(30).margin(1.0));
  // Fault line from the corner (100, 10) at 45 deg meets height 15 at x = 105.
  CHECK(hanging_wall_fraction(90, 110, Eigen::Vector2d(100, 10), 45 / kDeg, 15) ==
        Approx(0.75).epsilon(1e-12));
  CHECK(hanging_wall_fraction(90, 110, Eigen::Vector2d(100, 10), 45 / kDeg, 50) == 1.0);
  CHECK(hanging_wall_fraction(90, 110, Eigen::Vector2d(100, 10), 45 / kDeg, -50) == 0.0);
  CHECK(std::isnan(hanging_wall_fraction(110, 90, Eigen::Vector2d(100, 10), 45 / kDeg, 15)));
  // A flat surface has no hinges.
  const SurfaceMeasures flat =
      measure_surface(profile(200, [](double) { return 40.0; }), 200, MeasureOptions{});
  CHECK(std::isnan(flat.hinge_left));
  CHECK(std::isnan(flat.chord_dip_deg));
}

TEST_CASE(
    "bed measures: a tanh fold widening with height thins at the anticline and thickens at the "
    "syncline",
    "[dem][measures][beds]") {
  // Ten bed tops, initially flat at 4 (k + 1); finally uplifted by U = 12 on the left through a
  // tanh step of half-width w_k = 2 + 0.5 h_k about x = 150. Between the 10 % hinges the width of
  // a tanh step is 2 atanh(0.8) w, so d(width)/dh = atanh(0.8) and the width at h = 0 is
  // 4 atanh(0.8).
  const int beds = 10;
  const double U = 12, x0 = 150;
  const double a08 = std::atanh(0.8);
  std::vector<SurfaceProfile> initial, final;
  for (int k = 0; k < beds; ++k) {
    const double h = 4.0 * (k + 1);
    initial.push_back(profile(300, [h](double) { return h; }));
    const double w = 2 + 0.5 * h;
    final.push_back(
        profile(300, [=](double x) { return h + 0.5 * U * (1 - std::tanh((x - x0) / w)); }));
  }
  const MeasureOptions o;
  const BedMeasures m =
      measure_beds(initial, final, Eigen::Matrix2Xd(2, 0), FaultSegment{}, 300, 0.0, o);
  REQUIRE(m.top.size() == static_cast<std::size_t>(beds));
  CHECK(m.height[3] == Approx(16));
  // Each edge is found to within a bin.
  for (int k = 0; k < beds; ++k)
    CHECK(m.top[k].zone_width == Approx(2 * a08 * (2 + 2.0 * (k + 1))).margin(2.0));
  CHECK(m.width_height_slope == Approx(a08).margin(0.1));
  CHECK(m.width_at_base == Approx(4 * a08).margin(1.5));
  // Beds below are narrower and so steeper: the limb dip falls with height. A bed's top widens
  // faster than its base: at the anticlinal hinge its top has dropped more than its base (the bed
  // thins), at the synclinal hinge less (it thickens), as in a trishear fold.
  CHECK(m.dip_height_slope < 0);
  CHECK(m.hinge_beds == beds - 1);
  CHECK(m.anticline_thickness_ratio < 0.95);
  CHECK(m.syncline_thickness_ratio > 1.05);
  CHECK(m.fault_cut_beds == 0);  // no fault
  CHECK(m.anticline_broken_density == 0);

  // A parallel fold: every bed top the base top offset by 4 k along its normal (a gentle tanh,
  // curvature radius > 100, so the offsets do not cross): normal thickness 1 everywhere.
  const auto base = [x0](double x) { return 4 + 3 * (1 - std::tanh((x - x0) / 15)); };
  const auto slope = [x0](double x) {
    const double c = std::cosh((x - x0) / 15);
    return -3 / (15 * c * c);
  };
  std::vector<SurfaceProfile> parallel;
  for (int k = 0; k < beds; ++k) {
    std::vector<double> ox, oy;
    for (double x = -50; x < 350; x += 0.05) {
      const double n = std::sqrt(1 + slope(x) * slope(x));
      ox.push_back(x - 4 * k * slope(x) / n), oy.push_back(base(x) + 4 * k / n);
    }
    parallel.push_back(profile(300, [&](double x) { return profile_at(ox, oy, x); }));
  }
  const BedMeasures even =
      measure_beds(initial, parallel, Eigen::Matrix2Xd(2, 0), FaultSegment{}, 300, 0.0, o);
  CHECK(even.hinge_beds == beds - 1);
  CHECK(even.anticline_thickness_ratio == Approx(1).margin(0.01));
  CHECK(even.syncline_thickness_ratio == Approx(1).margin(0.01));
  CHECK(even.limb_thickness_ratio == Approx(1).margin(0.01));
  CHECK(even.zone_thickness_log_rms < 0.01);
  CHECK(m.zone_thickness_log_rms > 0.05);

  // Broken bonds per unit area: a fold of vertically shifted beds (vertical thickness 4
  // everywhere) is antisymmetric about x0, so both hinge windows of a bed hold the same area:
  // two broken bonds in bed 1's anticlinal window against one in its synclinal window give
  // twice the density.
  std::vector<SurfaceProfile> shifted;
  for (int k = 0; k < beds; ++k) {
    const double h = 4.0 * (k + 1);
    shifted.push_back(
        profile(300, [=](double x) { return h + 0.5 * U * (1 - std::tanh((x - x0) / 8.0)); }));
  }
  const double left = measure_surface(shifted[1], 300, o).hinge_left,
               right = measure_surface(shifted[1], 300, o).hinge_right;
  Eigen::Matrix2Xd broken(2, 3);
  broken << left, left + 1, right, 16.8, 16.8, 7.2;
  const BedMeasures dense = measure_beds(initial, shifted, broken, FaultSegment{}, 300, 0.0, o);
  CHECK(dense.syncline_broken_density > 0);
  CHECK(dense.anticline_broken_density == Approx(2 * dense.syncline_broken_density).epsilon(1e-9));
  CHECK_THROWS_AS(
      measure_beds(initial, std::vector<SurfaceProfile>(3), broken, FaultSegment{}, 300, 0, o),
      std::invalid_argument);
}
