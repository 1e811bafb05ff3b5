// A blow-up stops cleanly (docs/dem.md "Blow-up"): a position or velocity that is not finite
// stops Simulation::advance and dem::run with NonFiniteState naming the step and the disc (its
// original id), within a step, whatever the thread count, and never reaches the cell grid's
// integer conversion. The velocities are set through the API (Simulation::set_velocities):
// validated parameters give a stable step (docs/dem.md "Time step").
#include <catch2/catch.hpp>

#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "dem/errors.hpp"
#include "dem/run.hpp"
#include "dem/simulation.hpp"
#include "fixtures.hpp"

using namespace tridem::dem;
using namespace tridem::dem::testing;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string shortest(double v) {
  char text[32];
  return std::string(text, std::to_chars(text, text + sizeof text, v).ptr);
}

// A free disc of the small model away from the ends of the id range (the renumbering moves it).
int free_disc(const Simulation& sim) {
  const std::vector<Kind> kind = sim.kinds();
  for (int i = sim.particle_count() / 2; i < sim.particle_count(); ++i)
    if (kind[i] == Kind::free) return i;
  FAIL("no free disc");
  return -1;
}

void set_velocity(Simulation& sim, int disc, double vx, double vy) {
  Eigen::Matrix2Xd v = sim.velocities();
  v.col(disc) << vx, vy;
  sim.set_velocities(v);
}

// What advance(n) throws; fails the test if it returns.
NonFiniteState advance_to_blow_up(Simulation& sim, long n) {
  try {
    sim.advance(n);
  } catch (const NonFiniteState& e) {
    return e;
  }
  FAIL("advance(" << n << ") returned at step " << sim.step() << " without a NonFiniteState");
  throw;
}

bool same_or_both_nan(double a, double b) {
  return a == b || (std::isnan(a) && std::isnan(b));
}

}  // namespace

TEST_CASE("a NaN velocity stops advance at the next step, naming the step and the disc",
          "[dem][blowup]") {
  for (int threads : {1, 2}) {
    Params p = small_model_params();
    p.threads = threads;
    Simulation sim(p, small_assembly());
    sim.advance(100);
    const int d = free_disc(sim);
    set_velocity(sim, d, kNaN, 0.0);
    const NonFiniteState e = advance_to_blow_up(sim, 1000);
    CAPTURE(threads, d);
    // the drift of step 100 -> 101 makes x NaN; the list test of step 101 sees it
    CHECK(e.step == 101);
    CHECK(sim.step() == 101);
    CHECK(e.disc == d);
    CHECK(e.discs == 1);  // found before the forces of step 101 spread it
    CHECK(std::isnan(e.position.x()));
    CHECK(std::isfinite(e.position.y()));
    CHECK(std::isnan(e.velocity.x()));
    CHECK(std::isfinite(e.velocity.y()));
    // the simulation is left at the step it names, the disc where the message says
    CHECK(same_or_both_nan(sim.positions()(0, d), e.position.x()));
    CHECK(sim.positions()(1, d) == e.position.y());
    CHECK(sim.velocities()(1, d) == e.velocity.y());
    CHECK(std::string(e.what()) == "non-finite state at step 101: disc " + std::to_string(d) +
                                       " at (nan, " + shortest(e.position.y()) +
                                       ") with velocity (nan, " + shortest(e.velocity.y()) + ")");
  }
}

TEST_CASE("an infinite velocity stops advance at the next step", "[dem][blowup]") {
  Simulation sim(small_model_params(), small_assembly());
  sim.advance(10);
  const int d = free_disc(sim);
  set_velocity(sim, d, 0.0, -kInf);
  const NonFiniteState e = advance_to_blow_up(sim, 100);
  CHECK(e.step == 11);
  CHECK(e.disc == d);
  CHECK_FALSE(std::isfinite(e.position.y()));
  CHECK_FALSE(std::isfinite(e.velocity.y()));
}

// Before the guard, max() dropped a NaN displacement: in a model at rest (no slip, so no wall
// motion to rebuild the list either) a NaN disc never triggered a rebuild and advance returned
// a NaN state (measured on main: no exception, NaN positions).
TEST_CASE("a NaN disc rebuilds the list at once even where nothing else would", "[dem][blowup]") {
  Params p = small_model_params();
  p.slip_per_step = 0;
  Simulation sim(p, small_assembly());
  sim.advance(200);
  const long rebuilds = sim.neighbour_rebuilds();
  sim.advance(2000);
  REQUIRE(sim.neighbour_rebuilds() == rebuilds);  // at rest: no rebuild in 2000 steps
  const int d = free_disc(sim);
  set_velocity(sim, d, kNaN, kNaN);
  const NonFiniteState e = advance_to_blow_up(sim, 2000);
  CHECK(e.step == 2201);
  CHECK(e.disc == d);
  CHECK(std::string(e.what()).find("at (nan, nan) with velocity (nan, nan)") != std::string::npos);
}

// A disc thrown out at 1e307 per time unit: its position grows by 5e305 a step, every step
// rebuilds the list over a cell grid whose extent no int holds (make_grid caps its cells), and
// when the position overflows to infinity the run stops there.
TEST_CASE("a disc thrown far away stops the run when its position overflows, not before",
          "[dem][blowup]") {
  // no bonds: a bond stretched to 5e305 would give NaN forces at once (r^2 overflows)
  Simulation sim(bare_params(), small_assembly(), SetupOptions{false, false, false});
  const int d = free_disc(sim);
  set_velocity(sim, d, 1e307, 0.0);
  const NonFiniteState e = advance_to_blow_up(sim, 1000);
  // x0 + k dt 1e307 passes the largest double after about 1.8e308 / 5e305 = 360 steps
  CHECK(e.step > 300);
  CHECK(e.step < 400);
  CHECK(e.disc == d);
  CHECK(e.position.x() == kInf);
  CHECK(e.velocity.x() == 1e307);
  CHECK(sim.neighbour_rebuilds() >= e.step - 1);  // a rebuild every step, each of them finite
}

TEST_CASE("dem::run stops at the blow-up after every event of the steps before it",
          "[dem][blowup]") {
  Params p = small_model_params();
  p.steps = 400;
  p.frame_steps = {100, 200, 300, 400};
  p.tip_every = 50;
  Simulation sim(p, small_assembly());
  const int d = free_disc(sim);
  struct Sink : RunSink {
    Simulation& sim;
    int disc;
    std::vector<long> frames, tips;
    Sink(Simulation& s, int i) : sim(s), disc(i) {}
    void on_frame(const Simulation& s) override {
      frames.push_back(s.step());
      if (s.step() == 200) set_velocity(sim, disc, kNaN, 0.0);  // after the frame is taken
    }
    void on_tip(const TipSample& t) override { tips.push_back(t.step); }
  } sink(sim, d);
  RunSchedule schedule;
  schedule.progress_every = 0;
  try {
    run(sim, schedule, sink);
    FAIL("run returned");
  } catch (const NonFiniteState& e) {
    CHECK(e.step == 201);
    CHECK(e.disc == d);
  }
  CHECK(sink.frames == std::vector<long>{100, 200});
  CHECK(sink.tips == std::vector<long>{0, 50, 100, 150, 200});

  // run() checks the state before its first event too: a velocity is enough there
  Simulation fresh(p, small_assembly());
  set_velocity(fresh, d, 0.0, kNaN);
  Sink none(fresh, d);
  try {
    run(fresh, schedule, none);
    FAIL("run returned");
  } catch (const NonFiniteState& e) {
    CHECK(e.step == 0);
    CHECK(e.disc == d);
    CHECK(std::isfinite(e.position.y()));
    CHECK(std::isnan(e.velocity.y()));
  }
  CHECK(none.frames.empty());
  CHECK(none.tips.empty());
}

TEST_CASE("a non-finite assembly or checkpoint is bad input, refused before any cell index",
          "[dem][blowup]") {
  Assembly a = small_assembly();
  a.position(1, 17) = kNaN;
  try {
    Simulation sim(small_model_params(), a);
    FAIL("constructed");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).rfind("assembly.position[17] = (", 0) == 0);
    CHECK(std::string(e.what()).find("nan), radius") != std::string::npos);
    CHECK(std::string(e.what()).find(": must be finite") != std::string::npos);
  }

  Simulation sim(small_model_params(), small_assembly());
  sim.advance(10);
  set_velocity(sim, free_disc(sim), kInf, 0.0);
  std::stringstream bytes;
  sim.save_checkpoint(bytes);
  try {
    (void)Simulation::load_checkpoint(bytes, small_model_params());
    FAIL("loaded");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()) ==
          "checkpoint = <stream>: positions, velocities or masses not finite");
  }
}
