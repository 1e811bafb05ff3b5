// Growth strata (dem/growth.hpp, docs/dem.md "Growth strata"): the deposition fills to the
// rising level, discs and bonds are tagged with their steps and beds, the run is bitwise the
// same on 1 and 2 threads and across a checkpoint, and growth_rate = 0 changes nothing.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "dem/growth.hpp"
#include "dem/measures.hpp"
#include "dem/observers.hpp"
#include "dem/simulation.hpp"
#include "fixtures.hpp"

using namespace tridem::dem;
using tridem::dem::testing::small_assembly;
using tridem::dem::testing::small_model_params;

namespace {

// The small cover with a fast level: 4 units of sediment per unit of slip, an event every 0.25
// slip = 5000 steps (time for a 1-unit layer to fall), bonded 3000 steps later.
Params growth_params() {
  Params p = small_model_params();
  p.slip_per_step = 5e-5;
  p.growth_rate = 4.0;
  p.growth_layer = 1.0;
  p.growth_settle_steps = 3000;
  return p;
}

double median_surface(const Simulation& sim) {
  return median(surface_profile(sim).y);
}

}  // namespace

TEST_CASE(
    "growth event steps: k growth_layer / (growth_rate slip_per_step), bonding after the delay",
    "[dem][growth]") {
  const Params p = growth_params();
  CHECK(growth_event_step(p, 1) == 5000);
  CHECK(growth_event_step(p, 3) == 15000);
  CHECK(growth_bond_step(p, 2) == 13000);
  CHECK(next_growth_step(p, 0) == 5000);
  CHECK(next_growth_step(p, 5000) == 8000);  // event 1's bonding before event 2
  CHECK(next_growth_step(p, 8000) == 10000);
  CHECK(next_growth_step(p, 13000) == 15000);
  Params quick = p;
  quick.growth_settle_steps = 12000;
  CHECK(next_growth_step(quick, 15000) == 17000);  // event 1 bonds after event 3's deposition
  Params none = p;
  none.growth_rate = 0;
  CHECK(growth_event_step(none, 1) == kNever);
  CHECK(next_growth_step(none, 0) == kNever);
}

TEST_CASE("deposition fills the space below the rising level, discs, beds and bonds tagged",
          "[dem][growth]") {
  const Params p = growth_params();
  Simulation sim(p, small_assembly());
  const int n0 = sim.particle_count();
  const std::size_t bonds0 = sim.bond_count();
  const double level0 = median_surface(sim);
  sim.advance(40000);  // 8 events, the first 7 bonded
  const std::vector<GrowthBed> beds = sim.growth_beds();
  REQUIRE(beds.size() == 8);
  const int n = sim.particle_count();
  REQUIRE(n > n0);
  const std::vector<long> deposited = sim.deposited_steps();
  const std::vector<int> bed = sim.beds();
  const Eigen::VectorXd r = sim.radii();
  int counted = 0;
  double area = 0;
  for (std::size_t k = 0; k < beds.size(); ++k) {
    CHECK(beds[k].bed == p.beds + static_cast<int>(k));
    CHECK(beds[k].step == growth_event_step(p, static_cast<long>(k) + 1));
    CHECK(beds[k].slip == Approx(beds[k].step * p.slip_per_step));
    CHECK(beds[k].discs % 4 == 0);  // the four radii in equal numbers
    counted += beds[k].discs;
  }
  CHECK(counted == n - n0);
  for (int i = 0; i < n; ++i) {
    if (i < n0) {
      CHECK(deposited[i] == -1);
      CHECK(bed[i] < p.beds);
      continue;
    }
    REQUIRE(deposited[i] > 0);
    const auto event = std::find_if(beds.begin(), beds.end(),
                                    [&](const GrowthBed& b) { return b.step == deposited[i]; });
    REQUIRE(event != beds.end());
    CHECK(bed[i] == event->bed);
    area += std::numbers::pi * r[i] * r[i];
  }
  // Area balance: the deposited disc area is the packing fraction times the level's rise over
  // the width between the walls, less the hanging wall's uplift (slip sin dip over about half the
  // width, 9 % of the rise here) and the top's roughness (the surface counts from the highest disc
  // top of each column): within 20 %.
  const double rise = beds.back().level - level0;
  CHECK(rise ==
        Approx(8 * p.growth_layer).margin(0.1));  // L0: the median envelope, less its wall bins
  const double expected = p.packing_fraction_estimate * rise * sim.geometry().width;
  CHECK(area == Approx(expected).epsilon(0.20));
  // Bonds: the initial ones formed at -1; every new one joins a growth disc, formed at its
  // bed's deposition + the delay.
  const Bonds b = sim.bonds();
  const std::vector<long> formed = sim.bond_formed_steps(), now_deposited = sim.deposited_steps();
  REQUIRE(formed.size() == b.i.size());
  REQUIRE(b.i.size() > bonds0);
  for (std::size_t k = 0; k < b.i.size(); ++k) {
    if (k < bonds0) {
      CHECK(formed[k] == -1);
      continue;
    }
    const long newer = std::max(now_deposited[b.i[k]], now_deposited[b.j[k]]);
    REQUIRE(newer > 0);
    CHECK(formed[k] == newer + p.growth_settle_steps);
    CHECK(b.i[k] < b.j[k]);
  }
}

TEST_CASE("growth runs are bitwise the same on 1 and 2 threads and across a checkpoint",
          "[dem][growth]") {
  const Params p = growth_params();
  Simulation straight(p, small_assembly());
  straight.advance(16500);
  Simulation resumed(p, small_assembly());
  resumed.set_threads(2);
  resumed.advance(7000);  // after event 1's deposition, before its bonding
  std::stringstream ck;
  resumed.save_checkpoint(ck);
  Simulation loaded = Simulation::load_checkpoint(ck, p);
  loaded.set_threads(2);
  loaded.advance(3700);
  loaded.advance(5800);
  REQUIRE(loaded.particle_count() == straight.particle_count());
  CHECK(loaded.step() == straight.step());
  CHECK(loaded.bond_count() == straight.bond_count());
  CHECK(loaded.deposited_steps() == straight.deposited_steps());
  CHECK(loaded.bond_formed_steps() == straight.bond_formed_steps());
  CHECK((loaded.positions().array() == straight.positions().array()).all());
  CHECK((loaded.velocities().array() == straight.velocities().array()).all());
  // a checkpoint of a growth run is refused without growth
  std::stringstream again;
  loaded.save_checkpoint(again);
  CHECK_THROWS_WITH(Simulation::load_checkpoint(again, small_model_params()),
                    Catch::Contains("other parameters"));
}

TEST_CASE(
    "growth_rate = 0: no growth field in the fingerprint, the trajectory of a run without growth",
    "[dem][growth]") {
  Params p = small_model_params();
  Params other = p;
  other.growth_layer = 7.0;
  other.growth_settle_steps = 1;
  CHECK(trajectory_values(p) == trajectory_values(other));
  // the four growth rows: growth_rate, growth_layer, growth_settle_steps, growth_breaking_strain
  Params growing = p;
  growing.growth_rate = 0.5;
  CHECK(trajectory_values(growing).size() == trajectory_values(p).size() + 4);
  Simulation a(p, small_assembly()), b(other, small_assembly());
  a.advance(1500);
  b.advance(1500);
  CHECK(a.particle_count() == b.particle_count());
  CHECK((a.positions().array() == b.positions().array()).all());
  CHECK(a.growth_beds().empty());
  CHECK(a.deposited_steps() == std::vector<long>(static_cast<std::size_t>(a.particle_count()), -1));
  std::stringstream ck;
  a.save_checkpoint(ck);
  CHECK_NOTHROW(
      Simulation::load_checkpoint(ck, other));  // the same trajectory, so the same checkpoint
}

TEST_CASE("growth parameters: rules", "[dem][growth]") {
  Params p = small_model_params();
  p.growth_rate = -1;
  CHECK_THROWS_WITH(p.validate(), "growth_rate = -1: must be >= 0");
  p.growth_rate = 0.5;
  p.growth_layer = 0;
  CHECK_THROWS_WITH(p.validate(), "growth_layer = 0: must be > 0");
  p.growth_layer = 2;
  p.growth_settle_steps = -1;
  CHECK_THROWS_WITH(p.validate(), "growth_settle_steps = -1: must be >= 0");
}

TEST_CASE(
    "growth bonds take growth_breaking_strain, the run switches to per-pair strengths bitwise "
    "across a checkpoint",
    "[dem][growth]") {
  Params p = growth_params();
  p.growth_breaking_strain = 4 * p.breaking_strain;
  Simulation straight(p, small_assembly());
  straight.advance(13500);  // events 1 and 2 deposited, event 1 bonded at 8000
  const Bonds bonds = straight.bonds();
  const std::vector<long> formed = straight.bond_formed_steps();
  REQUIRE(formed.size() == bonds.i.size());
  int growth_bonds = 0;
  for (std::size_t b = 0; b < formed.size(); ++b) {
    CHECK(bonds.breaking_strain[b] ==
          (formed[b] >= 0 ? p.growth_breaking_strain : p.breaking_strain));
    CHECK(bonds.spring_constant[b] == p.spring_constant);
    growth_bonds += formed[b] >= 0;
  }
  CHECK(growth_bonds > 0);
  Simulation resumed(p, small_assembly());
  resumed.advance(7000);  // before the first growth bonding: still the homogeneous loop
  std::stringstream ck;
  resumed.save_checkpoint(ck);
  Simulation loaded = Simulation::load_checkpoint(ck, p);
  loaded.advance(6500);
  REQUIRE(loaded.particle_count() == straight.particle_count());
  CHECK((loaded.positions().array() == straight.positions().array()).all());
  std::stringstream after;  // a checkpoint after the switch holds the per-pair strengths
  loaded.save_checkpoint(after);
  Simulation again = Simulation::load_checkpoint(after, p);
  again.advance(2000);
  straight.advance(2000);
  CHECK((again.positions().array() == straight.positions().array()).all());
  CHECK(again.bonds().breaking_strain == straight.bonds().breaking_strain);
  // 0 (the default) is the cover's strain: the same run as without the key
  Params same = growth_params();
  same.growth_breaking_strain = 0;
  CHECK(growth_bond_strain(same) == same.breaking_strain);
}
