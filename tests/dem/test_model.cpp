// The fault model: welding, basement walls, neighbour lists, determinism, checkpoints.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>

#include "dem/assembly.hpp"
#include "dem/simulation.hpp"
#include "fixtures.hpp"

using namespace tridem::dem;
using namespace tridem::dem::testing;

namespace {
// Small fault model, loaded fast (slip 100x the paper's rate, still well below wave speed).
Params fast_fault_params(double dip) {
  Params p = small_model_params();
  p.fault_dip = radians_from_degrees(dip);
  p.slip_per_step = 2.5e-3;
  return p;
}
}  // namespace

TEST_CASE("assembly: same seed gives the same packing, another seed another", "[dem][assembly]") {
  Params p = small_model_params();
  // The floor-overlap bound below was set at the former default gravity 0.008: the relaxed
  // discs' overlap with the floor grows with the overburden (g 0.032 gives 0.066).
  p.gravity = 0.008;
  const Assembly a = build_assembly(p);
  const Assembly b = build_assembly(p);
  CHECK(a.position == b.position);
  CHECK(a.radius == b.radius);
  CHECK(a.width == b.width);
  p.seed = 8;
  const Assembly c = build_assembly(p);
  CHECK(c.position != a.position);
  // count, radii in equal numbers, no big overlaps, inside the box, ~ target thickness
  CHECK(a.radius.size() == p.particles);
  for (double r : kRadii)
    CHECK((a.radius.array() == r).count() == Approx(p.particles / 4).epsilon(0.15));
  CHECK(a.thickness == Approx(p.cover_thickness).epsilon(0.15));
  CHECK(a.position.row(0).minCoeff() > 0.0);
  CHECK(a.position.row(0).maxCoeff() < a.width);
  CHECK((a.position.row(1).transpose() - a.radius).minCoeff() > -0.05);
}

TEST_CASE("tiled assembly: exact shifted copies, seams without deep overlaps", "[dem][assembly]") {
  const Params p = small_model_params();
  const Assembly a = build_assembly(p);
  const int copies = 3;
  const Assembly t = tiled_assembly(a, copies);
  const Eigen::Index n = a.radius.size();
  REQUIRE(t.radius.size() == copies * n);
  CHECK(t.width == copies * a.width);
  CHECK(t.thickness == a.thickness);
  for (int c = 0; c < copies; ++c) {
    CHECK(t.radius.segment(c * n, n) == a.radius);
    CHECK(t.position.row(1).segment(c * n, n) == a.position.row(1).segment(0, n));
    // x + c W, to the rounding of that sum
    const double shift_error =
        (t.position.row(0).segment(c * n, n).array() - c * a.width - a.position.row(0).array())
            .abs()
            .maxCoeff();
    CHECK(shift_error <= 1e-14 * copies * a.width);
  }
  // Discs that settled against the side walls meet at a seam: their overlap there is bounded by
  // twice their overlap with a wall, which the deposition keeps below the floor's 0.05.
  double seam_overlap = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = n; j < 2 * n; ++j)
      seam_overlap = std::max(
          seam_overlap, t.radius[i] + t.radius[j] - (t.position.col(i) - t.position.col(j)).norm());
  CHECK(seam_overlap < 0.1);
  CHECK_THROWS_WITH(tiled_assembly(a, 0), "copies = 0: must be >= 1");
}

TEST_CASE("bond rest lengths: contact = max(settled distance, r_i + r_j), radii = r_i + r_j",
          "[dem][assembly]") {
  // setup.cpp bond_neighbours: the same neighbours are bonded under every rule; only R_ij differs.
  Params settled = small_model_params();
  settled.equilibrium = Equilibrium::settled;
  Params contact = settled, radii = settled;
  contact.equilibrium = Equilibrium::contact;
  radii.equilibrium = Equilibrium::radii;
  const Bonds bs = Simulation(settled, small_assembly()).bonds();
  const Bonds bc = Simulation(contact, small_assembly()).bonds();
  const Bonds br = Simulation(radii, small_assembly()).bonds();
  REQUIRE(bc.i == bs.i);
  REQUIRE(bc.j == bs.j);
  REQUIRE(br.i == bs.i);
  const Eigen::VectorXd& r = small_assembly().radius;
  int overlapped = 0;
  for (std::size_t k = 0; k < bs.i.size(); ++k) {
    const double sum = r[bs.i[k]] + r[bs.j[k]];
    CHECK(br.rest_length[k] == sum);
    CHECK(bc.rest_length[k] == std::max(bs.rest_length[k], sum));
    overlapped += bs.rest_length[k] < sum;
  }
  CHECK(overlapped > 0);  // the relaxed packing has overlapped contacts, so the rules differ
}

TEST_CASE("gravity number G = (M g / W) / (K eps_b)", "[dem][assembly]") {
  Params p = small_model_params();
  const Simulation sim(p, small_assembly());
  const Eigen::VectorXd& r = small_assembly().radius;
  const double mass = p.density * M_PI * r.squaredNorm();  // every disc, mass = density pi r^2
  const double expected =
      mass * p.gravity / small_assembly().width / (p.spring_constant * p.breaking_strain);
  CHECK(sim.gravity_number() == Approx(expected).epsilon(1e-12));
  p.gravity *= 2;
  CHECK(Simulation(p, small_assembly()).gravity_number() == Approx(2 * expected).epsilon(1e-12));
}

TEST_CASE("settled bonded assembly: mean bonds per disc of a 2D random packing",
          "[dem][assembly]") {
  Simulation sim(small_model_params(), small_assembly());
  INFO("mean bonds per disc " << sim.mean_bonds_per_particle());
  CHECK(sim.mean_bonds_per_particle() > 3.0);
  CHECK(sim.mean_bonds_per_particle() < 6.0);
  const Bonds b = sim.bonds();
  for (std::size_t k = 0; k < b.i.size(); ++k) {
    REQUIRE(b.i[k] < b.j[k]);
    REQUIRE(b.break_step[k] == -1);
  }
}

TEST_CASE("static equilibrium: bonds across a cut carry the weight above it", "[dem][assembly]") {
  // Side walls frictionless (no welding): only pair forces (and the drag -nu v on the few
  // unbonded surface discs still creeping at terminal speed) can hold the discs above y = h.
  Params p = small_model_params();
  p.slip_per_step = 0;
  Simulation sim(p, small_assembly(), SetupOptions{true, false, true});
  sim.advance(12000);
  REQUIRE(sim.kinetic_energy() < 1e-5);  // (a few unbonded surface discs may still creep)
  const Eigen::Matrix2Xd x = sim.positions();
  const Eigen::VectorXd m = sim.masses();
  const Bonds b = sim.bonds();
  for (double h : {4.0, 7.0}) {
    double weight = 0, carried = 0;
    const Eigen::Matrix2Xd v = sim.velocities();
    for (int i = 0; i < x.cols(); ++i)
      if (x(1, i) > h) weight += m[i] * p.gravity + p.viscosity * v(1, i);
    for (std::size_t k = 0; k < b.i.size(); ++k) {
      int lo = b.i[k], hi = b.j[k];
      if (x(1, lo) > x(1, hi)) std::swap(lo, hi);
      if (!(x(1, lo) <= h && x(1, hi) > h)) continue;
      const Eigen::Vector2d d = x.col(hi) - x.col(lo);
      const double r = d.norm();
      // force on the upper disc from the lower one: -F d/r with F = K (r - R) (> 0 attracts)
      carried += -p.spring_constant * (r - b.rest_length[k]) * d.y() / r;
    }
    const Eigen::VectorXd rad = sim.radii();
    for (auto [i, j] : sim.overlapping_contacts_all_pairs()) {
      if (x(1, i) > x(1, j)) std::swap(i, j);
      if (!(x(1, i) <= h && x(1, j) > h)) continue;
      const Eigen::Vector2d d = x.col(j) - x.col(i);
      const double r = d.norm();
      carried += -p.spring_constant * (r - rad[i] - rad[j]) * d.y() / r;
    }
    INFO("cut at y = " << h);
    CHECK(carried == Approx(weight).epsilon(1e-3));
  }
}

TEST_CASE("cell/Verlet list finds exactly the all-pairs contacts", "[dem][neighbours]") {
  Params p = bare_params();
  p.gravity = 0.05;
  // An unbonded, agitated granular pile: contacts come and go, lists are rebuilt many times.
  Simulation sim(p, small_assembly(), SetupOptions{false, false, true});
  sim.set_velocities(random_velocities(sim.particle_count(), 0.2, 3));
  long checked = 0;
  for (int round = 0; round < 20; ++round) {
    sim.advance(97);
    const auto brute = sim.overlapping_contacts_all_pairs();
    CHECK(sim.overlapping_contacts_verlet() == brute);
    checked += static_cast<long>(brute.size());
  }
  CHECK(checked > 100);
  CHECK(sim.neighbour_rebuilds() > 5);
}

TEST_CASE("welded discs follow their block exactly, no disc enters the basement",
          "[dem][boundaries]") {
  for (double dip : {30.0, 45.0, 60.0, 80.0}) {
    INFO("dip " << dip);
    const Params p = fast_fault_params(dip);
    Simulation sim(p, small_assembly());
    const Eigen::Matrix2Xd x0 = sim.positions();
    const std::vector<Kind> kind = sim.kinds();
    int hw = 0, fw = 0;
    for (Kind k : kind) {
      hw += k == Kind::welded_hanging_wall;
      fw += k == Kind::welded_footwall;
    }
    CHECK(hw > 10);
    CHECK(fw > 10);
    double min_height = 1e9;
    for (int chunk = 0; chunk < 4; ++chunk) {
      sim.advance(500);
      const Eigen::Matrix2Xd x = sim.positions();
      const Eigen::Vector2d slip_vec =
          sim.slip() * Eigen::Vector2d(std::cos(dip * M_PI / 180), std::sin(dip * M_PI / 180));
      const Eigen::VectorXd r = sim.radii();
      for (int i = 0; i < x.cols(); ++i) {
        if (kind[i] == Kind::welded_footwall)
          REQUIRE(x.col(i) == x0.col(i));
        else if (kind[i] == Kind::welded_hanging_wall)
          REQUIRE((x.col(i) - x0.col(i) - slip_vec).norm() < 1e-12);
        else
          min_height = std::min(min_height, sim.height_above_basement(x.col(i)) / r[i]);
      }
    }
    CHECK(sim.slip() == Approx(5.0));
    CHECK(sim.broken_bond_count() > 0);
    // every free disc centre stays above the basement surface (overlap < half a radius)
    CHECK(min_height > 0.5);
  }
}

TEST_CASE("1 and 2 threads give bitwise identical states", "[dem][determinism]") {
  Params p = fast_fault_params(60);
  Simulation one(p, small_assembly());
  Simulation two(one);
  two.set_threads(2);
  one.advance(800);
  two.advance(800);
  CHECK(one.broken_bond_count() > 0);
  CHECK(one.positions() == two.positions());
  CHECK(one.velocities() == two.velocities());
  CHECK(one.bonds().break_step == two.bonds().break_step);
}

TEST_CASE(
    "3 threads (uneven slabs, a partial last block) and advance in chunks give the 1-thread state "
    "bitwise",
    "[dem][determinism]") {
  Params p = fast_fault_params(45);
  Simulation one(p, small_assembly());
  REQUIRE(one.particle_count() % 8 != 0);
  Simulation three(one);
  three.set_threads(3);
  one.advance(900);
  for (long chunk : {1L, 2L, 97L, 300L, 500L}) three.advance(chunk);
  CHECK(one.broken_bond_count() > 0);
  CHECK(one.neighbour_rebuilds() > 2);
  CHECK(one.positions() == three.positions());
  CHECK(one.velocities() == three.velocities());
  CHECK(one.forces() == three.forces());
  CHECK(one.bonds().break_step == three.bonds().break_step);
}

TEST_CASE(
    "the list rebuilds on the steps of the exact displacement test: one step per advance against "
    "one advance",
    "[dem][determinism]") {
  // advance(1) decides every rebuild from the exact displacements since the build; a long
  // advance skips the reference positions while its bound (integrator.cpp, advance_steps) says no
  // disc can have moved skin/2. Both must rebuild on the same steps, hence give the same state.
  // Bare discs thrown about rebuild by their own displacement, the fault model mostly by the
  // hanging wall's.
  auto check = [](const Simulation& start, long steps, int min_rebuilds) {
    Simulation straight(start), stepped(start), two(start);
    two.set_threads(2);
    const long before = start.neighbour_rebuilds();
    straight.advance(steps);
    two.advance(steps);
    for (long k = 0; k < steps; ++k) stepped.advance(1);
    CHECK(straight.neighbour_rebuilds() - before >= min_rebuilds);
    CHECK(stepped.neighbour_rebuilds() == straight.neighbour_rebuilds());
    CHECK(two.neighbour_rebuilds() == straight.neighbour_rebuilds());
    CHECK(stepped.positions() == straight.positions());
    CHECK(stepped.velocities() == straight.velocities());
    CHECK(two.positions() == straight.positions());
    CHECK(stepped.bonds().break_step == straight.bonds().break_step);
  };
  SECTION("bare discs with random velocities") {
    Params p = bare_params();
    Simulation sim(p, small_assembly(), kBare);
    sim.set_velocities(random_velocities(sim.particle_count(), 0.05, 7));
    check(sim, 1500, 5);
  }
  SECTION("the fault model") {
    check(Simulation(fast_fault_params(45), small_assembly()), 1500, 3);
  }
}

TEST_CASE(
    "a model large enough to prefetch (>= 50,000 discs) gives the 1-thread state on 3 threads "
    "bitwise",
    "[dem][determinism]") {
  // 170 copies of the small model side by side: 51,000 discs, the prefetching step
  // (integrator.cpp, kPrefetchMinDiscs), each thread stopping its prefetch at its slab's end.
  Params p = fast_fault_params(45);
  Simulation one(p, tiled_assembly(small_assembly(), 170));
  REQUIRE(one.particle_count() >= 50000);
  Simulation three(one);
  three.set_threads(3);
  one.advance(150);
  three.advance(150);
  CHECK(one.positions() == three.positions());
  CHECK(one.velocities() == three.velocities());
  CHECK(one.bonds().break_step == three.bonds().break_step);
}

TEST_CASE("resume from a checkpoint equals an uninterrupted run (bitwise)", "[dem][checkpoint]") {
  Params p = fast_fault_params(45);
  Simulation straight(p, small_assembly());
  Simulation first(straight);
  straight.advance(1200);
  first.advance(700);
  first.record_window_start(700);
  std::stringstream buf;
  first.save_checkpoint(buf);
  Simulation resumed = Simulation::load_checkpoint(buf, p);
  CHECK(resumed.step() == 700);
  REQUIRE(resumed.window_start(700) != nullptr);
  CHECK(*resumed.window_start(700) == first.positions());
  resumed.advance(500);
  CHECK(straight.broken_bond_count() > 0);
  CHECK(resumed.positions() == straight.positions());
  CHECK(resumed.velocities() == straight.velocities());
  CHECK(resumed.bonds().break_step == straight.bonds().break_step);
  CHECK(resumed.broken_bond_count() == straight.broken_bond_count());
}

TEST_CASE("checkpoint: truncated, foreign or other-parameter files are refused",
          "[dem][checkpoint]") {
  Params p = fast_fault_params(45);
  Simulation sim(p, small_assembly());
  sim.advance(10);
  std::stringstream buf;
  sim.save_checkpoint(buf);
  const std::string bytes = buf.str();
  {
    std::stringstream cut(bytes.substr(0, bytes.size() / 2));
    CHECK_THROWS_WITH(Simulation::load_checkpoint(cut, p), Catch::Contains("truncated"));
  }
  {
    std::stringstream cut(bytes.substr(0, bytes.size() - 3));
    CHECK_THROWS_WITH(Simulation::load_checkpoint(cut, p), Catch::Contains("truncated"));
  }
  {
    std::stringstream foreign("hello, this is not a checkpoint at all");
    CHECK_THROWS_WITH(Simulation::load_checkpoint(foreign, p),
                      Catch::Contains("not a tridem DEM checkpoint"));
  }
  {
    Params other = p;
    other.breaking_strain = 0.025;
    std::stringstream in(bytes);
    CHECK_THROWS_WITH(Simulation::load_checkpoint(in, other), Catch::Contains("other parameters"));
  }
  {
    Params more = p;  // more steps or threads is a legitimate resume
    more.steps = 2 * p.steps;
    more.threads = 2;
    std::stringstream in(bytes);
    CHECK(Simulation::load_checkpoint(in, more).step() == 10);
  }
}

TEST_CASE("basement outlines and heights follow the slipped hanging wall", "[dem][boundaries]") {
  Params p = small_model_params();
  p.fault_dip = radians_from_degrees(30);
  p.slip_per_step = 1e-3;
  Simulation sim(p, small_assembly());
  sim.advance(2000);  // slip 2
  const Geometry& g = sim.geometry();
  const double s = sim.slip(), c = std::cos(g.fault_dip_rad), sn = std::sin(g.fault_dip_rad);
  const Eigen::Vector2d tip(g.tip_x, g.tip_y), moved = tip + s * Eigen::Vector2d(c, sn);
  auto signed_area = [](const std::vector<Eigen::Vector2d>& poly) {
    double a = 0;
    for (std::size_t k = 0; k < poly.size(); ++k) {
      const auto& u = poly[k];
      const auto& v = poly[(k + 1) % poly.size()];
      a += u.x() * v.y() - v.x() * u.y();
    }
    return 0.5 * a;
  };
  const auto hw = sim.hanging_wall_outline(), fw = sim.footwall_outline();
  CHECK(signed_area(hw) > 0);  // counter-clockwise
  CHECK(signed_area(fw) > 0);
  auto has = [](const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& q) {
    for (const auto& v : poly)
      if ((v - q).norm() < 1e-12) return true;
    return false;
  };
  CHECK(has(hw, moved));
  CHECK(has(fw, tip));
  CHECK(has(fw, Eigen::Vector2d(g.width, 0.0)));
  // heights: above the raised hanging-wall top, above the footwall top, off the exposed face
  CHECK(sim.height_above_basement(Eigen::Vector2d(10.0, 5.0)) == Approx(5.0 - s * sn));
  CHECK(sim.height_above_basement(Eigen::Vector2d(g.width - 5, 3.0)) == Approx(3.0));
  // near the top of the exposed face (lower down, the footwall top is nearer)
  const Eigen::Vector2d face_mid =
      tip + 0.9 * s * Eigen::Vector2d(c, sn) + 0.3 * Eigen::Vector2d(sn, -c);
  CHECK(sim.height_above_basement(face_mid) == Approx(0.3));
  // the constructor refuses inconsistent assemblies
  Assembly bad = small_assembly();
  bad.radius.conservativeResize(bad.radius.size() - 1);
  CHECK_THROWS_AS(Simulation(p, bad), std::invalid_argument);
}
