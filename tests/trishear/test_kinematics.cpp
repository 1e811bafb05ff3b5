// Forward/backward kinematics against exact results: rigid blocks, the p/s = 1, s = 1, apex 60
// closed form, stream-function conservation, area preservation, reversibility, the apex -> 0
// limit and Jet derivatives against finite differences.
#include <ceres/jet.h>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <vector>

#include "helpers.hpp"

using namespace tridem::trishear;
using namespace tridem::trishear::testing;

namespace {

// docs/trishear.md "Integration scheme": p/s = 1, s = 1, apex 60, start at tip-frame (10, 0):
// x = 10 (1 - 3S/40)^(2/3), y = (m - w) x, w = m (1 - 3S/40)^(-1/3), until the point leaves
// the zone through y = -m x at S = 35/3; it is fixed afterwards, so its tip-frame x then
// falls by (p/s) per unit slip.
Vec2<double> closed_form_tip_frame(double S) {
  const double m = std::tan(rad(30));
  const double exit = 35.0 / 3.0, Se = std::min(S, exit);
  const double f = 1 - 3 * Se / 40;
  const double x = 10 * std::pow(f, 2.0 / 3.0);
  const double w = m * std::pow(f, -1.0 / 3.0);
  return {x - std::max(0.0, S - exit), (m - w) * x};
}

double polygon_area(const Eigen::Matrix2Xd& p) {
  double a = 0;
  for (Eigen::Index i = 0, n = p.cols(); i < n; ++i) {
    const Eigen::Index j = (i + 1) % n;
    a += p(0, i) * p(1, j) - p(0, j) * p(1, i);
  }
  return 0.5 * a;
}

struct Case {
  const char* name;
  Params<double> p;
  double slip;
};

std::vector<Case> cases() {
  return {{"reverse p/s 1.5 s 1", params(30, 60, 1.5, 1.0), 10.0},
          {"reverse p/s 0.5 s 2", params(45, 80, 0.5, 2.0, 1.0, -2.0), 12.0},
          {"reverse p/s 2.5 s 0.7", params(60, 40, 2.5, 0.7), 8.0},
          {"reverse p/s 0 (fixed tip)", params(35, 70, 0.0, 1.0), 6.0},
          {"normal p/s 1 s 1", params(60, 60, 1.0, 1.0), -10.0},
          {"normal p/s 2 s 1.5", params(45, 90, 2.0, 1.5), -6.0},
          {"vertical fault", params(90, 50, 1.2, 1.0), 9.0}};
}

Eigen::Matrix2Xd grid(double x0, double x1, double y0, double y1, int nx, int ny) {
  Eigen::Matrix2Xd g(2, nx * ny);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      g.col(i * ny + j) << x0 + (x1 - x0) * i / (nx - 1.0), y0 + (y1 - y0) * j / (ny - 1.0);
  return g;
}

}  // namespace

TEST_CASE("kinematics: closed form p/s = 1, s = 1, apex 60 within 1e-6 for slip <= 30",
          "[trishear][kinematics]") {
  const auto p = params(30, 60, 1.0, 1.0, 2.0, -1.0);
  const Vec2<double> X0 = from_tip_frame(p, 0.0, Vec2<double>(10, 0));
  // The value quoted in docs/trishear.md "Integration scheme".
  const Vec2<double> at4 = to_tip_frame(p, 4.0, forward(p, 4.0, X0));
  CHECK(at4(0) == Approx(7.8837352).margin(5e-8));
  CHECK(at4(1) == Approx(-0.5746395).margin(5e-8));
  double worst = 0;
  for (double S : {0.5, 1.0, 2.0, 4.0, 8.0, 11.0, 11.6, 35.0 / 3.0, 11.7, 15.0, 20.0, 25.0, 30.0}) {
    const Vec2<double> P = to_tip_frame(p, S, forward(p, S, X0));
    const double err = (P - closed_form_tip_frame(S)).norm();
    INFO("S = " << S << " error " << err);
    CHECK(err < 1e-6);
    worst = std::max(worst, err);
  }
  WARN("closed form: worst error with the default increments = " << worst);
}

TEST_CASE("kinematics: closed-form accuracy holds for any increment count",
          "[trishear][kinematics]") {
  // Substeps are capped at a fixed fraction of the distance to the tip, so even one increment
  // stays accurate; more increments only refine steps far from the tip.
  const auto p = params(30, 60, 1.0, 1.0);
  const Vec2<double> X0 = from_tip_frame(p, 0.0, Vec2<double>(10, 0));
  for (int n : {1, 3, 10, 100, 1000}) {
    double e = 0;
    for (double S : {4.0, 11.0, 20.0, 30.0})
      e = std::max(
          e, (to_tip_frame(p, S, forward(p, S, X0, Integration{n})) - closed_form_tip_frame(S))
                 .norm());
    INFO("increments " << n << " error " << e);
    CHECK(e < 1e-7);
  }
}

TEST_CASE("kinematics: the hanging wall translates rigidly by the slip vector",
          "[trishear][kinematics]") {
  // p/s >= 1 (reverse) or any normal slip: a hanging-wall point never meets the zone.
  for (const auto& [p, slip] :
       {std::pair{params(30, 60, 1.5), 10.0}, std::pair{params(60, 90, 1.0), 7.0},
        std::pair{params(45, 60, 0.3), -9.0}}) {
    const Vec2<double> d = slip * Vec2<double>(std::cos(p.fault_angle), std::sin(p.fault_angle));
    for (const Vec2<double>& P0 : {Vec2<double>(-5, 3), Vec2<double>(-20, 0.01), Vec2<double>(2, 5),
                                   Vec2<double>(1e-9, 1e-9), Vec2<double>(-1, 1e-9)}) {
      const Vec2<double> X0 = from_tip_frame(p, 0.0, P0);
      const Vec2<double> X = forward(p, slip, X0);
      CHECK((X - X0 - d).norm() < 1e-12);
    }
  }
}

TEST_CASE("kinematics: footwall points never move", "[trishear][kinematics]") {
  for (const auto& c : cases()) {
    for (const Vec2<double>& P0 : {Vec2<double>(-5, -0.001), Vec2<double>(-30, -8),
                                   Vec2<double>(3, -20), Vec2<double>(10, -10)}) {
      const Vec2<double> X0 = from_tip_frame(c.p, 0.0, P0);
      INFO(c.name);
      if (region(P0, std::tan(c.p.apex_angle / 2)) != Region::footwall) continue;
      CHECK(forward(c.p, c.slip, X0) == X0);
    }
  }
}

TEST_CASE("kinematics: the tip-frame stream function is conserved along every path",
          "[trishear][kinematics]") {
  for (const auto& c : cases()) {
    const double m = std::tan(c.p.apex_angle / 2), v0 = c.slip > 0 ? 1.0 : -1.0;
    const double S = std::abs(c.slip);
    const Eigen::Matrix2Xd X0 = grid(-15.2, 25.1, -12.1, 15.3, 21, 19);
    const Eigen::Matrix2Xd X = forward(c.p, c.slip, X0);
    double worst = 0;
    for (Eigen::Index i = 0; i < X0.cols(); ++i) {
      const double before =
          stream_function(to_tip_frame(c.p, 0.0, Vec2<double>(X0.col(i))), m, c.p.s, c.p.ps, v0);
      const double after =
          stream_function(to_tip_frame(c.p, S, Vec2<double>(X.col(i))), m, c.p.s, c.p.ps, v0);
      worst = std::max(worst, std::abs(after - before));
    }
    INFO(c.name << ": worst stream-function change " << worst);
    CHECK(worst < 1e-6);
  }
}

TEST_CASE("kinematics: area is preserved (Jacobian determinant 1, polygon areas)",
          "[trishear][kinematics]") {
  using J2 = ceres::Jet<double, 2>;
  for (const auto& c : cases()) {
    const Params<J2> pj{J2(c.p.fault_angle), J2(c.p.apex_angle), J2(c.p.ps),
                        J2(c.p.s),           J2(c.p.tip_x),      J2(c.p.tip_y)};
    double worst = 0;
    const Eigen::Matrix2Xd X0 =
        grid(-10.3, 20.1, -8.05, 12.2, 13, 11);  // off the tip and fault line
    for (Eigen::Index i = 0; i < X0.cols(); ++i) {
      const Vec2<J2> X = forward(pj, J2(c.slip), Vec2<J2>(J2(X0(0, i), 0), J2(X0(1, i), 1)));
      const double det = X(0).v[0] * X(1).v[1] - X(0).v[1] * X(1).v[0];
      worst = std::max(worst, std::abs(det - 1));
    }
    INFO(c.name << ": worst |det J - 1| " << worst);
    CHECK(worst < 1e-5);
  }
  // A disc ahead of the tip, sheared through the zone and partly out into the footwall. (It
  // stays below the separatrix u* = 2 - sqrt(3): a disc across it is drawn out around the tip
  // into a curve that no polygon of a few thousand chords follows.)
  for (const auto& [p, centre_tip, slip] :
       {std::tuple{params(30, 60, 1.5), Vec2<double>(8, -1.5), 10.0},
        std::tuple{params(45, 80, 0.5), Vec2<double>(5, 3.0), 8.0}}) {
    const int n = 4000;
    Eigen::Matrix2Xd ring(2, n);
    const Vec2<double> centre = from_tip_frame(p, 0.0, centre_tip);
    for (int k = 0; k < n; ++k)
      ring.col(k) = centre + Vec2<double>(std::cos(2 * M_PI * k / n), std::sin(2 * M_PI * k / n));
    const double a0 = polygon_area(ring), a1 = polygon_area(forward(p, slip, ring));
    INFO("areas " << a0 << " -> " << a1);
    CHECK(std::abs(a1 / a0 - 1) < 1e-6);
  }
}

TEST_CASE("kinematics: forward then backward returns the start", "[trishear][kinematics]") {
  for (const auto& c : cases()) {
    // Beds pass close to the tip (0.05 above and below it) but not through it: hanging-wall
    // points exactly on the fault plane reach the tip and stall there for p/s < 1, a
    // measure-zero set that no backward model can separate again (docs/trishear.md).
    const auto beds = flat_beds({-6, -3, -1, -0.05, 0.05, 0.5, 2, 5, 9}, -40, 40, 0.5);
    const Eigen::Matrix2Xd X = forward(c.p, c.slip, beds.xy);
    const Eigen::Matrix2Xd back = backward(c.p, c.slip, X);
    const double worst = (back - beds.xy).colwise().norm().maxCoeff();
    INFO(c.name << ": worst round-trip error " << worst);
    CHECK(worst < 1e-6);
  }
}

TEST_CASE("kinematics: apex -> 0 tends to rigid slip on the extended fault",
          "[trishear][kinematics]") {
  const auto base = params(45, 60, 1.5);
  const double slip = 10;
  const Eigen::Matrix2Xd X0 = grid(-30, 30, -20, 20, 31, 40);  // no point exactly on the fault line
  auto departure = [&](double apex_deg, double min_distance) {
    auto p = base;
    p.apex_angle = rad(apex_deg);
    const Eigen::Matrix2Xd X = forward(p, slip, X0);
    const Vec2<double> d = slip * Vec2<double>(std::cos(p.fault_angle), std::sin(p.fault_angle));
    double worst = 0;
    for (Eigen::Index i = 0; i < X0.cols(); ++i) {
      const double fy = to_tip_frame(p, 0.0, Vec2<double>(X0.col(i)))(1);
      if (std::abs(fy) < min_distance) continue;
      const Vec2<double> rigid = Vec2<double>(X0.col(i)) + (fy > 0 ? d : Vec2<double>::Zero());
      worst = std::max(worst, (Vec2<double>(X.col(i)) - rigid).norm());
    }
    return worst;
  };
  double previous = std::numeric_limits<double>::infinity();
  for (double apex : {60.0, 20.0, 5.0, 1.0}) {
    const double w = departure(apex, 0.0);
    INFO("apex " << apex << " departure " << w);
    CHECK(w < previous);
    previous = w;
  }
  // Once the zone is thinner than a point's distance from the fault line, it is exactly rigid.
  CHECK(departure(0.1, 0.2) < 1e-9);
}

TEST_CASE("kinematics: s -> infinity tends to rigid slip on the extended fault",
          "[trishear][kinematics]") {
  // As s grows the zone's velocity jumps from 0 to v0 across y = 0 ever more sharply: points
  // above the fault line move with the hanging wall, points below stay.
  const double slip = 8;
  const Eigen::Matrix2Xd X0 = grid(-20.3, 30.1, -15.2, 15.1, 26, 31);
  auto departure = [&](double s) {
    const auto p = params(40, 60, 1.5, s);
    const Eigen::Matrix2Xd X = forward(p, slip, X0);
    const Vec2<double> d = slip * Vec2<double>(std::cos(p.fault_angle), std::sin(p.fault_angle));
    double sum = 0;
    for (Eigen::Index i = 0; i < X0.cols(); ++i) {
      const double fy = to_tip_frame(p, 0.0, Vec2<double>(X0.col(i)))(1);
      const Vec2<double> rigid = Vec2<double>(X0.col(i)) + (fy > 0 ? d : Vec2<double>::Zero());
      sum += (Vec2<double>(X.col(i)) - rigid).norm();
    }
    return sum / static_cast<double>(X0.cols());
  };
  double previous = std::numeric_limits<double>::infinity();
  for (double s : {1.0, 10.0, 100.0, 1000.0}) {
    const double w = departure(s);
    INFO("s " << s << " mean departure " << w);
    CHECK(w < previous);
    previous = w;
  }
  CHECK(previous < 0.05 * departure(1.0));
}

TEST_CASE("kinematics: Jet derivatives agree with central finite differences",
          "[trishear][kinematics]") {
  constexpr int N = 9;  // fault, apex, ps, s, tip_x, tip_y, slip, x0, y0
  using J = ceres::Jet<double, N>;
  struct Probe {
    Params<double> p;
    double slip;
    Vec2<double> tip_frame_start;
  };
  const std::vector<Probe> probes = {
      {params(30, 60, 1.5, 1.0), 10.0, {6, 0.8}},      // through the zone, exits to the footwall
      {params(45, 80, 0.5, 0.8, 1, 2), 8.0, {-3, 2}},  // hanging wall entering the zone
      {params(60, 50, 2.0, 1.0), -6.0, {4, -1}},       // normal slip
      {params(35, 70, 1.0, 1.0), 5.0, {9, -2}}};       // stays in the zone
  for (const auto& pr : probes) {
    const Vec2<double> X0 = from_tip_frame(pr.p, 0.0, pr.tip_frame_start);
    const double values[N] = {pr.p.fault_angle, pr.p.apex_angle, pr.p.ps, pr.p.s, pr.p.tip_x,
                              pr.p.tip_y,       pr.slip,         X0(0),   X0(1)};
    auto eval = [&](const double* v) {
      return forward(Params<double>{v[0], v[1], v[2], v[3], v[4], v[5]}, v[6],
                     Vec2<double>(v[7], v[8]));
    };
    J jv[N];
    for (int k = 0; k < N; ++k) jv[k] = J(values[k], k);
    const Vec2<J> Xj =
        forward(Params<J>{jv[0], jv[1], jv[2], jv[3], jv[4], jv[5]}, jv[6], Vec2<J>(jv[7], jv[8]));
    const Vec2<double> Xd = eval(values);
    CHECK(Xj(0).a == Approx(Xd(0)).epsilon(1e-14));
    CHECK(Xj(1).a == Approx(Xd(1)).epsilon(1e-14));
    for (int k = 0; k < N; ++k) {
      double up[N], down[N];
      std::copy(values, values + N, up);
      std::copy(values, values + N, down);
      const double h = 1e-6 * std::max(1.0, std::abs(values[k]));
      up[k] += h;
      down[k] -= h;
      const Vec2<double> fd = (eval(up) - eval(down)) / (2 * h);
      for (int c = 0; c < 2; ++c) {
        INFO("probe start (" << pr.tip_frame_start.transpose() << ") parameter " << k
                             << " component " << c);
        CHECK(Xj(c).v[k] == Approx(fd(c)).epsilon(1e-5).margin(1e-6));
      }
    }
  }
}

TEST_CASE("kinematics: s = 1 held fixed (the folded linear drift) matches the general field",
          "[trishear][kinematics]") {
  // A Jet s with a derivative part takes the general pow formula; a constant s = 1 (double, or a
  // Jet without derivatives: a fit that holds s) the folded one. Same values and derivatives.
  // The grid is offset so that no start lies on the tip or on the fault line (u = 0), where the
  // general formula's |u|^(1/s) has no derivative (pow_abs returns a constant 0 there).
  constexpr int N = 7;  // fault, apex, ps, tip_x, tip_y, slip, s
  using J = ceres::Jet<double, N>;
  const Eigen::Matrix2Xd starts = grid(-20.13, 19.91, -7.97, 12.07, 21, 11);
  double worst_value = 0, worst_derivative = 0;
  for (const Case& c : cases()) {
    if (c.p.s != 1.0) continue;
    const double v[N] = {c.p.fault_angle, c.p.apex_angle, c.p.ps, c.p.tip_x,
                         c.p.tip_y,       c.slip,         1.0};
    J general[N], held[N];
    for (int k = 0; k < N; ++k) {
      general[k] = J(v[k], k);
      held[k] = k == N - 1 ? J(1.0) : J(v[k], k);
    }
    const Params<J> pg{general[0], general[1], general[2], general[6], general[3], general[4]};
    const Params<J> ph{held[0], held[1], held[2], held[6], held[3], held[4]};
    for (Eigen::Index i = 0; i < starts.cols(); ++i) {
      const Vec2<J> X(J(starts(0, i)), J(starts(1, i)));
      for (bool fwd : {true, false}) {
        const Vec2<J> a = fwd ? forward(pg, general[5], X) : backward(pg, general[5], X);
        const Vec2<J> b = fwd ? forward(ph, held[5], X) : backward(ph, held[5], X);
        const Vec2<double> d = fwd ? forward(c.p, c.slip, Vec2<double>(starts.col(i)))
                                   : backward(c.p, c.slip, Vec2<double>(starts.col(i)));
        for (int r = 0; r < 2; ++r) {
          worst_value = std::max({worst_value, std::abs(a(r).a - b(r).a), std::abs(b(r).a - d(r))});
          for (int k = 0; k < N - 1; ++k)
            worst_derivative = std::max(worst_derivative, std::abs(a(r).v[k] - b(r).v[k]) /
                                                              std::max(1.0, std::abs(a(r).v[k])));
        }
      }
    }
  }
  INFO("worst value difference " << worst_value << ", derivative " << worst_derivative);
  CHECK(worst_value < 1e-12);
  CHECK(worst_derivative < 1e-12);
}

TEST_CASE("kinematics: zero slip moves nothing, bad increments are rejected",
          "[trishear][kinematics]") {
  const auto p = params(30, 60, 1.5);
  const Vec2<double> X0(3, 0.2);
  CHECK(forward(p, 0.0, X0) == X0);
  CHECK(backward(p, 0.0, X0) == X0);
  CHECK_THROWS_WITH(forward(p, 1.0, X0, Integration{0}), Catch::Contains("increments = 0"));
  Eigen::Matrix2Xd many(2, 1);
  many.col(0) = X0;
  CHECK_THROWS_WITH(forward(params(30, 0, 1.5), 1.0, many), Catch::Contains("apex_angle"));
  CHECK_THROWS_WITH(forward(p, std::numeric_limits<double>::quiet_NaN(), many),
                    Catch::Contains("slip = nan"));
}

TEST_CASE("kinematics: batch forward equals the single-point template", "[trishear][kinematics]") {
  const auto p = params(40, 70, 1.3, 1.4, -2, 1);
  const auto beds = flat_beds({0, 3, 6}, -20, 20, 0.7);
  const Eigen::Matrix2Xd X = forward(p, 9.0, beds.xy);
  for (Eigen::Index i = 0; i < X.cols(); ++i)
    CHECK(Vec2<double>(X.col(i)) == forward(p, 9.0, Vec2<double>(beds.xy.col(i))));
}
