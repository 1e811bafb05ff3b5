// Layered cover (Params::layers, docs/dem.md "Layered cover"): layer assignment by initial height,
// per-bond breaking strain and per-pair spring constant, the homogeneous path kept, energy,
// checkpoints, the stability check on the stiffest K.
#include <catch2/catch.hpp>

#include <sstream>
#include <stdexcept>

#include "dem/force_law.hpp"
#include "fixtures.hpp"

using namespace tridem::dem;
using namespace tridem::dem::testing;

namespace {

// Two discs at (50, y1) and (50 + dx, y2): r = 0.7 and 0.9.
Assembly two_discs_at(double dx, double y1, double y2) {
  Assembly a = two_discs(0.7, 0.9, dx);
  a.position(1, 0) = y1;
  a.position(1, 1) = y2;
  return a;
}

// Pulls a bonded pair apart at a constant relative speed until it breaks; returns the extension
// (r - R) / R at the break step and at the step before.
struct Break {
  long step = -1;
  double strain_at = 0, strain_before = 0;
};
Break pull_until_break(const Params& p, const Assembly& a) {
  Simulation sim(p, a, kBare);
  REQUIRE(sim.bond_count() == 1);
  const double R = sim.bonds().rest_length[0];
  Eigen::Matrix2Xd v(2, 2);
  v << -0.4, 0.4, 0, 0;  // fast enough to stretch past eps_b R before the bond pulls them back
  sim.set_velocities(v);
  Break b;
  double before = 0;
  for (int k = 0; k < 100000 && sim.broken_bond_count() == 0; ++k) {
    const Eigen::Matrix2Xd x = sim.positions();
    before = ((x.col(1) - x.col(0)).norm() - R) / R;
    sim.advance(1);
  }
  const Eigen::Matrix2Xd x = sim.positions();
  b.step = sim.bonds().break_step[0];
  b.strain_at = ((x.col(1) - x.col(0)).norm() - R) / R;
  b.strain_before = before;
  return b;
}

Params layered_small_params() {
  Params p = small_model_params();
  p.layers = {{4.0, 0.10, 20.0}, {4.0, 0.01, 20.0}, {4.0, 0.05, 30.0}};
  return p;
}

}  // namespace

TEST_CASE(
    "layers: a disc belongs to the layer holding its initial centre height, the top one up to the "
    "cover top",
    "[dem][layers]") {
  const Params p = layered_small_params();
  const Simulation sim(p, small_assembly());
  const std::vector<int> layer = sim.layers();
  const Eigen::Matrix2Xd x0 = sim.initial_positions();
  int above_top_base = 0;
  for (int i = 0; i < sim.particle_count(); ++i) {
    const double y = x0(1, i);
    const int expected = y < 4.0 ? 0 : y < 8.0 ? 1 : 2;
    INFO("disc " << i << " at y = " << y);
    CHECK(layer[i] == expected);
    above_top_base += y >= 8.0;
  }
  CHECK(above_top_base > 0);
  CHECK(sim.cover_top() > 8.0);
}

TEST_CASE(
    "layers: bonds inside a layer take its eps_b, across a boundary the weaker one's, or the "
    "interface strain",
    "[dem][layers]") {
  for (double interface : {0.0, 0.003}) {
    Params p = layered_small_params();
    p.interface_breaking_strain = interface;
    const Simulation sim(p, small_assembly());
    const std::vector<int> layer = sim.layers();
    const Bonds b = sim.bonds();
    int across = 0;
    for (std::size_t k = 0; k < b.i.size(); ++k) {
      const int li = layer[b.i[k]], lj = layer[b.j[k]];
      const double Ki = p.layers[li].spring_constant, Kj = p.layers[lj].spring_constant;
      CHECK(b.spring_constant[k] == (Ki == Kj ? Ki : 2 * Ki * Kj / (Ki + Kj)));
      if (li == lj) {
        CHECK(b.breaking_strain[k] == p.layers[li].breaking_strain);
      } else {
        ++across;
        const double weaker = std::min(p.layers[li].breaking_strain, p.layers[lj].breaking_strain);
        CHECK(b.breaking_strain[k] == (interface > 0 ? interface : weaker));
      }
    }
    CHECK(across > 10);
  }
}

TEST_CASE("layers: a bonded pair breaks at its layer's eps_b R, the first step r - R > eps_b R",
          "[dem][layers]") {
  Params p = bare_params();
  // The pair sits at y = 50: in the lower layer (0 .. 60) or in the upper one (from 30).
  for (const auto& [layers, expected] :
       {std::pair{std::vector<Layer>{{60, 0.02, 20}, {10, 0.07, 20}}, 0.02},
        std::pair{std::vector<Layer>{{30, 0.02, 20}, {10, 0.07, 20}}, 0.07}}) {
    p.layers = layers;
    const Break b = pull_until_break(p, two_discs_at(1.6, 50, 50));
    INFO("expected eps_b = " << expected);
    REQUIRE(b.step > 0);
    CHECK(b.strain_at > expected);
    CHECK(b.strain_before <= expected);
  }
}

TEST_CASE("layers: a pair across a boundary acts with the series constant 2 K_a K_b / (K_a + K_b)",
          "[dem][layers]") {
  Params p = bare_params();
  p.layers = {{49.8, 0.5, 10.0},
              {10.0, 0.5, 40.0}};  // disc 0 at y 49 (K 10), disc 1 at y 50.6 (K 40)
  const double K_ab = 2 * 10.0 * 40.0 / 50.0;
  for (const bool bonded : {true, false}) {
    SetupOptions opt = kBare;
    opt.bond = bonded;
    // One above the other, touching; bonded: pulled apart (tension), contact: pushed together.
    Simulation sim(p, two_discs_at(0.0, 49.0, 50.6), opt);
    REQUIRE(sim.bond_count() == (bonded ? 1u : 0u));
    const double R = 1.6;
    Eigen::Matrix2Xd v(2, 2);
    v << 0, 0, bonded ? -0.01 : 0.01, bonded ? 0.01 : -0.01;
    sim.set_velocities(v);
    double worst = 0;
    int acting = 0;
    for (int k = 0; k < 200; ++k) {
      sim.advance(1);
      const Eigen::Matrix2Xd x = sim.positions(), f = sim.forces();
      const double r = (x.col(1) - x.col(0)).norm();
      const double along = f.col(0).dot((x.col(1) - x.col(0)) / r);  // > 0 attracts
      if (!bonded && r >= R) continue;
      ++acting;
      worst = std::max(worst, std::abs(along - K_ab * (r - R)));
    }
    INFO((bonded ? "bond" : "contact"));
    CHECK(acting > 5);
    CHECK(worst < 1e-12);
  }
}

TEST_CASE("layers: one layer of the run's K and eps_b gives the homogeneous run bit for bit",
          "[dem][layers]") {
  Params homogeneous = small_model_params();
  homogeneous.slip_per_step = 1e-3;  // 4 units of slip: bonds break
  Params layered = homogeneous;
  layered.layers = {{100.0, homogeneous.breaking_strain, homogeneous.spring_constant}};
  layered.breaking_strain = 0.5;  // unused by a layered cover's bonds
  Simulation a(homogeneous, small_assembly()), b(layered, small_assembly());
  for (int k = 0; k < 4; ++k) {
    a.advance(1000);
    b.advance(1000);
    CHECK(a.positions() == b.positions());
    CHECK(a.velocities() == b.velocities());
    CHECK(a.broken_bonds() == b.broken_bonds());
  }
  CHECK(a.broken_bond_count() > 0);
  CHECK(a.potential_energy() == b.potential_energy());
}

TEST_CASE(
    "layers: energy conserved without damping as in the homogeneous cover, the error shrinks as "
    "dt^2",
    "[dem][layers]") {
  std::vector<double> drift;  // at dt 0.04 and 0.02
  for (double dt : {0.04, 0.02}) {
    Params p = bare_params();
    p.dt = dt;
    p.layers = {
        {4.0, 10.0, 20.0}, {4.0, 10.0, 40.0}, {4.0, 10.0, 10.0}};  // K 20 / 40 / 10, no breaking
    drift.push_back(relative_energy_drift(p, 40.0));
  }
  INFO("relative energy error of the layered cover: dt 0.04 -> " << drift[0] << ", dt 0.02 -> "
                                                                 << drift[1]);
  CHECK(drift[0] < 1e-2);  // the homogeneous cover's tolerance (test_integrator.cpp)
  CHECK(drift[0] / drift[1] == Approx(4.0).epsilon(0.25));
}

TEST_CASE("layers: a checkpoint resumes a layered run bit for bit", "[dem][layers]") {
  Params p = layered_small_params();
  p.interface_breaking_strain = 0.004;
  Simulation straight(p, small_assembly());
  straight.advance(1500);
  Simulation first(p, small_assembly());
  first.advance(700);
  std::stringstream ck;
  first.save_checkpoint(ck);
  Simulation resumed = Simulation::load_checkpoint(ck, p);
  resumed.advance(800);
  CHECK(resumed.positions() == straight.positions());
  CHECK(resumed.broken_bonds() == straight.broken_bonds());
  CHECK(resumed.bonds().breaking_strain == straight.bonds().breaking_strain);
  CHECK(resumed.layers() == straight.layers());
  // Other layers, or none, are other parameters.
  std::stringstream again;
  first.save_checkpoint(again);
  Params other = p;
  other.layers[1].breaking_strain = 0.02;
  CHECK_THROWS_AS(Simulation::load_checkpoint(again, other), std::invalid_argument);
  std::stringstream third;
  first.save_checkpoint(third);
  CHECK_THROWS_AS(Simulation::load_checkpoint(third, small_model_params()), std::invalid_argument);
}

TEST_CASE("layers: the dt check and the critical step use the stiffest K", "[dem][layers]") {
  Params p = small_model_params();
  p.layers = {{6.0, 0.05, 20.0}, {6.0, 0.05, 40.0}};
  p.dt = 0.04;  // stable for K 40 on the most-bonded disc of the small model
  CHECK(p.stiffest_spring_constant() == 40.0);
  CHECK(p.critical_dt(7) == critical_dt(7, 40.0, p.min_mass()));
  const Simulation sim(p, small_assembly());
  const Eigen::VectorXd m = sim.masses();
  CHECK(sim.critical_dt() == critical_dt(sim.max_coordination() + 1, 40.0, m.minCoeff()));
  p.layers[1].spring_constant = 2000.0;
  CHECK_THROWS_WITH(p.validate(),
                    Catch::StartsWith("dt = 0.04: unstable") && Catch::Contains("K = 2000"));
}

TEST_CASE("layers: bad layers are refused naming the layer and the rule", "[dem][layers]") {
  const auto message = [](const Params& p) {
    try {
      p.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  Params p = small_model_params();
  p.layers = {{4.0, 0.1, 20.0}, {4.0, -1.0, 20.0}};
  CHECK(message(p) == "layers[1].breaking_strain = -1: must be a finite number > 0");
  p.layers = {{0.0, 0.1, 20.0}};
  CHECK(message(p) == "layers[0].thickness = 0: must be a finite number > 0");
  p.layers = {{4.0, 0.1, -20.0}};
  CHECK(message(p) == "layers[0].spring_constant = -20: must be a finite number > 0");
  p.layers.clear();
  p.interface_breaking_strain = 0.01;
  CHECK(
      message(p) ==
      "interface_breaking_strain = 0.01: needs layers (only a layered cover has layer boundaries)");
  // Layers thicker than the cover leave the top one empty: refused at set-up.
  p.interface_breaking_strain = 0;
  p.layers = {{50.0, 0.1, 20.0}, {4.0, 0.1, 20.0}};
  try {
    const Simulation sim(p, small_assembly());
    FAIL("accepted");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).rfind("layers[1] base = 50: must lie below the cover top", 0) == 0);
  }
}

TEST_CASE(
    "layers: the gravity number is the largest over layers of the weight on its base against its "
    "own K eps_b",
    "[dem][layers]") {
  Params p = layered_small_params();  // eps_b 0.10 / 0.01 / 0.05 from the base, K 20 / 20 / 30
  const Simulation sim(p, small_assembly());
  const std::vector<int> layer = sim.layers();
  const Eigen::VectorXd m = sim.masses();
  double above[3] = {0, 0, 0};
  for (int i = 0; i < sim.particle_count(); ++i)
    for (int l = 0; l <= layer[i]; ++l) above[l] += m[i];
  const double w = p.gravity / small_assembly().width;
  const double expected = std::max(
      {above[0] * w / (20 * 0.10), above[1] * w / (20 * 0.01), above[2] * w / (30 * 0.05)});
  CHECK(expected == Approx(above[1] * w / (20 * 0.01)));  // the weak middle layer decides
  CHECK(sim.gravity_number() == Approx(expected).epsilon(1e-12));
  // One layer of the run's K and eps_b: the homogeneous number.
  Params one = small_model_params();
  one.layers = {{100.0, one.breaking_strain, one.spring_constant}};
  CHECK(Simulation(one, small_assembly()).gravity_number() ==
        Approx(Simulation(small_model_params(), small_assembly()).gravity_number()).epsilon(1e-12));
}
