// The automatic derivatives of every residual functor agree with numerical differentiation
// (ceres::GradientChecker), at points inside the trishear zone where the model is nonlinear.
#include <catch2/catch.hpp>

#include <ceres/gradient_checker.h>

#include <fit/residuals.hpp>

#include "synthetic.hpp"

using namespace tridem::fit;
using namespace tridem::fit::test;

namespace {

// A free set with every parameter free (so every derivative is exercised).
ParameterSet all_free() {
  Truth t;
  t.s = 1.5;
  ParameterSet set = default_set(t);
  set.spec[kFaultAngle] = {deg(45), deg(30), deg(60), true};
  set.spec[kConcentration] = {1.5, 0.5, 3.0, true};
  return set;
}

void check_gradient(const ceres::CostFunction* cost, std::vector<double*> blocks) {
  ceres::NumericDiffOptions nd;
  // GradientChecker differentiates with Ridders extrapolation; start it from a small step so
  // that it stays inside one smooth piece of the discrete scheme (zone entry/exit are kinks).
  nd.ridders_relative_initial_step_size = 1e-5;
  const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
  ceres::GradientChecker checker(cost, no_manifolds, nd);
  // No ProbeResults here: it holds dynamic Eigen matrices, whose aligned allocation differs
  // between this -march=native code and Debian's generic Ceres build, so only the library may
  // create and free them. Probe returns false if any Jacobian entry differs by more than 1e-5
  // relative.
  REQUIRE(checker.Probe(blocks.data(), 1e-5, nullptr));
}

}  // namespace

TEST_CASE("GradientChecker: pair, trace and velocity residuals", "[fit][gradient]") {
  const ParameterSet set = all_free();
  const Scaling sc(set);
  Truth truth;
  truth.s = 1.5;
  Vector u = sc.to_scaled(truth.vector());
  u[kApex] += 0.01;  // off the truth so residuals are non-zero
  u[kPs] -= 0.02;
  const tridem::trishear::Integration in{16};
  const auto p = truth.params();
  // A point that spends part of the slip inside the zone: above the tip, ahead of it.
  const Eigen::Vector2d x0(6.0, 8.0);
  const Eigen::Vector2d x =
      tridem::trishear::forward(p, truth.slip, x0, tridem::trishear::Integration{400});
  REQUIRE((x - x0).norm() > 0.5);

  SECTION("pairs") {
    std::unique_ptr<ceres::CostFunction> c(
        PairResidual::Create(x0, x + Eigen::Vector2d(0.1, -0.2), sc, in));
    check_gradient(c.get(), {u.data()});
  }
  SECTION("trace line") {
    double line[2] = {8.0, 0.01};
    std::unique_ptr<ceres::CostFunction> c(TraceLineResidual::Create(x, 5.0, sc, in));
    check_gradient(c.get(), {u.data(), line});
  }
  SECTION("trace elevation") {
    std::unique_ptr<ceres::CostFunction> c(TraceElevationResidual::Create(x, 8.0, sc, in));
    check_gradient(c.get(), {u.data()});
  }
  SECTION("velocity") {
    // Tip frame: inside the zone ahead of the current tip.
    const Eigen::Vector2d pos(3.0, 2.5);
    std::unique_ptr<ceres::CostFunction> c(
        VelocityResidual::Create(pos, Eigen::Vector2d(0.2, 0.1), sc));
    check_gradient(c.get(), {u.data()});
  }
}
