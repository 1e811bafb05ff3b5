// `tridem bench`: times the standard model's loop, dem::run with bond breaking and every
// observer on (frames, a displacement window, fault-tip samples, surface profiles), and prints
// particle-steps per second. The assembly comes from the cache (built once if absent); the
// construction of the bonded model is not timed.
#include <chrono>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "common/errors.hpp"
#include "config/dem_params.hpp"
#include "dem/observers.hpp"
#include "dem/run.hpp"
#include "dem/simulation.hpp"
#include "io/assembly_cache.hpp"

namespace tridem::app {

namespace {

// The standard model (paper values), timed over 20,000 steps unless told otherwise.
dem::Params bench_defaults() {
  dem::Params p;
  p.steps = 20000;
  return p;
}

struct BenchOptions {
  ParamInput input{bench_defaults()};
  bool json = false;
  std::string assembly_cache;
};

// Does the work the simulate sink does at each event, so the observers' cost is measured.
class BenchSink final : public dem::RunSink {
 public:
  void on_frame(const dem::Simulation& sim) override {
    positions_ = sim.positions();
    velocities_ = sim.velocities();
    profile_ = dem::surface_profile(sim);
    dip_ = dem::forelimb_dip_deg(profile_);
    bonds_ = sim.bonds();
  }
  void on_displacement(long, long, const Eigen::Matrix2Xd& d) override { displacement_ = d; }
  void on_tip(const dem::TipSample& t) override { last_tip_ = t; ++tips_; }

 private:
  Eigen::Matrix2Xd positions_, velocities_, displacement_;
  dem::SurfaceProfile profile_;
  double dip_ = 0;
  dem::Bonds bonds_;
  dem::TipSample last_tip_{};
  long tips_ = 0;
};

void run_bench(BenchOptions& o) {
  if (o.input.params.threads <= 0) throw input_error("--threads", o.input.params.threads, "must be > 0");
  check_param_input(o.input);
  dem::Params p = o.input.params;
  const long steps = p.steps;
  p.frame_steps = {std::max(1L, steps / 2), steps};
  p.displacement_windows = {{steps / 4, std::max(steps / 4 + 1, steps / 2)}};
  validate_params(p);

  const dem::Assembly assembly = load_or_build_assembly(p, {o.assembly_cache, o.json});
  dem::Simulation sim(p, assembly);
  sim.set_threads(p.threads);
  BenchSink sink;
  dem::RunSchedule schedule;
  schedule.checkpoint_every = 0;
  schedule.progress_every = steps + 1;

  const auto start = std::chrono::steady_clock::now();
  dem::run(sim, schedule, sink);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double rate = static_cast<double>(sim.particle_count()) * static_cast<double>(steps) / seconds;

  if (o.json) {
    nlohmann::ordered_json j;  // keys in the documented order
    j["particles"] = sim.particle_count();
    j["steps"] = steps;
    j["threads"] = p.threads;
    j["seconds"] = seconds;
    j["particle_steps_per_s"] = rate;
    std::cout << j.dump() << '\n';
  } else {
    std::cout << sim.particle_count() << " particles x " << steps << " steps on " << p.threads
              << " thread(s): " << seconds << " s, " << rate
              << " particle-steps/s (bond breaking and observers on; wall clock, one run; "
              << sim.broken_bond_count() << " bonds broke)\n";
  }
}

}  // namespace

void add_bench_command(CLI::App& root) {
  auto options = std::make_shared<BenchOptions>();
  CLI::App* cmd = root.add_subcommand("bench", "Time the standard DEM model's loop (particle-steps per second)");
  add_param_options(*cmd, options->input, false);
  cmd->add_option("--assembly-cache", options->assembly_cache, "assembly cache directory (none: off)");
  cmd->add_flag("--json", options->json,
                "print {particles, steps, threads, seconds, particle_steps_per_s} as JSON");
  cmd->callback([options] { run_bench(*options); });
}

}  // namespace tridem::app
