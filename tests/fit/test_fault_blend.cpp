// The fault blend (fault_blended_misfit): the misfit is continuous where the fault sweeps a point,
// unchanged away from the fault and on a point's better side, and the pair residual's automatic
// derivatives agree with numerical differentiation where the blend mixes both sides. REQUIRE
// only: the Ceres headers bring glog's CHECK in place of Catch's.
#include <catch2/catch.hpp>

#include <ceres/gradient_checker.h>

#include <cmath>

#include <fit/residuals.hpp>

#include "synthetic.hpp"

using namespace tridem::fit;
using namespace tridem::fit::test;

TEST_CASE("the fault blend makes the misfit continuous where the fault sweeps a point",
          "[fit][blend]") {
  // A point just above the fault plane behind the tip rides with the hanging wall; just below,
  // it stays. Moving the tip down sweeps the fault across a point at y0 = 0.3 (tip frame) and
  // the plain misfit jumps by about the slip; the blended one does not.
  Truth t;
  t.ps = 1.5;
  t.apex_deg = 60;
  t.slip = 10;
  t.fault_deg = 45;
  const tridem::trishear::Params<double> p0 = t.params();
  const double c = std::cos(p0.fault_angle), s = std::sin(p0.fault_angle);
  // 20 units behind the tip along the fault, 0.3 toward the hanging wall.
  const Eigen::Vector2d x0(-20 * c - 0.3 * s, -20 * s + 0.3 * c);
  const Eigen::Vector2d observed = x0 + Eigen::Vector2d(0.5, -0.2);  // a footwall-like observation
  auto misfits = [&](double tip_y, double blend) {
    tridem::trishear::Params<double> p = p0;
    p.tip_y = tip_y;
    const Eigen::Vector2d x =
        tridem::trishear::forward(p, t.slip, x0, tridem::trishear::Integration{24});
    return fault_blended_misfit(p, t.slip, x, observed, blend).squaredNorm();
  };
  // The fault passes through the point where the tip's normal offset is 0.3: tip_y = 0.3 / cos(45).
  const double crossing = 0.3 / c;
  const double below = crossing - 1e-6, above = crossing + 1e-6;
  INFO("plain " << misfits(below, 0) << " -> " << misfits(above, 0) << ", blended "
                << misfits(below, 0.01) << " -> " << misfits(above, 0.01));
  REQUIRE(std::abs(misfits(below, 0) - misfits(above, 0)) > 50);  // a jump of ~slip^2 / 2
  REQUIRE(std::abs(misfits(below, 0.01) - misfits(above, 0.01)) < 1e-3);
  // Outside the blend's width (1 % of the slip = 0.1) nothing changes; on the better side
  // nothing changes either.
  REQUIRE(misfits(crossing - 0.2, 0.01) == misfits(crossing - 0.2, 0));
  REQUIRE(misfits(crossing + 0.2, 0.01) == misfits(crossing + 0.2, 0));
  REQUIRE(misfits(crossing + 0.02, 0.01) ==
          misfits(crossing + 0.02, 0));  // in the footwall: its better side
  REQUIRE(misfits(crossing - 0.02, 0.01) <
          misfits(crossing - 0.02, 0));  // in the hanging wall: credited
}

TEST_CASE("GradientChecker: the pair residual inside the fault blend", "[fit][gradient][blend]") {
  // At a point 0.05 above the fault behind the tip whose observation
  // lies on the footwall side, so the blend mixes both sides.
  Truth t;
  t.ps = 1.5;
  t.apex_deg = 60;
  t.slip = 10;
  t.fault_deg = 45;
  ParameterSet set = default_set(t);
  const Scaling sc(set);
  const Vector u = sc.to_scaled(t.vector());
  const tridem::trishear::Params<double> p = t.params();
  const double c = std::cos(p.fault_angle), s = std::sin(p.fault_angle);
  const Eigen::Vector2d x0(-20 * c - 0.05 * s, -20 * s + 0.05 * c);
  const Eigen::Vector2d observed = x0 + Eigen::Vector2d(0.5, -0.2);
  const tridem::trishear::Integration in{16};
  const Eigen::Vector2d x = tridem::trishear::forward(p, t.slip, x0, in);
  REQUIRE((fault_blended_misfit(p, t.slip, x, observed, 0.01) - (x - observed)).norm() > 1.0);
  std::unique_ptr<ceres::CostFunction> cost(PairResidual::Create(x0, observed, sc, in, 1.0, 0.01));
  ceres::NumericDiffOptions nd;
  nd.ridders_relative_initial_step_size = 1e-5;
  const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
  ceres::GradientChecker checker(cost.get(), no_manifolds, nd);
  std::vector<const double*> blocks = {u.data()};
  REQUIRE(checker.Probe(blocks.data(), 1e-5, nullptr));
}
