// Paper eq. 1: bonded F = K (r - R) both ways until r - R > eps_b R; afterwards repulsion only.
#include <catch2/catch.hpp>
#include <cmath>

#include "dem/force_law.hpp"
#include "dem/simulation.hpp"
#include "fixtures.hpp"

using namespace tridem::dem;
using namespace tridem::dem::testing;

TEST_CASE("pair force law: intact bond attracts and repels, broken bond only repels",
          "[dem][force]") {
  const double K = 20, R = 1.5;
  CHECK(pair_force(1.6, R, K, true) == Approx(K * 0.1));
  CHECK(pair_force(1.4, R, K, true) == Approx(-K * 0.1));
  CHECK(pair_force(1.6, R, K, false) == 0.0);
  CHECK(pair_force(1.4, R, K, false) == Approx(-K * 0.1));
  // break threshold, both sides (eps_b = 0.05 -> r - R > 0.075)
  CHECK_FALSE(bond_breaks(R + 0.0749, R, 0.05));
  CHECK(bond_breaks(R + 0.0751, R, 0.05));
  CHECK_FALSE(bond_breaks(R - 0.5, R, 0.05));  // tension only
}

namespace {
// Two bonded discs pulled apart at constant relative speed (integrated by the engine, no damping).
struct PullResult {
  long break_step = -1;
  double max_error_before = 0;
  double max_attraction_after = 0;
};

PullResult pull_apart(double eps_b) {
  Params p = bare_params();
  p.breaking_strain = eps_b;
  const double R = 0.7 + 0.9;  // touching: settled distance = r1 + r2
  Simulation sim(p, two_discs(0.7, 0.9, R), kBare);
  REQUIRE(sim.bond_count() == 1);
  REQUIRE(sim.bonds().rest_length[0] == Approx(R));
  Eigen::Matrix2Xd v(2, 2);
  v << -0.5, 0.5, 0, 0;  // enough to stretch past 10 % (max extension ~ v_rel sqrt(mu/K))
  sim.set_velocities(v);
  PullResult out;
  for (int k = 0; k < 4000 && out.break_step < 0; ++k) {
    sim.advance(1);
    const Eigen::Matrix2Xd x = sim.positions();
    const double r = (x.col(1) - x.col(0)).norm();
    const Bonds b = sim.bonds();
    const Eigen::Matrix2Xd f = sim.forces();
    if (b.break_step[0] < 0) {
      // intact: force on disc 0 points to disc 1 with magnitude K (r - R)
      CHECK_FALSE(bond_breaks(r, R, eps_b));
      const double along = f.col(0).dot((x.col(1) - x.col(0)) / r);
      out.max_error_before =
          std::max(out.max_error_before, std::abs(along - p.spring_constant * (r - R)));
    } else {
      out.break_step = b.break_step[0];
      CHECK(b.break_step[0] == sim.step());  // broke in the first step past the threshold
      CHECK(bond_breaks(r, R, eps_b));
      CHECK(f.col(0).norm() == 0.0);
    }
  }
  return out;
}
}  // namespace

TEST_CASE("two discs: bond force K(r-R) until r - R > eps_b R, then it breaks", "[dem][force]") {
  for (double eps : {0.01, 0.05, 0.10}) {
    const PullResult res = pull_apart(eps);
    INFO("eps_b = " << eps);
    CHECK(res.break_step > 0);
    CHECK(res.max_error_before < 1e-12);
  }
  // Stronger bonds survive longer.
  CHECK(pull_apart(0.01).break_step < pull_apart(0.05).break_step);
}

TEST_CASE("broken bond: no attraction, repulsion K(r-R) while r < R, no healing", "[dem][force]") {
  Params p = bare_params();
  p.breaking_strain = 0.01;
  const double R = 1.6;
  Simulation sim(p, two_discs(0.7, 0.9, R), kBare);
  Eigen::Matrix2Xd v(2, 2);
  v << -0.1, 0.1, 0, 0;
  sim.set_velocities(v);
  while (sim.broken_bond_count() == 0) sim.advance(1);
  const long broke_at = sim.bonds().break_step[0];
  // Send them back towards each other hard: they must bounce off, never stick.
  v << 0.2, -0.2, 0, 0;
  sim.set_velocities(v);
  double min_r = 1e9, max_attraction = 0;
  bool repelled = false;
  for (int k = 0; k < 3000; ++k) {
    sim.advance(1);
    const Eigen::Matrix2Xd x = sim.positions(), f = sim.forces();
    const double r = (x.col(1) - x.col(0)).norm();
    const double along = f.col(0).dot((x.col(1) - x.col(0)) / r);  // > 0 attracts
    min_r = std::min(min_r, r);
    if (r >= R)
      max_attraction = std::max(max_attraction, std::abs(along));
    else {
      CHECK(along == Approx(p.spring_constant * (r - R)).margin(1e-12));
      repelled = true;
    }
  }
  CHECK(repelled);
  CHECK(min_r < R);
  CHECK(max_attraction == 0.0);
  CHECK(sim.bonds().break_step[0] == broke_at);  // irreversible: the bond never heals
  const Eigen::Matrix2Xd x = sim.positions();
  CHECK((x.col(1) - x.col(0)).norm() > R);  // they separated again
}

TEST_CASE("equilibrium option radii: R_ij = r_i + r_j", "[dem][force]") {
  Params p = bare_params();
  p.equilibrium = Equilibrium::radii;
  Simulation sim(p, two_discs(0.5, 1.0, 1.53), kBare);  // 2 % gap, bonded (bond_gap 5 %)
  REQUIRE(sim.bond_count() == 1);
  CHECK(sim.bonds().rest_length[0] == 1.5);
  CHECK(sim.forces().col(0).x() == Approx(20 * 0.03));  // pulled together
  Simulation far(p, two_discs(0.5, 1.0, 1.6), kBare);   // 6.7 % gap: not bonded
  CHECK(far.bond_count() == 0);
}
