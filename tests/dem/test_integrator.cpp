// Velocity Verlet (paper eq. 4) with damping -nu v and gravity (eq. 3).
#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>

#include "dem/simulation.hpp"
#include "fixtures.hpp"

using namespace tridem::dem;
using namespace tridem::dem::testing;

namespace {
Assembly one_disc(double r, double y) {
  Assembly a;
  a.position.resize(2, 1);
  a.position << 50.0, y;
  a.radius.resize(1);
  a.radius << r;
  a.width = 100;
  a.thickness = 100;
  return a;
}
}  // namespace

TEST_CASE("free fall: y = y0 - g t^2 / 2 (exact for velocity Verlet)", "[dem][integrator]") {
  Params p = bare_params();
  p.gravity = 0.3;
  Simulation sim(p, one_disc(0.9, 80.0), kBare);
  sim.advance(400);
  const double t = sim.time();
  CHECK(t == Approx(400 * p.dt));
  CHECK(sim.positions()(1, 0) == Approx(80.0 - 0.5 * p.gravity * t * t).epsilon(1e-12));
  CHECK(sim.velocities()(1, 0) == Approx(-p.gravity * t).epsilon(1e-12));
  CHECK(sim.positions()(0, 0) == 50.0);
}

TEST_CASE("terminal velocity m g / nu under damping, transient v_t (1 - exp(-nu t / m))",
          "[dem][integrator]") {
  Params p = bare_params();
  p.gravity = 0.2;
  p.viscosity = 3.0;
  for (double r : {0.5, 1.0}) {
    Simulation sim(p, one_disc(r, 1e4), kBare);
    const double m = sim.masses()[0], vt = m * p.gravity / p.viscosity;
    sim.advance(20);  // t = 1: transient, O(dt^2) accurate
    const double t = sim.time();
    CHECK(-sim.velocities()(1, 0) ==
          Approx(vt * (1 - std::exp(-p.viscosity * t / m))).epsilon(2e-3));
    sim.advance(4000);  // t = 201 >> m / nu
    CHECK(-sim.velocities()(1, 0) == Approx(vt).epsilon(1e-10));
  }
  Params unit = p;
  unit.unit_mass = true;
  Simulation sim(unit, one_disc(0.5, 1e4), kBare);
  CHECK(sim.masses()[0] == 1.0);
  sim.advance(4000);
  CHECK(-sim.velocities()(1, 0) == Approx(p.gravity / p.viscosity).epsilon(1e-10));
}

TEST_CASE(
    "terminal velocity m g / nu of each disc of 40 different masses (the step's class tables "
    "beyond 16 entries)",
    "[dem][integrator]") {
  // The step reads 1/m and the damping factors through mass classes (integrator.cpp,
  // index_mass_classes): up to 16 classes by a register permute, beyond by a gather. 9 radii
  // take the first, 40 the second; every disc must reach its own m g / nu.
  Params p = bare_params();
  p.gravity = 0.2;
  p.viscosity = 3.0;
  for (int kinds : {9, 40}) {
    Assembly a;
    const int n = 2 * kinds + 3;  // not a multiple of the 8 lanes of a block
    a.position.resize(2, n);
    a.radius.resize(n);
    for (int i = 0; i < n; ++i) {
      a.position.col(i) = Eigen::Vector2d(5.0 + 3.0 * i, 1e4);
      a.radius[i] = 0.5 + 0.5 * (i % kinds) / (kinds - 1);
    }
    a.width = 5.0 + 3.0 * n;
    a.thickness = 1e4;
    Simulation sim(p, a, kBare);
    sim.advance(4000);  // t = 200 >> m / nu
    const Eigen::VectorXd m = sim.masses();
    for (int i = 0; i < n; ++i)
      CHECK(-sim.velocities()(1, i) == Approx(m[i] * p.gravity / p.viscosity).epsilon(1e-10));
  }
}

TEST_CASE("equal and opposite forces: momentum conserved without walls and gravity",
          "[dem][integrator]") {
  Params p = bare_params();
  Simulation sim(p, small_assembly(), kBare);
  REQUIRE(sim.bond_count() > 300);
  const int n = sim.particle_count();
  // Large velocities: bonds break and discs collide, and the momentum still stays put.
  sim.set_velocities(random_velocities(n, 0.3, 11));
  auto momentum = [&] { return Eigen::Vector2d(sim.velocities() * sim.masses()); };
  const Eigen::Vector2d p0 = momentum();
  double scale = (sim.velocities().cwiseAbs() * sim.masses()).sum();
  sim.advance(2000);
  CHECK(sim.broken_bond_count() > 0);
  CHECK((momentum() - p0).norm() < 1e-11 * scale);
  // Forces sum to zero (pairwise exactly opposite).
  const Eigen::Matrix2Xd f = sim.forces();
  CHECK(f.rowwise().sum().norm() < 1e-11 * f.cwiseAbs().sum());
}

namespace {
double max_energy_error(double dt, double t_end) {
  Params p = bare_params();
  p.dt = dt;
  p.breaking_strain = 10.0;  // no breaking: keep the potential smooth
  return relative_energy_drift(p, t_end);
}
}  // namespace

TEST_CASE("energy conserved without damping, the error shrinks as dt^2", "[dem][integrator]") {
  const double coarse = max_energy_error(0.04, 40.0), fine = max_energy_error(0.02, 40.0);
  INFO("relative energy error: dt 0.04 -> " << coarse << ", dt 0.02 -> " << fine);
  CHECK(coarse < 1e-2);
  CHECK(coarse / fine == Approx(4.0).epsilon(0.25));
}

TEST_CASE("dt stability check refuses an unstable step with a clear message", "[dem][integrator]") {
  Params p = bare_params();
  p.dt = 0.2;  // omega_max dt > 2 for the lightest disc
  try {
    p.validate();
    FAIL("validate accepted dt = 0.2");
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    CHECK(msg.rfind("dt = 0.2: unstable", 0) == 0);
  }
  // Per assembly (actual coordination), the Simulation checks again; a tight safety factor fails.
  Params q = bare_params();
  q.dt = 0.07;
  q.dt_safety = 0.3;
  CHECK_THROWS_AS(Simulation(q, small_assembly(), kBare), std::invalid_argument);
}
