// The Zehnder & Allmendinger (2000) field: incompressibility, boundary values, continuity,
// limits and NaN-freedom (docs/trishear.md "Integration scheme").
#include <ceres/jet.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "helpers.hpp"

using namespace tridem::trishear;
using namespace tridem::trishear::testing;
using J2 = ceres::Jet<double, 2>;

TEST_CASE("field: zero divergence inside the zone for any s (exact derivatives via Jets)",
          "[trishear][field]") {
  for (double s : {0.5, 1.0, 1.7, 3.0, 10.0}) {
    for (double apex : {20.0, 60.0, 100.0}) {
      const J2 m(std::tan(rad(apex) / 2));
      for (double x : {0.3, 1.0, 7.0}) {
        for (double u : {-0.95, -0.6, -0.2, 0.15, 0.5, 0.9}) {
          const Vec2<J2> P(J2(x, 0), J2(u * m.a * x, 1));
          const Vec2<J2> v = tip_frame_velocity(P, m, J2(s), J2(1.0));
          const double div = v(0).v[0] + v(1).v[1];
          INFO("s=" << s << " apex=" << apex << " x=" << x << " u=" << u);
          CHECK(std::abs(div) < 1e-13);
        }
      }
    }
  }
}

TEST_CASE("field: boundary values on y = m x, y = -m x and y = 0", "[trishear][field]") {
  for (double s : {0.5, 1.0, 2.0, 4.0}) {
    for (double v0 : {1.0, -1.0}) {
      const double m = std::tan(rad(60) / 2);
      const auto top = zone_velocity(1.0, m, s, v0);
      const auto bottom = zone_velocity(-1.0, m, s, v0);
      const auto middle = zone_velocity(0.0, m, s, v0);
      CHECK(top(0) == Approx(v0).margin(1e-15));
      CHECK(top(1) == Approx(0.0).margin(1e-15));
      CHECK(bottom(0) == Approx(0.0).margin(1e-15));
      CHECK(bottom(1) == Approx(0.0).margin(1e-15));
      CHECK(middle(0) == Approx(v0 / 2).epsilon(1e-15));
      CHECK(middle(1) == Approx(-v0 * m / (2 * (1 + s))).epsilon(1e-15));
      // The piecewise field is continuous across both boundaries.
      const double x = 5, eps = 1e-9;
      const auto in_top = tip_frame_velocity(Vec2<double>(x, m * x * (1 - eps)), m, s, v0);
      const auto hw = tip_frame_velocity(Vec2<double>(x, m * x * (1 + eps)), m, s, v0);
      const auto in_bottom = tip_frame_velocity(Vec2<double>(x, -m * x * (1 - eps)), m, s, v0);
      const auto fw = tip_frame_velocity(Vec2<double>(x, -m * x * (1 + eps)), m, s, v0);
      CHECK((in_top - hw).norm() < 1e-6);
      CHECK((in_bottom - fw).norm() < 1e-6);
      CHECK(hw == Vec2<double>(v0, 0));
      CHECK(fw == Vec2<double>(0, 0));
    }
  }
}

TEST_CASE("field: regions, the tip is hanging wall, no NaN anywhere", "[trishear][field]") {
  const double m = std::tan(rad(60) / 2);
  CHECK(region(Vec2<double>(0, 0), m) == Region::hanging_wall);
  CHECK(region(Vec2<double>(-1, 0), m) == Region::hanging_wall);
  CHECK(region(Vec2<double>(-1, -1e-12), m) == Region::footwall);
  CHECK(region(Vec2<double>(1, 0), m) == Region::zone);
  CHECK(region(Vec2<double>(1e-300, 0), m) == Region::zone);
  CHECK(region(Vec2<double>(1, m), m) == Region::hanging_wall);
  CHECK(region(Vec2<double>(1, -m), m) == Region::footwall);
  // On the fault line ahead of the tip, at the tip, at x -> 0+ and at denormal offsets.
  for (double s : {0.3, 1.0, 2.0, 5.0}) {
    for (const Vec2<double>& P :
         {Vec2<double>(3, 0), Vec2<double>(0, 0), Vec2<double>(1e-300, 0),
          Vec2<double>(1e-300, 1e-301), Vec2<double>(5e-324, -0.0), Vec2<double>(-0.0, 0.0)}) {
      const auto v = tip_frame_velocity(P, m, s, 1.0);
      CHECK(std::isfinite(v(0)));
      CHECK(std::isfinite(v(1)));
      // Jets: value and derivatives finite too (sign(0) = 0, 0^e = 0 without log(0)).
      ceres::Jet<double, 3> ms(m, 0), ss(s, 1);
      const Vec2<ceres::Jet<double, 3>> Pj(ceres::Jet<double, 3>(P(0), 2),
                                           ceres::Jet<double, 3>(P(1)));
      const auto vj = tip_frame_velocity(Pj, ms, ss, ceres::Jet<double, 3>(1.0));
      for (int c = 0; c < 2; ++c) {
        CHECK(std::isfinite(vj(c).a));
        for (int k = 0; k < 3; ++k) CHECK(std::isfinite(vj(c).v[k]));
      }
    }
  }
  // The global velocity on the fault line ahead of the tip, with the tip moved by slip.
  const auto p = params(30, 60, 1.5, 2.0);
  const Vec2<double> X = tip_position(p, 4.0) + Vec2<double>(std::cos(rad(30)), std::sin(rad(30)));
  const auto v = velocity(p, 4.0, X, 1.0);
  CHECK(std::isfinite(v(0)));
  CHECK(std::isfinite(v(1)));
}

TEST_CASE("field: global velocity is the fault-frame field rotated by the dip",
          "[trishear][field]") {
  const auto p = params(40, 70, 2.0, 1.0, 3.0, -2.0);
  // Rigid hanging wall far behind the tip moves along the fault at |v0| = 1.
  const Vec2<double> hw(p.tip_x - 20, p.tip_y + 10);
  const auto v = velocity(p, 0.0, hw, 1.0);
  CHECK(v(0) == Approx(std::cos(rad(40))));
  CHECK(v(1) == Approx(std::sin(rad(40))));
  const auto vn = velocity(p, 0.0, hw, -1.0);
  CHECK(vn(0) == Approx(-std::cos(rad(40))));
  const Vec2<double> fw(p.tip_x + 5, p.tip_y - 20);
  CHECK(velocity(p, 0.0, fw, 1.0).norm() == 0.0);
  // After slip S the tip is (p/s) S further up-dip, for either slip sign.
  const auto tip = tip_position(p, -5.0);
  CHECK(tip(0) == Approx(3.0 + 10 * std::cos(rad(40))));
  CHECK(tip(1) == Approx(-2.0 + 10 * std::sin(rad(40))));
}

TEST_CASE("field: s -> infinity tends to rigid slip on the extended fault line",
          "[trishear][field]") {
  const double m = std::tan(rad(60) / 2);
  double previous = std::numeric_limits<double>::infinity();
  for (double s : {10.0, 100.0, 1000.0, 10000.0}) {
    double worst = 0;
    for (double u : {-0.9, -0.5, -0.1, 0.1, 0.5, 0.9}) {
      const auto v = zone_velocity(u, m, s, 1.0);
      const Vec2<double> rigid(u > 0 ? 1.0 : 0.0, 0.0);
      worst = std::max(worst, (v - rigid).norm());
    }
    INFO("s = " << s << " worst departure " << worst);
    // |u|^(1/s) - 1 ~ ln|u| / s: the departure falls like 1/s.
    CHECK(worst < 1.5 / s);
    CHECK(worst < previous);
    previous = worst;
  }
}

TEST_CASE("field: validation names the field, the value (in degrees) and the rule",
          "[trishear][field]") {
  CHECK_NOTHROW(validate(params(30, 60, 1.5)));
  CHECK_NOTHROW(validate(params(90, 179, 0.0, 0.1)));
  CHECK_THROWS_WITH(validate(params(30, 0, 1)),
                    Catch::Contains("apex_angle [deg] = 0") && Catch::Contains("(0, 180)"));
  CHECK_THROWS_WITH(validate(params(30, 180, 1)), Catch::Contains("apex_angle [deg] = 180"));
  CHECK_THROWS_WITH(validate(params(0, 60, 1)),
                    Catch::Contains("fault_angle [deg] = 0") && Catch::Contains("(0, 90]"));
  CHECK_THROWS_WITH(validate(params(95, 60, 1)), Catch::Contains("fault_angle [deg] = 95"));
  CHECK_THROWS_WITH(validate(params(30, 60, -1)),
                    Catch::Contains("ps = -1") && Catch::Contains(">= 0"));
  CHECK_THROWS_WITH(validate(params(30, 60, 1, 0)), Catch::Contains("s = 0"));
  CHECK_THROWS_WITH(validate(params(30, 60, std::nan(""))),
                    Catch::Contains("ps = nan") && Catch::Contains("finite"));
  CHECK_THROWS_WITH(validate(Integration{0}), Catch::Contains("increments = 0"));
  CHECK_THROWS_AS(validate(params(30, 60, 1, 1, std::numeric_limits<double>::infinity())),
                  std::invalid_argument);
}

TEST_CASE("flat beds: points per bed, spacing and bed index", "[trishear][beds]") {
  const auto beds = flat_beds({2, 4, 6}, -50, 50, 1);
  REQUIRE(beds.xy.cols() == 3 * 101);
  REQUIRE(beds.bed.size() == 303);
  CHECK(beds.xy(0, 0) == -50);
  CHECK(beds.xy(0, 100) == 50);
  CHECK(beds.xy(1, 101) == 4);
  CHECK(beds.bed[202] == 2);
  CHECK(flat_beds({0}, 0, 0.95, 0.5).xy.cols() == 2);
  CHECK_THROWS_WITH(flat_beds({1}, 0, 10, 0), Catch::Contains("dx = 0"));
  CHECK_THROWS_WITH(flat_beds({1}, 10, 0, 1), Catch::Contains("x_max = 0"));
  CHECK_THROWS_AS(flat_beds({}, 0, 10, 1), std::invalid_argument);
  CHECK_THROWS_AS(flat_beds({std::nan("")}, 0, 10, 1), std::invalid_argument);
}

TEST_CASE("field: global velocity Jets agree with finite differences", "[trishear][field]") {
  using J = ceres::Jet<double, 8>;  // fault, apex, ps, s, tip_x, tip_y, X, Y
  const auto p = params(35, 70, 1.3, 1.6, 0.5, -1.0);
  const double slip_done = 3.0;
  // A point inside the zone, off the fault line (the field is smooth there).
  const Vec2<double> X = from_tip_frame(p, slip_done, Vec2<double>(6.0, 1.1));
  const double v[8] = {p.fault_angle, p.apex_angle, p.ps, p.s, p.tip_x, p.tip_y, X(0), X(1)};
  auto eval = [&](const double* w) {
    return velocity(Params<double>{w[0], w[1], w[2], w[3], w[4], w[5]}, slip_done,
                    Vec2<double>(w[6], w[7]), 1.0);
  };
  J jv[8];
  for (int k = 0; k < 8; ++k) jv[k] = J(v[k], k);
  const Vec2<J> vj = velocity(Params<J>{jv[0], jv[1], jv[2], jv[3], jv[4], jv[5]}, J(slip_done),
                              Vec2<J>(jv[6], jv[7]), J(1.0));
  for (int k = 0; k < 8; ++k) {
    double up[8], down[8];
    std::copy(v, v + 8, up);
    std::copy(v, v + 8, down);
    const double h = 1e-6;
    up[k] += h;
    down[k] -= h;
    const Vec2<double> fd = (eval(up) - eval(down)) / (2 * h);
    for (int c = 0; c < 2; ++c) {
      INFO("parameter " << k << " component " << c);
      CHECK(vj(c).v[k] == Approx(fd(c)).epsilon(1e-6).margin(1e-8));
    }
  }
}
