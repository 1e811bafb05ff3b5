// dem::refined (docs/dem.md "Resolution"): the scaling laws of a refined model, and what they
// hold: the gravity number, the loading velocity, the fraction of the critical step.
#include <catch2/catch.hpp>
#include <stdexcept>

#include "dem/assembly.hpp"
#include "dem/resolution.hpp"
#include "dem/simulation.hpp"

using namespace tridem::dem;

TEST_CASE("refined at k = 1 is the model itself") {
  const Params p;
  const Params q = refined(p, 1.0);
  CHECK(trajectory_values(q) == trajectory_values(p));
  CHECK(q.steps == p.steps);
  CHECK(q.frame_steps == p.frame_steps);
}

TEST_CASE("refined scales the numerical parameters and holds the material") {
  const Params p;
  const double k = 2.0;
  const Params q = refined(p, k);
  CHECK(q.resolution == k);
  CHECK(q.particles == 4 * p.particles);
  CHECK(q.max_radius() == Approx(0.5));
  CHECK(q.mean_disc_area() == Approx(p.mean_disc_area() / 4));
  // held: the material and the geometry
  CHECK(q.spring_constant == p.spring_constant);
  CHECK(q.breaking_strain == p.breaking_strain);
  CHECK(q.density == p.density);
  CHECK(q.gravity == p.gravity);
  CHECK(q.cover_thickness == p.cover_thickness);
  CHECK(q.weld_distance == p.weld_distance);
  // the loading velocity, the total slip, the damping rate nu / m and dt / dt_critical
  CHECK(q.slip_per_step / q.dt == Approx(p.slip_per_step / p.dt));
  CHECK(q.steps * q.slip_per_step == Approx(p.steps * p.slip_per_step));
  CHECK(q.viscosity / q.min_mass() == Approx(p.viscosity / p.min_mass()));
  CHECK(q.settle_viscosity / q.min_mass() == Approx(p.settle_viscosity / p.min_mass()));
  CHECK(q.dt / q.critical_dt(7) == Approx(p.dt / p.critical_dt(7)));
  CHECK(q.frame_steps.back() == 2 * p.frame_steps.back());
  CHECK(q.displacement_windows.front().first == 2 * p.displacement_windows.front().first);
  CHECK_NOTHROW(q.validate());
}

TEST_CASE("refined refuses a bad k, a refined model and unit mass") {
  Params p;
  CHECK_THROWS_AS(refined(p, 0.5), std::invalid_argument);
  CHECK_THROWS_AS(refined(p, 9.0), std::invalid_argument);
  CHECK_THROWS_AS(refined(refined(p, 2.0), 2.0), std::invalid_argument);
  p.unit_mass = true;
  CHECK_THROWS_AS(refined(p, 2.0), std::invalid_argument);
}

// The gravity number G = (M g / W) / (K eps_b) of a deposited cover is held within the packing
// scatter (5 %): the refined cover has the same weight per width.
TEST_CASE("a refined deposit has the radii / k and the same gravity number") {
  Params p;
  p.particles = 300;
  p.cover_thickness = 10;
  p.steps = 10;
  p.frame_steps = {10};
  p.displacement_windows = {};
  const Params q = refined(p, 2.0);
  const Assembly a = build_assembly(p), b = build_assembly(q);
  CHECK(b.radius.maxCoeff() == Approx(0.5));
  CHECK(b.radius.minCoeff() == Approx(0.25));
  CHECK(b.radius.size() == 1200);
  const Simulation sa(p, a), sb(q, b);
  CHECK(sb.gravity_number() == Approx(sa.gravity_number()).epsilon(0.05));
}
