// Growth strata in the trishear model (docs/trishear.md "Growth strata"): a bed laid down flat at
// slip s_d is deformed by the kinematics from s_d to s, checked against the general kinematics
// (the velocity field at the slip done, integrated from s_d) and against its restoration.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "helpers.hpp"
#include "trishear/trishear.hpp"

using namespace tridem::trishear;
using tridem::trishear::testing::params;

namespace {

// The standard synthetic fold of docs/fit.md "Growth strata": dip 45, p/s 2, apex 60, slip 26.4.
const Params<double> kFold = params(45, 60, 2.0);
constexpr double kSlip = 26.4;

// The general kinematics: dX/dt = velocity(p, t, X) (the field with the tip where the slip done
// t has put it), integrated by classical RK4 from slip t0 to t1 in `steps` steps.
Eigen::Vector2d integrate_field(const Params<double>& p, double t0, double t1, Eigen::Vector2d X,
                                int steps) {
  const double dt = (t1 - t0) / steps, h = std::abs(dt);  // slip done (signed), its magnitude
  const double v0 = t1 >= t0 ? 1.0 : -1.0;
  for (int k = 0; k < steps; ++k) {
    const double t = t0 + dt * k;
    const Eigen::Vector2d k1 = velocity(p, t, X, v0);
    const Eigen::Vector2d k2 = velocity(p, t + dt / 2, Eigen::Vector2d(X + h / 2 * k1), v0);
    const Eigen::Vector2d k3 = velocity(p, t + dt / 2, Eigen::Vector2d(X + h / 2 * k2), v0);
    const Eigen::Vector2d k4 = velocity(p, t + dt, Eigen::Vector2d(X + h * k3), v0);
    X += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return X;
}

}  // namespace

TEST_CASE("growth: after_slip moves the tip only, and slip 0 leaves the fold as it is",
          "[trishear][growth]") {
  const Params<double> q = after_slip(kFold, 6.0);
  const Eigen::Vector2d tip = tip_position(kFold, 6.0);
  CHECK(q.tip_x == tip.x());
  CHECK(q.tip_y == tip.y());
  CHECK(q.ps == kFold.ps);
  CHECK(q.apex_angle == kFold.apex_angle);
  const Params<double> same = after_slip(kFold, 0.0);
  CHECK(same.tip_x == kFold.tip_x);
  CHECK(same.tip_y == kFold.tip_y);
  // The same tip for a normal fault: it propagates up-dip by (p/s)|s_d| whatever the sign.
  CHECK(after_slip(kFold, -6.0).tip_x == tip.x());
}

TEST_CASE("growth: a bed laid down at s_d follows the field from s_d, not from 0",
          "[trishear][growth]") {
  const double s_d = 9.0, level = 12.0;
  for (double x = -30; x <= 40; x += 2.5) {
    const Eigen::Vector2d X_d(x, level);
    const Eigen::Vector2d model = forward_from(kFold, s_d, kSlip, X_d, Integration{400});
    const Eigen::Vector2d general = integrate_field(kFold, s_d, kSlip, X_d, 40000);
    INFO("x " << x << " model " << model.transpose() << " general " << general.transpose());
    CHECK((model - general).norm() < 1e-6);
  }
  // The composition: a pre-growth point advected to s_d and then from s_d is the point advected
  // from 0 (the library's own kinematics, default increments).
  for (double x = -30; x <= 40; x += 2.5) {
    const Eigen::Vector2d X0(x, 6.0);
    const Eigen::Vector2d at_deposition = forward(kFold, s_d, X0);
    CHECK((forward_from(kFold, s_d, kSlip, at_deposition) - forward(kFold, kSlip, X0)).norm() <
          1e-6);
  }
  // From 0 by the remaining slip (the tip where it started) is another fold: somewhere the
  // two differ by far more than the integration error.
  double largest = 0;
  for (double x = -30; x <= 40; x += 2.5) {
    const Eigen::Vector2d X_d(x, level);
    largest = std::max(
        largest, (forward_from(kFold, s_d, kSlip, X_d) - forward(kFold, kSlip - s_d, X_d)).norm());
  }
  CHECK(largest > 1.0);
}

TEST_CASE("growth: restored by the slip after its deposition a growth bed is flat again",
          "[trishear][growth]") {
  for (double s_d : {3.0, 12.0, 21.0}) {
    const double level = 10.0 + 0.5 * s_d;
    // x off the levels' grid (.25): no point on the fault line y = x itself, whose side rounding
    // decides (x = level = 16 restored 8 units away in an -O1 build)
    for (double x = -29.75; x <= 40; x += 1.0) {
      const Eigen::Vector2d X_d(x, level);
      const Eigen::Vector2d deformed = forward_from(kFold, s_d, kSlip, X_d);
      const Eigen::Vector2d restored = backward_to(kFold, s_d, kSlip, deformed);
      INFO("s_d " << s_d << " x " << x);
      CHECK(std::abs(restored.y() - level) < 1e-6);
      CHECK(std::abs(restored.x() - x) < 1e-6);
    }
  }
  // A normal fault's growth bed (negative slips) likewise.
  const Eigen::Vector2d X_d(5.0, 8.0);
  const Eigen::Vector2d deformed = forward_from(kFold, -4.0, -10.0, X_d);
  CHECK((backward_to(kFold, -4.0, -10.0, deformed) - X_d).norm() < 1e-6);
}

TEST_CASE("growth: a schedule every DS of slip at rate R above the pre-growth top",
          "[trishear][growth]") {
  const std::vector<GrowthBed> beds = growth_schedule(kSlip, 14.0, 0.5, 3.0);
  REQUIRE(beds.size() == 8);  // 3, 6, ..., 24
  for (std::size_t k = 0; k < beds.size(); ++k) {
    CHECK(beds[k].deposition_slip == Approx(3.0 * (k + 1)));
    CHECK(beds[k].level == Approx(14.0 + 1.5 * (k + 1)));
  }
  const std::vector<GrowthBed> to_end = growth_schedule(-9.0, 0.0, 1.0, 3.0);
  REQUIRE(to_end.size() == 3);  // the last at the final slip itself, signed like the slip
  CHECK(to_end.back().deposition_slip == -9.0);
  CHECK(to_end.back().level == 9.0);
  CHECK_THROWS_WITH(growth_schedule(10, 0, -1, 3), Catch::Contains("growth rate = -1"));
  CHECK_THROWS_WITH(growth_schedule(10, 0, 1, 0), Catch::Contains("growth every = 0"));
}

TEST_CASE("growth strata: the bed laid at the final slip is flat, earlier ones onlap the fold",
          "[trishear][growth]") {
  const PointSet pre = flat_beds({2, 6, 10, 14}, -40, 60, 1.0);
  const std::vector<GrowthBed> beds = growth_schedule(kSlip, 14.0, 0.5, 3.0);
  std::vector<GrowthBed> with_last = beds;
  with_last.push_back({kSlip, 14.0 + 0.5 * kSlip});
  const GrowthStrata g =
      growth_strata(kFold, kSlip, pre, with_last, -40, 60, 1.0, Integration{}, 4);
  REQUIRE(g.bed.size() == static_cast<std::size_t>(g.deformed.cols()));
  const int last = 4 + static_cast<int>(with_last.size()) - 1;
  int last_points = 0;
  for (Eigen::Index k = 0; k < g.deformed.cols(); ++k) {
    const auto i = static_cast<std::size_t>(k);
    CHECK(g.deposited(1, k) == with_last[static_cast<std::size_t>(g.bed[i] - 4)].level);
    if (g.bed[i] != last) continue;
    ++last_points;
    CHECK(g.deformed(0, k) == g.deposited(0, k));  // deformed by no slip at all: exactly flat
    CHECK(g.deformed(1, k) == g.deposited(1, k));
  }
  CHECK(last_points > 0);
  // Onlap: at slip 3 the hanging wall has lifted the top bed (14) by 3 sin 45 = 2.1 above the
  // first growth level 15.5, so that bed is absent far behind the tip and present on the
  // undisturbed footwall ahead of it.
  bool behind = false, ahead = false;
  for (Eigen::Index k = 0; k < g.deformed.cols(); ++k) {
    if (g.bed[static_cast<std::size_t>(k)] != 4) continue;
    behind = behind || g.deposited(0, k) < -20;
    ahead = ahead || g.deposited(0, k) > 50;
  }
  CHECK_FALSE(behind);
  CHECK(ahead);
  // Every kept point lay at or above the surface of its time: the top pre-growth bed there.
  const Eigen::Matrix2Xd top_then = forward(kFold, 3.0, flat_beds({14}, -40, 60, 0.05).xy);
  for (Eigen::Index k = 0; k < g.deformed.cols(); ++k) {
    if (g.bed[static_cast<std::size_t>(k)] != 4) continue;
    for (Eigen::Index j = 0; j < top_then.cols(); ++j)
      if (std::abs(top_then(0, j) - g.deposited(0, k)) < 0.02) CHECK(top_then(1, j) <= 15.5 + 0.05);
  }
  CHECK_THROWS_WITH(
      growth_strata(kFold, kSlip, pre, {{30.0, 20.0}}, -40, 60, 1.0, Integration{}, 4),
      Catch::Contains("growth bed deposition_slip = 30"));
  CHECK_THROWS_WITH(
      growth_strata(kFold, kSlip, pre, {{-3.0, 20.0}}, -40, 60, 1.0, Integration{}, 4),
      Catch::Contains("growth bed deposition_slip = -3"));
}
