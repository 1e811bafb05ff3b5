// Normal faults (Params::sense = normal): the hanging wall moves DOWN the fault, slips are < 0.
#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>

#include "dem/observers.hpp"
#include "fixtures.hpp"

using namespace tridem::dem;
using namespace tridem::dem::testing;

namespace {

Params normal_params() {
  Params p = small_model_params();
  p.fault_dip = radians_from_degrees(60);
  p.sense = Sense::normal;
  p.slip_per_step = 1e-3;
  return p;
}

// Mean top of the surface between x_lo and x_hi.
double mean_top(const SurfaceProfile& s, double x_lo, double x_hi) {
  double sum = 0;
  int n = 0;
  for (std::size_t k = 0; k < s.x.size(); ++k)
    if (s.x[k] > x_lo && s.x[k] < x_hi) sum += s.y[k], ++n;
  return n > 0 ? sum / n : NAN;
}

}  // namespace

TEST_CASE("normal fault: the hanging-wall basement moves down the fault by the slip",
          "[dem][normal]") {
  const Params p = normal_params();
  Simulation sim(p, small_assembly());
  const Eigen::Matrix2Xd x0 = sim.positions();
  const SurfaceProfile before = surface_profile(sim);
  sim.advance(4000);  // slip -4
  const Geometry& g = sim.geometry();
  const double s = sim.slip(), c = std::cos(g.fault_dip_rad), sn = std::sin(g.fault_dip_rad);
  REQUIRE(s == Approx(-4.0));
  const Eigen::Vector2d tip(g.tip_x, g.tip_y), moved = tip + s * Eigen::Vector2d(c, sn);

  // Welded discs move rigidly with their block: the hanging wall's down-dip by |s| (down by
  // |s| sin(dip) = 3.46, left by |s| cos(dip)), the footwall's not at all.
  const Eigen::Matrix2Xd x = sim.positions();
  const std::vector<Kind> kind = sim.kinds();
  int hanging = 0, foot = 0;
  for (int i = 0; i < x.cols(); ++i) {
    if (kind[i] == Kind::welded_hanging_wall) {
      ++hanging;
      CHECK((x.col(i) - x0.col(i) - s * Eigen::Vector2d(c, sn)).norm() < 1e-9);
    } else if (kind[i] == Kind::welded_footwall) {
      ++foot;
      CHECK((x.col(i) - x0.col(i)).norm() == 0.0);
    }
  }
  CHECK(hanging > 10);
  CHECK(foot > 10);

  // The basement: the hanging-wall top at y = s sin(dip) < 0 up to the moved tip, the
  // footwall's corner (where the cover's fault roots) at the initial tip.
  auto has = [](const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& q) {
    for (const auto& v : poly)
      if ((v - q).norm() < 1e-12) return true;
    return false;
  };
  CHECK(has(sim.hanging_wall_outline(), moved));
  CHECK(has(sim.hanging_wall_outline(), Eigen::Vector2d(s * c, s * sn)));
  CHECK(has(sim.footwall_outline(), tip));
  CHECK((g.fault_corner(s) - tip).norm() == 0.0);
  CHECK((g.fault_corner(-s) - (tip - s * Eigen::Vector2d(c, sn))).norm() <
        1e-12);  // reverse: moved tip
  // The basement is drawn below the hanging-wall top at the last step (steps x slip_per_step).
  CHECK(sim.basement_depth() ==
        Approx(std::max(10.0, 0.25 * small_assembly().thickness) + 4.0 * sn));
  // Heights: above the dropped hanging-wall top, above the footwall top, off the exposed
  // footwall face (the hanging-wall side of the fault line between the moved tip and the tip).
  CHECK(sim.height_above_basement(Eigen::Vector2d(10.0, 5.0)) == Approx(5.0 - s * sn));
  CHECK(sim.height_above_basement(Eigen::Vector2d(g.width - 5, 3.0)) == Approx(3.0));
  const Eigen::Vector2d face_mid =
      tip + 0.5 * s * Eigen::Vector2d(c, sn) + 0.3 * Eigen::Vector2d(-sn, c);
  CHECK(sim.height_above_basement(face_mid) == Approx(0.3));
  // Above the footwall's corner, left of it: the distance to the corner.
  const Eigen::Vector2d above_corner = tip + Eigen::Vector2d(-0.3, 2.0);
  CHECK(sim.height_above_basement(above_corner) == Approx(std::hypot(0.3, 2.0)));

  // No free disc inside the basement: the walls follow the dropped block and the exposed face.
  const Eigen::VectorXd r = sim.radii();
  for (int i = 0; i < x.cols(); ++i)
    if (kind[i] == Kind::free) REQUIRE(sim.height_above_basement(x.col(i)) > 0.5 * r[i]);

  // Far from the fault the cover follows its block: the hanging-wall side's top drops by
  // |s| sin(dip) (3.46) within 15 % (the cover also compacts and sags by a few tenths into the
  // widening gap), the footwall side's stays within 0.1 |s| sin(dip).
  const SurfaceProfile after = surface_profile(sim);
  const double w = g.width;
  const double drop_hw =
      mean_top(before, 0.05 * w, 0.25 * w) - mean_top(after, 0.05 * w + s * c, 0.25 * w + s * c);
  const double drop_fw = mean_top(before, 0.8 * w, 0.95 * w) - mean_top(after, 0.8 * w, 0.95 * w);
  CHECK(drop_hw == Approx(-s * sn).epsilon(0.15));
  CHECK(std::abs(drop_fw) < 0.1 * -s * sn);
}

TEST_CASE("normal fault: the default sense is reverse and the sense only flips the motion",
          "[dem][normal]") {
  Params reverse = normal_params();
  reverse.sense = Sense::reverse;
  CHECK(Params{}.sense == Sense::reverse);
  CHECK(slip_sign(Sense::reverse) == 1.0);
  CHECK(slip_sign(Sense::normal) == -1.0);
  Simulation up(reverse, small_assembly()), down(normal_params(), small_assembly());
  // Step 0 is the same state: the same discs, welds and bonds.
  CHECK(up.positions() == down.positions());
  CHECK(up.bond_count() == down.bond_count());
  CHECK(up.kinds() == down.kinds());
  up.advance(100);
  down.advance(100);
  CHECK(up.slip() == Approx(0.1));
  CHECK(down.slip() == Approx(-0.1));
}

TEST_CASE("normal fault: a checkpoint does not load with the other sense",
          "[dem][normal][checkpoint]") {
  Simulation sim(normal_params(), small_assembly());
  sim.advance(200);
  std::stringstream ck;
  sim.save_checkpoint(ck);
  const std::string bytes = ck.str();
  Params reverse = normal_params();
  reverse.sense = Sense::reverse;
  std::istringstream as_reverse(bytes);
  CHECK_THROWS_WITH(Simulation::load_checkpoint(as_reverse, reverse),
                    Catch::Contains("other parameters"));
  std::istringstream as_normal(bytes);
  const Simulation back = Simulation::load_checkpoint(as_normal, normal_params());
  CHECK(back.slip() == sim.slip());
  CHECK(back.positions() == sim.positions());
}
