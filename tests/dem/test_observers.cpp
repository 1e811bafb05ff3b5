// Observers and the run driver.
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <sstream>

#include "dem/observers.hpp"
#include "dem/run.hpp"
#include "fixtures.hpp"

using namespace tridem::dem;
using namespace tridem::dem::testing;

TEST_CASE("displacement and gridded field: uniform shift averages exactly", "[dem][observers]") {
  Eigen::Matrix2Xd a(2, 5), b(2, 5);
  a << 0.1, 0.2, 1.5, 1.6, 2.9, 0.1, 0.3, 0.2, 1.4, 0.5;
  b = a.colwise() + Eigen::Vector2d(0.25, -0.5);
  b(0, 4) += 1.0;  // one particle moves further
  const Eigen::Matrix2Xd d = displacement(a, b);
  CHECK(d(0, 0) == Approx(0.25));
  CHECK(d(1, 3) == Approx(-0.5));
  const GriddedField g = grid_displacement(a, d, 1.0);
  CHECK(g.nx == 3);
  CHECK(g.ny == 2);
  CHECK(g.count(0, 0) == 2);
  CHECK(g.ux(0, 0) == Approx(0.25));
  CHECK(g.uy(0, 1) == Approx(-0.5));
  CHECK(g.count(1, 1) == 1);
  CHECK(g.count.sum() == 5);
  CHECK(g.ux(0, 2) == Approx(1.25));
  CHECK_THROWS_AS(displacement(a, Eigen::Matrix2Xd(2, 3)), std::invalid_argument);
}

TEST_CASE("fault tip: at the moved basement tip while no bond broke, then rises",
          "[dem][observers]") {
  Params p = small_model_params();
  p.slip_per_step = 2.5e-3;
  Simulation sim(p, small_assembly());
  FaultTipTracker tracker(sim);
  const Geometry& g = sim.geometry();
  TipSample t0 = tracker.sample(sim);
  CHECK(t0.x == g.tip_x);
  CHECK(t0.y == g.tip_y);
  sim.advance(1600);  // 4 units of slip
  const TipSample t = tracker.sample(sim);
  const double c = std::cos(g.fault_dip_rad), s = std::sin(g.fault_dip_rad);
  // on the fault line through the initial tip, at or above the moved basement tip
  CHECK(std::abs(-(t.x - g.tip_x) * s + (t.y - g.tip_y) * c) < 1e-9);
  CHECK(t.y >= sim.slip() * s - 1e-12);
  CHECK(sim.broken_bond_count() > 0);
  // the surface profile leaves out one disc diameter next to each (moved) side wall
  const SurfaceProfile prof = surface_profile(sim);
  REQUIRE(!prof.x.empty());
  CHECK(prof.x.front() >= sim.slip() * c + 2.0);
  CHECK(prof.x.front() < sim.slip() * c + 3.0);
  CHECK(prof.x.back() <= g.width - 2.0);
}

namespace {
struct RecordingSink : RunSink {
  std::vector<long> frames, tips, checkpoints;
  std::map<std::string, Eigen::Matrix2Xd> windows;
  std::map<long, Eigen::Matrix2Xd> frame_pos;
  std::string last_checkpoint;
  void on_frame(const Simulation& s) override {
    frames.push_back(s.step());
    frame_pos[s.step()] = s.positions();
  }
  void on_displacement(long a, long b, const Eigen::Matrix2Xd& d) override {
    windows[std::to_string(a) + "_" + std::to_string(b)] = d;
  }
  void on_tip(const TipSample& t) override { tips.push_back(t.step); }
  void on_checkpoint(const Simulation& s) override {
    checkpoints.push_back(s.step());
    std::stringstream buf;
    s.save_checkpoint(buf);
    last_checkpoint = buf.str();
  }
};
}  // namespace

TEST_CASE("run: frames, windows, tips at their steps, resumed run reproduces them", "[dem][run]") {
  Params p = small_model_params();
  p.slip_per_step = 2.5e-3;
  p.steps = 1000;
  p.frame_steps = {0, 400, 1000};
  p.displacement_windows = {{200, 600}, {0, 1000}};
  p.tip_every = 250;
  Simulation sim(p, small_assembly());
  RecordingSink all;
  run(sim, RunSchedule{0, 0}, all);
  CHECK(sim.step() == 1000);
  CHECK(all.frames == std::vector<long>{0, 400, 1000});
  CHECK(all.tips == std::vector<long>{0, 250, 500, 750, 1000});
  REQUIRE(all.windows.count("0_1000") == 1);
  CHECK(all.windows["0_1000"] == all.frame_pos[1000] - all.frame_pos[0]);
  REQUIRE(all.windows.count("200_600") == 1);

  // Interrupt the run right after its checkpoint at 500 (window 200_600 open), resume, finish.
  struct Interrupted {};
  struct StopAfterCheckpoint : RecordingSink {
    void on_checkpoint(const Simulation& s) override {
      RecordingSink::on_checkpoint(s);
      throw Interrupted{};
    }
  } a;
  Simulation part(p, small_assembly());
  CHECK_THROWS_AS(run(part, RunSchedule{500, 0}, a), Interrupted);
  REQUIRE(a.checkpoints == std::vector<long>{500});
  std::stringstream in(a.last_checkpoint);
  Simulation resumed = Simulation::load_checkpoint(in, p);
  CHECK(resumed.step() == 500);
  RecordingSink b;
  run(resumed, RunSchedule{0, 0}, b);
  CHECK(b.frames == std::vector<long>{1000});
  CHECK(b.windows["200_600"] == all.windows["200_600"]);
  CHECK(b.windows["0_1000"] == all.windows["0_1000"]);
  CHECK(resumed.positions() == sim.positions());
}
