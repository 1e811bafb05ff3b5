// `tridem simulate`: options resolved (config/simulate_config), assembly (cached) or checkpoint,
// dem::run with a sink that gathers the observers into a RunData, checkpoints, progress line; the
// run file and its XDMF sidecar are written under temporary names and renamed only when the run
// is complete, or, after a blow-up, with the frames before it (exit status 3).
#include <unistd.h>

#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "commands/commands.hpp"
#include "commands/simulate_command.hpp"
#include "common/activity.hpp"
#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "common/progress.hpp"
#include "common/signals.hpp"
#include "config/dem_params.hpp"
#include "config/simulate_config.hpp"
#include "dem/errors.hpp"
#include "dem/run.hpp"
#include "dem/simulation.hpp"
#include "io/assembly_cache.hpp"
#include "io/run_file.hpp"
#include "io/run_recorder.hpp"
#include "version.hpp"

namespace tridem::app {

namespace {

namespace fs = std::filesystem;

fs::path xdmf_path_for(const fs::path& output) {
  fs::path x = output;
  x.replace_extension(".xdmf");
  if (x == output) x += ".xdmf";
  return x;
}

// The state to run on: settled fresh (assembly cache), or the checkpoint's with --resume.
// `data` gets what the checkpoint had gathered.
dem::Simulation start_simulation(const SimulateOptions& o, const fs::path& checkpoint_path,
                                 std::uint64_t config_hash, RunData& data) {
  const dem::Params& p = o.input.params;
  if (!o.resume) return dem::Simulation(p, load_or_build_assembly(p, {o.assembly_cache, o.quiet}));
  Checkpoint c = read_checkpoint(checkpoint_path, config_hash, "--resume", p.sense);
  std::istringstream state(c.state);
  std::optional<dem::Simulation> sim;
  try {
    sim.emplace(dem::Simulation::load_checkpoint(state, p));
  } catch (const std::invalid_argument& e) {
    throw input_error("--resume", checkpoint_path.string(),
                      std::string("unusable checkpoint: ") + e.what());
  }
  if (sim->step() != c.step)
    throw input_error("--resume", checkpoint_path.string(),
                      "checkpoint step and DEM state disagree");
  data = std::move(c.data);
  return std::move(*sim);
}

// The run file (written by `write_run`) and its XDMF sidecar, both written before either is
// committed: a full file system leaves neither (WriteFailed naming the one refused, exit 2).
void write_outputs(AtomicOutput& run, AtomicOutput& xdmf, const RunData& data,
                   const fs::path& output, const std::function<void(const fs::path&)>& write_run) {
  run.write_uncommitted(write_run);
  xdmf.write_uncommitted([&](const fs::path& temp) {
    write_whole_file(temp, xdmf_text(data, output.filename().string()));
  });
  run.commit();
  xdmf.commit();
}

// "no frame", "1 frame (step 1000)", "3 frames (the last at step 3000)".
std::string frames_kept(const RunData& data) {
  if (data.frames.empty()) return "no frame";
  const std::string last = std::to_string(data.frames.rbegin()->first);
  if (data.frames.size() == 1) return "1 frame (step " + last + ")";
  return std::to_string(data.frames.size()) + " frames (the last at step " + last + ")";
}

}  // namespace

void run_simulate(CLI::App& cmd, SimulateOptions& o, const SimulateProgress& on_progress) {
  resolve_simulate_options(cmd, o);
  if (o.print_config) {
    std::cout << resolved_config_toml(o);
    return;
  }
  const dem::Params& p = o.input.params;
  as_flag_error([&] { dem::check_gravity_load(p); });
  const RunLabel label{resolved_config_toml(o), o.input.degrees.at("dip")};
  const std::uint64_t config_hash = fnv1a64(resolved_config_toml(o, true));
  const fs::path checkpoint_path =
      o.checkpoint_file.empty() ? fs::path(o.output.string() + ".ckpt") : o.checkpoint_file;

  AtomicOutput out(o.output, "-o");  // checks the directory before hours of work
  AtomicOutput xdmf_out(xdmf_path_for(o.output), "-o");
  if (o.checkpoint_every > 0) AtomicOutput probe(checkpoint_path, "--checkpoint");

  RunData data;
  std::optional<Activity> activity(
      std::in_place,
      o.resume ? "reading the checkpoint " + checkpoint_path.string()
               : "loading or building the assembly (" + std::to_string(p.particles) + " discs)");
  dem::Simulation sim = [&] {
    try {
      return start_simulation(o, checkpoint_path, config_hash, data);
    } catch (const dem::NonFiniteState& blow_up) {  // the assembly's deposition or relaxation
      throw RunFailed(std::string("building the assembly: ") + blow_up.what() +
                      "; no run file written");
    }
  }();
  sim.set_threads(p.threads);
  activity.emplace("simulating " + o.output.string() + " (" + std::to_string(sim.particle_count()) +
                   " discs, step " + std::to_string(sim.step()) + " to " + std::to_string(p.steps) +
                   ")");
  ProgressLine progress(!o.quiet && ::isatty(STDERR_FILENO) == 1, sim.step(), p.steps);
  if (on_progress) progress.set_listener(on_progress);
  RunRecorder sink(data, progress, checkpoint_path, label, config_hash, o.stop_after);
  dem::RunSchedule schedule;
  schedule.checkpoint_every = o.checkpoint_every;
  schedule.progress_every = o.progress_every;
  const StopSignals signals;  // SIGINT, SIGTERM: checkpoint at the next step boundary, exit
  schedule.stop_requested = [] { return stop_signal() != 0; };
  try {
    dem::run(sim, schedule, sink);
    if (const int signal = stop_signal(); signal != 0 && sim.step() < p.steps) {
      progress.finish();
      sink.write_checkpoint(sim);
      throw Interrupted(signal, "interrupted by " + signal_name(signal) + " at step " +
                                    std::to_string(sim.step()) + " of " + std::to_string(p.steps) +
                                    "; wrote the checkpoint " + checkpoint_path.string() +
                                    " (no run file); the same command with --resume goes on");
    }
  } catch (const StopRequested&) {
    progress.finish();
    if (!o.quiet)
      std::cerr << "tridem: stopped at step " << sim.step() << " (--stop-after); resume from "
                << checkpoint_path.string() << " with --resume\n";
    return;  // no run file: the temporaries are removed
  } catch (const dem::NonFiniteState& blow_up) {
    // The frames before the blow-up are kept, in a run file that says where and why it stops;
    // the checkpoint, if any, stays (the last good state). Exit status 3 (main.cpp).
    progress.finish();
    write_outputs(out, xdmf_out, data, o.output, [&](const fs::path& temp) {
      write_stopped_run_file(temp, data, sim, label, blow_up);
    });
    throw RunFailed(std::string(blow_up.what()) + "; wrote " + o.output.string() + " with " +
                    frames_kept(data) + " before it (complete = 0, stopped_at_step = " +
                    std::to_string(blow_up.step) + ")");
  }
  progress.finish();

  activity.emplace("writing " + o.output.string());
  fill_static(data, sim, label);
  data.complete = true;
  write_outputs(out, xdmf_out, data, o.output,
                [&](const fs::path& temp) { write_run_file(temp, data); });
  if (!o.keep_checkpoint) {
    std::error_code ignored;
    fs::remove(checkpoint_path, ignored);
  }
  if (!o.quiet) {
    std::cout << "wrote " << o.output.string() << ": " << data.particles << " discs, " << p.steps
              << " steps, " << sense_name(p.sense) << " fault, slip " << sim.slip() << ", "
              << sim.broken_bond_count() << " of " << sim.bond_count() << " bonds broken, "
              << data.frames.size() << " frames, gravity number " << sim.gravity_number() << "\n";
  }
}

void add_simulate_command(CLI::App& root) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* cmd = root.add_subcommand(
      "simulate", "Run the bonded-disc DEM of a blind basement fault (HDF5 run file)");
  add_simulate_options(*cmd, *options);
  cmd->callback([cmd, options] { run_simulate(*cmd, *options); });
}

}  // namespace tridem::app
