// Measures of DEM runs (dem/measures.hpp): the surface profile; the forelimb mean dip
// (dem::forelimb_mean_dip_deg) against analytic profiles, beside the steepest local slope
// (dem::forelimb_dip_deg) it replaces as the study's limb dip; the fault front's cluster.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "dem/measures.hpp"

using namespace tridem::dem;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

// Hanging wall (left) at hw, a planar limb dipping `dip_deg` to the right, footwall at fw; 1-unit
// bins centred at k + 0.5, as dem::surface_profile writes them.
SurfaceProfile ramp_profile(double hw, double fw, double dip_deg, double limb_top_x, int bins) {
  const double slope = std::tan(dip_deg / kDeg);
  SurfaceProfile p;
  for (int k = 0; k < bins; ++k) {
    const double x = k + 0.5;
    p.x.push_back(x);
    p.y.push_back(std::clamp(hw - slope * (x - limb_top_x), fw, hw));
  }
  return p;
}

}  // namespace

TEST_CASE("surface profile: envelope of the disc tops at bin centres, forelimb dip of a ramp",
          "[dem][observers]") {
  Eigen::Matrix2Xd x(2, 3);
  x << 0.5, 1.2, 3.5, 1.0, 2.0, 5.0;
  Eigen::VectorXd r(3);
  r << 0.5, 0.6, 1.0;
  const SurfaceProfile s = surface_profile(x, r, 5.0, 1.0);
  // bin centres 0.5 .. 4.5; disc 0 spans [0, 1], disc 1 [0.6, 1.8] (covers 1.5 only), disc 2
  // [2.5, 4.5]
  REQUIRE(s.x.size() == 5);
  CHECK(s.x[0] == 0.5);
  CHECK(s.y[0] == Approx(1.5));                           // disc 0 top
  CHECK(s.y[1] == Approx(2.0 + std::sqrt(0.36 - 0.09)));  // disc 1 at u = 0.3
  CHECK(s.x[2] == 2.5);                                   // 2.5 touched by disc 2's rim
  CHECK(s.y[2] == Approx(5.0));
  CHECK(s.y[3] == Approx(6.0));
  CHECK(s.y[4] == Approx(5.0));
  // A flat - ramp - flat profile: the smoothed steepest dip is the ramp's, atan(0.5) = 26.565 deg.
  SurfaceProfile ramp;
  for (int k = 0; k < 60; ++k) {
    const double xx = k + 0.5;
    ramp.x.push_back(xx);
    ramp.y.push_back(xx < 20 ? 40.0 : xx < 40 ? 40.0 + 0.5 * (xx - 20) : 50.0);
  }
  CHECK(forelimb_dip_deg(ramp) == Approx(std::atan(0.5) * 180 / M_PI).epsilon(1e-9));
  SurfaceProfile flat{{0.5, 1.5, 2.5, 3.5}, {40, 40, 40, 40}};
  CHECK(forelimb_dip_deg(flat) == 0.0);
}

TEST_CASE("forelimb mean dip: a planar 30 deg limb between two flats", "[dem][observers][limb]") {
  const SurfaceProfile p = ramp_profile(60.0, 40.0, 30.0, 40.0, 120);
  // The middle half of the relief lies on the plane, so the line fit is exact there.
  CHECK(forelimb_mean_dip_deg(p, 40.0, 60.0) == Approx(30.0).margin(0.01));
  CHECK(forelimb_dip_deg(p) == Approx(30.0).margin(0.01));  // no roughness: the two agree
  // A footwall-up geometry (relief < 0) is the mirror case.
  CHECK(forelimb_mean_dip_deg(p, 60.0, 40.0) == Approx(30.0).margin(0.01));
  // The limb: smoothed heights within 45-55, i.e. x within 10 / tan 30 = 17.3 of the limb's middle
  // (x = 57.3) plus the few bins the 9-bin average of the plane leaves unchanged: all on the plane.
  const LimbDip limb = forelimb_limb(p, 40.0, 60.0);
  CHECK(limb.bins == Approx(17.3).margin(1.0));
  CHECK(0.5 * (limb.x_first + limb.x_last) ==
        Approx(40.0 + 10.0 / std::tan(30.0 / kDeg)).margin(1.0));
  CHECK(limb.x_last - limb.x_first == limb.bins - 1);
}

TEST_CASE(
    "forelimb mean dip: +-0.5 noise on a 30 deg limb stays within 2 deg, the steepest slope reads "
    "high",
    "[dem][observers][limb]") {
  const SurfaceProfile clean = ramp_profile(60.0, 40.0, 30.0, 40.0, 120);
  std::mt19937 rng(20031);
  std::uniform_real_distribution<double> noise(-0.5, 0.5);
  double worst_error = 0, error_sum = 0, steepest_excess_sum = 0;
  int steepest_higher = 0;
  constexpr int kTrials = 40;
  for (int t = 0; t < kTrials; ++t) {
    SurfaceProfile p = clean;
    for (double& y : p.y) y += noise(rng);
    const double mean_dip = forelimb_mean_dip_deg(p, 40.0, 60.0), steepest = forelimb_dip_deg(p);
    worst_error = std::max(worst_error, std::abs(mean_dip - 30.0));
    error_sum += mean_dip - 30.0;
    steepest_excess_sum += steepest - 30.0;
    if (steepest > mean_dip) ++steepest_higher;
  }
  const double bias = error_sum / kTrials, steepest_bias = steepest_excess_sum / kTrials;
  INFO("mean dip: worst error " << worst_error << " deg, bias " << bias << "; steepest: bias "
                                << steepest_bias << ", above the mean dip in " << steepest_higher
                                << " of " << kTrials);
  CHECK(worst_error < 2.0);
  CHECK(std::abs(bias) < 0.3);  // unbiased: 40 trials of ~0.6 deg scatter
  // A maximum over a noisy profile is biased upward.
  CHECK(steepest_bias > 1.0);
  CHECK(steepest_higher >= kTrials * 9 / 10);
}

TEST_CASE(
    "forelimb mean dip: a disc-sized block on the limb barely moves it, the steepest slope jumps",
    "[dem][observers][limb]") {
  SurfaceProfile p = ramp_profile(60.0, 40.0, 30.0, 40.0, 120);
  // A block one disc diameter (1.5) high and 2 bins wide sitting on the middle of the limb.
  const double clean_steepest = forelimb_dip_deg(p);
  for (std::size_t k = 0; k < p.x.size(); ++k)
    if (p.x[k] > 56.0 && p.x[k] < 58.0) p.y[k] += 1.5;
  const double mean_dip = forelimb_mean_dip_deg(p, 40.0, 60.0);
  const double steepest = forelimb_dip_deg(p);
  INFO("mean dip " << mean_dip << ", steepest " << steepest << " (clean " << clean_steepest << ")");
  CHECK(std::abs(mean_dip - 30.0) < 1.0);
  CHECK(steepest > clean_steepest + 3.0);
}

TEST_CASE(
    "forelimb mean dip: tanh fold equals the analytic least-squares dip over the 25-75 % band",
    "[dem][observers][limb]") {
  // y = -(h/2) tanh(x / w): levels +-h/2, R = -h (hanging wall left, high). The band |y| <= h/4 is
  // |x| <= a = w atanh(1/2). Least-squares slope over it: b = int x y dx / int x^2 dx (odd
  // profile), evaluated here by Simpson's rule on the analytic curve.
  const double h = 30.0, w = 30.0, centre = 100.5;
  SurfaceProfile p;
  for (int k = 0; k < 200; ++k) {
    p.x.push_back(k + 0.5);
    p.y.push_back(-0.5 * h * std::tanh((k + 0.5 - centre) / w));
  }
  const double a = w * std::atanh(0.5);
  const int n = 2000;
  double sxy = 0, sxx = 0;
  for (int i = 0; i <= n; ++i) {
    const double x = -a + 2 * a * i / n, weight = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    sxy += weight * x * (-0.5 * h * std::tanh(x / w));
    sxx += weight * x * x;
  }
  const double ls_dip = std::atan(std::abs(sxy / sxx)) * kDeg;
  const double secant_dip = std::atan((0.5 * h) / (2 * a)) * kDeg;  // chord between 25 % and 75 %
  const double mean_dip = forelimb_mean_dip_deg(p, -0.5 * h, 0.5 * h);
  INFO("mean dip " << mean_dip << ", analytic LS " << ls_dip << ", secant " << secant_dip);
  CHECK(mean_dip == Approx(ls_dip).margin(0.2));
  // The limb is steepest at its middle, so the line fit is a little steeper than the chord
  // (by 0.8 deg here) and far below the steepest tangent, atan(h / 2w) = 26.6 deg.
  CHECK(mean_dip > secant_dip);
  CHECK(mean_dip - secant_dip < 1.5);
  CHECK(forelimb_dip_deg(p) > mean_dip + 1.0);
}

TEST_CASE("forelimb mean dip: bad levels throw, an unmeasurable limb is NaN",
          "[dem][observers][limb]") {
  const SurfaceProfile p = ramp_profile(60.0, 40.0, 30.0, 40.0, 120);
  CHECK_THROWS_AS(forelimb_mean_dip_deg(p, 40.0, 40.0), std::invalid_argument);
  CHECK_THROWS_AS(forelimb_mean_dip_deg(p, NAN, 60.0), std::invalid_argument);
  CHECK_THROWS_AS(forelimb_mean_dip_deg(p, 40.0, INFINITY), std::invalid_argument);
  try {
    forelimb_mean_dip_deg(p, 40.0, 40.0);
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("relief") != std::string::npos);
  }
  // A flat surface never enters the band: nothing to measure.
  const SurfaceProfile flat = ramp_profile(40.0, 40.0, 30.0, 40.0, 50);
  CHECK(std::isnan(forelimb_mean_dip_deg(flat, 40.0, 60.0)));
  // A vertical scarp: the 9-bin smoothing puts 4 bins in the band (60, 60, 40, 40 raw), whose
  // line has slope 8: a scarp reads as a scarp (82.9 deg), not as a limb.
  SurfaceProfile step;
  for (int k = 0; k < 60; ++k) step.x.push_back(k + 0.5), step.y.push_back(k < 30 ? 60.0 : 40.0);
  CHECK(forelimb_mean_dip_deg(step, 40.0, 60.0) == Approx(std::atan(8.0) * kDeg).margin(1e-9));
}

TEST_CASE("moving average: truncated window at the ends", "[dem][observers][limb]") {
  const std::vector<double> y{0, 3, 6, 9, 12};
  const std::vector<double> s = moving_average(y, 1);
  CHECK(s[0] == Approx(1.5));
  CHECK(s[2] == Approx(6.0));
  CHECK(s[4] == Approx(10.5));
  CHECK(moving_average(y, 0) == y);
  CHECK_THROWS_AS(moving_average(y, -1), std::invalid_argument);
}

TEST_CASE("fault front: the cluster is seeded within the link of the corner, a bad link is refused",
          "[dem][measures][front]") {
  const Eigen::Vector2d corner(0, 0), up(std::cos(45 / kDeg), std::sin(45 / kDeg));
  Eigen::Matrix2Xd mid(2, 3);
  mid.col(0) = 3.0 * up;  // beyond a link of 2.5 from the corner
  mid.col(1) = 5.0 * up;
  mid.col(2) = 7.0 * up;
  FaultFront f = fault_front(mid, corner, up, 2.5);
  CHECK(f.bonds == 0);
  CHECK(f.point.norm() == Approx(0).margin(1e-12));
  f = fault_front(mid, corner, up, 3.0);
  CHECK(f.bonds == 3);
  CHECK((f.point - 7.0 * up).norm() == Approx(0).margin(1e-12));
  CHECK_THROWS_AS(fault_front(mid, corner, up, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(fault_front(mid, corner, up, NAN), std::invalid_argument);
}

TEST_CASE("compaction: near-vertical bond strain per layer and the top's settlement",
          "[dem][measures][compaction]") {
  // Disc 0-1: a vertical bond shortened by 1 % (midpoint y = 1.495, first layer); disc 2-3: a
  // horizontal bond stretched by 50 %, not near-vertical; disc 4 starts at y = 8 (within a layer
  // of the top, 10) and settles by 0.1.
  Eigen::Matrix2Xd initial(2, 5), now(2, 5);
  initial << 0, 0, 5, 6, 9, 1, 2, 1, 1, 8;
  now << 0, 0, 5, 6.5, 9, 1, 1.99, 1, 1, 7.9;
  const Bonds bonds{{0, 2}, {1, 3}, {1.0, 1.0}, {-1, -1}};
  const Compaction c = compaction(initial, now, bonds, 10.0, 5.0);
  REQUIRE(c.layers.size() == 2);
  CHECK(c.layers[0].bonds == 1);
  CHECK(c.layers[0].strain == Approx(-0.01).epsilon(1e-9));
  CHECK(c.layers[1].bonds == 0);
  CHECK(std::isnan(c.layers[1].strain));
  CHECK(c.top_settlement == Approx(0.1).epsilon(1e-9));
  CHECK(c.column_strain == Approx(0.1 / 8).epsilon(1e-9));
  CHECK_THROWS_AS(compaction(initial, now, bonds, 10.0, 0.0), std::invalid_argument);
}
