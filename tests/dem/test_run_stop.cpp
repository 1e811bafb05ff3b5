// dem::RunSchedule::stop_requested (the apps' SIGINT/SIGTERM): run() returns at the step where it
// is first seen true (polled every stop_check_every steps and after every event step), its events
// all emitted; checkpointed there and resumed, the run ends bit for bit as the uninterrupted one.
#include <catch2/catch.hpp>

#include <cstring>
#include <map>
#include <sstream>

#include "dem/run.hpp"
#include "dem/simulation.hpp"
#include "fixtures.hpp"

using namespace tridem::dem;
using namespace tridem::dem::testing;

namespace {

struct Frames : RunSink {
  std::map<long, Eigen::Matrix2Xd> positions;
  void on_frame(const Simulation& s) override { positions[s.step()] = s.positions(); }
};

bool same_bits(const Eigen::Matrix2Xd& a, const Eigen::Matrix2Xd& b) {
  return a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

}  // namespace

TEST_CASE("run() stops where stop_requested says, and resumes bit for bit", "[dem][run]") {
  Params p = small_model_params();
  p.steps = 3000;
  p.frame_steps = {1000, 2000, 3000};
  RunSchedule schedule;
  schedule.progress_every = 0;

  Simulation whole(p, small_assembly());
  Frames straight;
  run(whole, schedule, straight);
  REQUIRE(straight.positions.size() == 3);

  // Asked to stop once step 1234 is passed: polled every 100 steps, it stops at 1300.
  Simulation sim(p, small_assembly());
  Frames first;
  schedule.stop_requested = [&] { return sim.step() > 1234; };
  run(sim, schedule, first);
  CHECK(sim.step() == 1300);
  CHECK(first.positions.size() == 1);  // the frame at 1000 only

  std::stringstream state;
  sim.save_checkpoint(state);
  Simulation resumed = Simulation::load_checkpoint(state, p);
  schedule.stop_requested = [] { return false; };
  Frames rest;
  run(resumed, schedule, rest);
  CHECK(resumed.step() == 3000);
  REQUIRE(rest.positions.size() == 2);
  CHECK(same_bits(first.positions.at(1000), straight.positions.at(1000)));
  for (long step : {2000L, 3000L}) {
    CAPTURE(step);
    CHECK(same_bits(rest.positions.at(step), straight.positions.at(step)));
  }
  CHECK(same_bits(resumed.velocities(), whole.velocities()));
}
