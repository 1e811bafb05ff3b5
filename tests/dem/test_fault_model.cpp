// End to end: a reduced-size fault model (slow).
#include <catch2/catch.hpp>
#include <cmath>

#include "dem/observers.hpp"
#include "dem/run.hpp"
#include "fixtures.hpp"

using namespace tridem::dem;

TEST_CASE("reduced fault model: rigid hanging-wall uplift, fold and fault rooted at the tip",
          "[dem][.slow]") {
  Params p;
  p.particles = 1600;
  p.cover_thickness = 20.0;
  p.seed = 3;
  p.fault_dip = radians_from_degrees(60);
  p.slip_per_step = 2.5e-4;  // 10x the paper's rate (still ~1e-3 of the wave speed)
  p.steps = 40000;           // 10 units of slip
  p.frame_steps = {0, 40000};
  p.displacement_windows = {{20000, 24000}};
  p.tip_every = 4000;
  const Assembly a = build_assembly(p);
  Simulation sim(p, a);
  struct Sink : RunSink {
    std::vector<TipSample> tips;
    Eigen::Matrix2Xd window;
    void on_tip(const TipSample& t) override { tips.push_back(t); }
    void on_displacement(long, long, const Eigen::Matrix2Xd& d) override { window = d; }
  } sink;
  const Eigen::Matrix2Xd x0 = sim.positions();
  const SurfaceProfile before = surface_profile(sim);
  run(sim, RunSchedule{}, sink);
  const Eigen::Matrix2Xd x = sim.positions();
  const Geometry& g = sim.geometry();
  const double slip = sim.slip(), dip = g.fault_dip_rad;
  REQUIRE(slip == Approx(10.0));

  // Far from the fault the cover rides rigidly on its block: the hanging-wall side rises by
  // slip sin(dip) and moves right by slip cos(dip); the footwall side stays put.
  const SurfaceProfile after = surface_profile(sim);
  auto mean_top = [](const SurfaceProfile& s, double x_lo, double x_hi) {
    double sum = 0;
    int n = 0;
    for (std::size_t k = 0; k < s.x.size(); ++k)
      if (s.x[k] > x_lo && s.x[k] < x_hi) {
        sum += s.y[k];
        ++n;
      }
    return sum / n;
  };
  const double w = g.width;
  const double uplift_hw =
      mean_top(after, 0.05 * w + slip * std::cos(dip), 0.2 * w + slip * std::cos(dip)) -
      mean_top(before, 0.05 * w, 0.2 * w);
  const double uplift_fw = mean_top(after, 0.8 * w, 0.95 * w) - mean_top(before, 0.8 * w, 0.95 * w);
  CHECK(uplift_hw == Approx(slip * std::sin(dip)).epsilon(0.1));
  CHECK(std::abs(uplift_fw) < 0.1 * slip * std::sin(dip));
  // A monocline: the surface dips between the blocks.
  CHECK(forelimb_dip_deg(after) > forelimb_dip_deg(before) + 5.0);
  // Bonds broke, the broken-bond zone is rooted at the tip and has propagated into the cover.
  CHECK(sim.broken_bond_count() > 20);
  REQUIRE(!sink.tips.empty());
  const TipSample& last = sink.tips.back();
  CHECK(last.y > slip * std::sin(dip) + 1.0);
  CHECK(last.y < a.thickness + slip * std::sin(dip));
  // Nothing leaked into the basement.
  const Eigen::VectorXd r = sim.radii();
  const std::vector<Kind> kind = sim.kinds();
  for (int i = 0; i < x.cols(); ++i)
    if (kind[i] == Kind::free) REQUIRE(sim.height_above_basement(x.col(i)) > 0.5 * r[i]);
  // Velocity window: hanging-wall discs far left moved with the block during the window.
  REQUIRE(sink.window.cols() == x.cols());
  const double window_slip = 4000 * p.slip_per_step;
  double ux = 0;
  int n = 0;
  for (int i = 0; i < x.cols(); ++i)
    if (x0(0, i) > 0.05 * w && x0(0, i) < 0.2 * w && kind[i] == Kind::free) {
      ux += sink.window(0, i);
      ++n;
    }
  CHECK(ux / n == Approx(window_slip * std::cos(dip)).epsilon(0.1));
}
