// A blow-up stops cleanly (docs/run-file.md "A run that blows up"): `tridem simulate` exits 3
// with one line naming the step and the disc, and leaves a run file (complete = 0,
// stopped_at_step, stop_reason) with every frame before the blow-up, which `tridem plot` and
// `tridem fit` read. Validated parameters give a stable step, so the frames are tested through
// the library and the recorder (a velocity set to NaN after a frame); the CLI is provoked by the
// one validated input known to blow up, a viscosity whose nu/m overflows (every disc at step 1).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/progress.hpp"
#include "dem/errors.hpp"
#include "dem/run.hpp"
#include "io/assembly_cache.hpp"
#include "io/hdf5.hpp"
#include "io/run_file.hpp"
#include "io/run_recorder.hpp"
#include "simulate_test_util.hpp"

namespace fs = std::filesystem;
using namespace tridem;
using tridem_test::cache_dir;
using tridem_test::Result;
using tridem_test::run_tridem;
using tridem_test::TempDir;

namespace {

// The small model of tridem_test::small_run as dem::Params.
dem::Params small_params() {
  dem::Params p;
  p.particles = 300;
  p.cover_thickness = 10;
  p.steps = 4000;
  p.slip_per_step = 5e-4;
  p.frame_steps = {1000, 2000, 3000, 4000};
  p.displacement_windows = {{500, 1500}};
  p.tip_every = 250;
  return p;
}

const app::RunLabel kLabel{"particles = 300\n", 45.0};

// A RunRecorder that, right after recording the frame at `step`, sets disc `disc`'s velocity
// to NaN (through the Simulation's API, as a blow-up would leave it).
struct Provoking : dem::RunSink {
  app::RunRecorder& recorder;
  dem::Simulation& sim;
  long step;
  int disc;
  Provoking(app::RunRecorder& r, dem::Simulation& s, long at, int i)
      : recorder(r), sim(s), step(at), disc(i) {}
  void on_frame(const dem::Simulation& s) override {
    recorder.on_frame(s);
    if (s.step() != step) return;
    Eigen::Matrix2Xd v = sim.velocities();
    v(0, disc) = std::numeric_limits<double>::quiet_NaN();
    sim.set_velocities(v);
  }
  void on_displacement(long a, long b, const Eigen::Matrix2Xd& d) override {
    recorder.on_displacement(a, b, d);
  }
  void on_tip(const dem::TipSample& t) override { recorder.on_tip(t); }
};

int free_disc(const dem::Simulation& sim) {
  const std::vector<dem::Kind> kind = sim.kinds();
  for (int i = 2 * sim.particle_count() / 3; i < sim.particle_count(); ++i)
    if (kind[i] == dem::Kind::free) return i;
  FAIL("no free disc");
  return -1;
}

bool same_bits(const Eigen::Matrix2Xd& a, const Eigen::Matrix2Xd& b) {
  return a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("a run that blows up keeps every frame before it, in a run file plot and fit read",
          "[apps][blowup]") {
  TempDir dir("blowup-frames");
  const dem::Params p = small_params();
  const dem::Assembly assembly = app::load_or_build_assembly(p, {cache_dir().string(), true});
  app::ProgressLine silent(false, 0, p.steps);
  dem::RunSchedule schedule;
  schedule.progress_every = 0;

  // the healthy run the frames must match
  dem::Simulation healthy(p, assembly);
  app::RunData whole;
  app::RunRecorder whole_recorder(whole, silent, dir.path / "whole.ckpt", kLabel, 0, 0);
  dem::run(healthy, schedule, whole_recorder);
  REQUIRE(whole.frames.size() == 4);

  dem::Simulation sim(p, assembly);
  const int d = free_disc(sim);
  app::RunData data;
  app::RunRecorder recorder(data, silent, dir.path / "run.ckpt", kLabel, 0, 0);
  Provoking sink(recorder, sim, 2000, d);
  std::optional<dem::NonFiniteState> stop;
  try {
    dem::run(sim, schedule, sink);
  } catch (const dem::NonFiniteState& e) {
    stop = e;
  }
  REQUIRE(stop);
  CHECK(stop->step == 2001);
  CHECK(stop->disc == d);
  const fs::path file = dir.path / "run.h5";
  app::write_stopped_run_file(file, data, sim, kLabel, *stop);

  const app::RunData back = app::read_run_file(file);
  CHECK_FALSE(back.complete);
  CHECK(back.steps == p.steps);
  REQUIRE(back.frames.size() == 2);
  for (long step : {1000L, 2000L}) {
    CAPTURE(step);
    REQUIRE(back.frames.count(step) == 1);
    CHECK(same_bits(back.frames.at(step).position, whole.frames.at(step).position));
    CHECK(same_bits(back.frames.at(step).velocity, whole.frames.at(step).velocity));
    CHECK(back.frames.at(step).bond_intact == whole.frames.at(step).bond_intact);
    CHECK(back.surface.at(step).y == whole.surface.at(step).y);
  }
  CHECK(back.displacement.size() == 1);
  CHECK(same_bits(back.displacement.at({500, 1500}), whole.displacement.at({500, 1500})));
  const std::vector<std::int64_t> tips{0, 250, 500, 750, 1000, 1250, 1500, 1750, 2000};
  CHECK(back.tip.step == tips);
  CHECK(std::equal(back.tip.x.begin(), back.tip.x.end(), whole.tip.x.begin()));
  {
    const app::h5::File f(file.string(), app::h5::File::Mode::read);
    CHECK(f.attr_int64("stopped_at_step") == 2001);
    CHECK(f.attr_string("stop_reason") == stop->what());
    CHECK(f.attr_string("stop_reason")
              .rfind("non-finite state at step 2001: disc " + std::to_string(d) + " at (nan, ",
                     0) == 0);
  }

  const Result plot = run_tridem(dir.path, "plot run.h5 --frame last -o frame.png");
  INFO(plot.err);
  CHECK(plot.status == 0);
  CHECK(fs::file_size(dir.path / "frame.png") > 1000);
  const Result fit =
      run_tridem(dir.path, "fit run.h5 --frame last --evaluations 100 --starts 1 -o fit.json");
  INFO(fit.err);
  CHECK(fit.status == 0);
  const nlohmann::json record = nlohmann::json::parse(tridem_test::slurp(dir.path / "fit.json"));
  CHECK(record.at("frame") == 2000);  // the last frame before the blow-up
  CHECK(std::isfinite(record.at("rms").get<double>()));
}

TEST_CASE("simulate: a blow-up during the assembly's relaxation exits 3 with one line",
          "[apps][blowup]") {
  TempDir dir("blowup-assembly");
  fs::create_directories(dir.path / "cache");
  const Result r = run_tridem(dir.path,
                              "simulate --particles 300 --cover-thickness 10 --steps 2000 "
                              "--viscosity 1.7e308 --assembly-cache cache -q -o run.h5");
  CHECK(r.status == 3);
  const std::string head =
      "tridem: run failed: building the assembly: non-finite state at step 1: disc ";
  CHECK(r.err.rfind(head, 0) == 0);
  CHECK(r.err.find(" at (nan, nan) with velocity (nan, nan) (") != std::string::npos);
  const std::string tail = "; no run file written\n";
  REQUIRE(r.err.size() > tail.size());
  CHECK(r.err.substr(r.err.size() - tail.size()) == tail);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK(files_in(dir.path) == std::vector<fs::path>{"cache"});
}

TEST_CASE("simulate: a run that blows up exits 3 and leaves a run file that says where",
          "[apps][blowup]") {
  TempDir dir("blowup-run");
  // The settled small model stored in the cache for these very parameters (so the deposition,
  // which this viscosity would blow up, is skipped), and a viscosity that passes validation but
  // makes nu/m infinite for the lightest discs: the first step gives them NaN.
  dem::Params p = small_params();
  const dem::Assembly settled = app::load_or_build_assembly(p, {cache_dir().string(), true});
  p.viscosity = 1.7e308;
  fs::create_directories(dir.path / "cache");
  app::store_assembly(dir.path / "cache" / app::assembly_file_name(p), p, settled);
  const Result r = run_tridem(dir.path,
                              "simulate --particles 300 --cover-thickness 10 --steps 4000 "
                              "--slip-per-step 5e-4 --frames 1000,2000 --viscosity 1.7e308 "
                              "--assembly-cache cache -q -o run.h5");
  CHECK(r.status == 3);
  CHECK(r.out.empty());
  CHECK(r.err.rfind("tridem: run failed: non-finite state at step 1: disc ", 0) == 0);
  const std::string tail =
      "; wrote run.h5 with no frame before it (complete = 0, stopped_at_step = 1)\n";
  REQUIRE(r.err.size() > tail.size());
  CHECK(r.err.substr(r.err.size() - tail.size()) == tail);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK(files_in(dir.path) == std::vector<fs::path>{"cache", "run.h5", "run.xdmf"});

  const app::RunData back = app::read_run_file(dir.path / "run.h5");
  CHECK_FALSE(back.complete);
  CHECK(back.frames.empty());
  CHECK(back.particles == 300);
  CHECK(back.tip.step == std::vector<std::int64_t>{0});
  const app::h5::File f((dir.path / "run.h5").string(), app::h5::File::Mode::read);
  CHECK(f.attr_int64("stopped_at_step") == 1);
  const std::string reason = f.attr_string("stop_reason");
  CHECK(reason.rfind("non-finite state at step 1: disc ", 0) == 0);
  CHECK(r.err.find(reason) != std::string::npos);
}
