// `tridem bench`: times the standard model's loop, dem::run with bond breaking and every
// observer on (the sink of `tridem simulate`: frames, a displacement window, fault-tip samples,
// surface profiles), and prints particle-steps per second. The assembly comes from the cache (built
// once if absent); the construction of the bonded model is not timed. On request it also reports
// the model
// (--stats: deposition, bonds, welding, critical step) and the cover's gravitational compaction
// (--compaction: dem::compaction after a run with the basement at rest), the measurements
// docs/dem.md quotes. --config takes the model of a `tridem simulate` config ([[layer]] tables
// included; its run length, threads and schedule are bench's own).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <vector>

#include <sys/resource.h>

#include <nlohmann/json.hpp>

#include "commands/commands.hpp"
#include "common/errors.hpp"
#include "common/progress.hpp"
#include "config/dem_params.hpp"
#include "config/simulate_config.hpp"
#include "dem/assembly.hpp"
#include "dem/measures.hpp"
#include "dem/run.hpp"
#include "dem/simulation.hpp"
#include "io/assembly_cache.hpp"
#include "io/run_recorder.hpp"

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
  std::filesystem::path config_file;  // --config: a simulate config's model
  std::vector<LayerSetting> layers;   // its [[layer]] tables
  int repeats = 1;
  int tile = 1;
  long warmup = 0;
  long compaction_steps = 0;
  bool stats = false;
  bool json = false;
  std::string assembly_cache;
};

// Peak resident set size of this process so far [MB] (Linux reports ru_maxrss in KiB).
double peak_resident_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// --stats: the assembly is deposited afresh (not from the cache) so that its deposition can be
// reported.
dem::Assembly deposit_and_report(const dem::Params& p) {
  dem::AssemblyStats st;
  const auto start = std::chrono::steady_clock::now();
  dem::Assembly a = dem::build_assembly(p, &st);
  std::printf(
      "assembly: %d discs, width %.3f, cover level %.3f (first deposition: width %.3f, level "
      "%.3f), "
      "highest disc top %.3f, packing fraction %.4f; deposited in %ld settle + %ld relax steps, "
      "%.2f s "
      "(not cached)\n",
      static_cast<int>(a.radius.size()), a.width, st.level, st.first_width, st.first_level,
      a.thickness, st.packing_fraction, st.settle_steps, st.relax_steps, seconds_since(start));
  return a;
}

void report_model(const dem::Simulation& sim) {
  const std::vector<dem::Kind> kinds = sim.kinds();
  const long welded =
      std::count_if(kinds.begin(), kinds.end(), [](dem::Kind k) { return k != dem::Kind::free; });
  const dem::Params& p = sim.params();
  std::printf(
      "bonds: %zu, mean %.3f per disc, at most %d on one disc; welded discs %ld; critical dt %.4f "
      "(dt %.4f = %.2f of it; refused above dt_safety %.2f); gravity number %.3f\n",
      sim.bond_count(), sim.mean_bonds_per_particle(), sim.max_coordination(), welded,
      sim.critical_dt(), p.dt, p.dt / sim.critical_dt(), p.dt_safety, sim.gravity_number());
}

// --compaction: the bonded model with the basement at rest (no slip) run for `steps` steps.
void report_compaction(const dem::Params& params, const dem::Assembly& assembly, long steps) {
  dem::Params p = params;
  p.slip_per_step = 0;
  dem::Simulation sim(p, assembly);
  sim.advance(steps);
  const dem::Compaction c =
      dem::compaction(sim.initial_positions(), sim.positions(), sim.bonds(), assembly.thickness);
  std::printf(
      "compaction after %ld steps (basement at rest, g = %g): the top settles %.5f = column strain "
      "%.5f; "
      "%zu bonds broke; max free speed %.3g\n",
      steps, p.gravity, c.top_settlement, c.column_strain, sim.broken_bond_count(),
      sim.max_free_speed());
  for (const dem::CompactionLayer& l : c.layers)
    std::printf("  layer %4.0f-%4.0f: near-vertical bond strain %.5f (%d bonds)\n", l.y_bottom,
                l.y_top, l.strain, l.bonds);
}

void run_bench(CLI::App& cmd, BenchOptions& o) {
  if (!o.config_file.empty()) apply_model_config(cmd, o.layers, o.config_file);
  if (o.input.params.threads <= 0)
    throw input_error("--threads", o.input.params.threads, "must be > 0");
  check_param_input(o.input);
  resolve_layers(cmd, o.input, o.layers);
  // --steps and the model are given at resolution 1, like simulate's (docs/dem.md "Resolution").
  dem::Params standard = o.input.params;
  standard.resolution = 1.0;
  dem::Params p = refined_params(standard, o.input.params.resolution);
  if (o.repeats <= 0) throw input_error("--repeats", o.repeats, "must be > 0");
  if (o.compaction_steps < 0) throw input_error("--compaction", o.compaction_steps, "must be >= 0");
  if (o.tile < 1 || o.tile > 1024) throw input_error("--tile", o.tile, "must be in [1, 1024]");
  if (o.tile > 1 && o.stats)
    throw input_error("--tile", o.tile, "cannot be combined with --stats (a deposition)");
  if (o.warmup < 0) throw input_error("--warmup", o.warmup, "must be >= 0");
  if (o.warmup > std::numeric_limits<long>::max() - p.steps)
    throw input_error("--warmup", o.warmup,
                      "must leave warmup + steps representable (<= " +
                          std::to_string(std::numeric_limits<long>::max() - p.steps) + ")");
  // The timed steps follow the warm-up: the run goes on to warmup + steps, its events among the
  // timed steps.
  const long timed = p.steps, w = o.warmup;
  p.steps = w + timed;
  p.frame_steps = {w + std::max(1L, timed / 2), w + timed};
  p.displacement_windows = {{w + timed / 4, w + std::max(timed / 4 + 1, timed / 2)}};
  validate_params(p);
  as_flag_error([&] { dem::check_gravity_load(p); });

  const dem::Assembly assembly =
      o.stats ? deposit_and_report(p)
              : dem::tiled_assembly(load_or_build_assembly(p, {o.assembly_cache, o.json}), o.tile);
  dem::Simulation model(p, assembly);
  if (o.stats) report_model(model);
  model.advance(
      w);  // not timed: e.g. the start-up rebuilds of a settled cover under the bonded model
  const long rebuilds_before = model.neighbour_rebuilds();
  if (o.compaction_steps > 0) report_compaction(p, assembly, o.compaction_steps);

  // The sink and schedule of `tridem simulate` (its default progress interval; the progress line
  // off, as when stderr is not a terminal; no checkpoints), so the observers cost what they cost
  // in a real run; only the writing of the run file at the end is left out.
  dem::RunSchedule schedule;
  schedule.checkpoint_every = 0;
  schedule.progress_every = 10000;
  std::vector<double> seconds;
  std::size_t broken = 0;
  long rebuilds = 0;
  for (int r = 0; r < o.repeats; ++r) {
    dem::Simulation sim(model);
    RunData data;
    ProgressLine progress(false, 0, p.steps);
    RunRecorder sink(data, progress, {}, RunLabel{}, 0, 0);
    const auto start = std::chrono::steady_clock::now();
    dem::run(sim, schedule, sink);
    seconds.push_back(seconds_since(start));
    broken = sim.broken_bond_count();
    rebuilds = sim.neighbour_rebuilds() - rebuilds_before;
  }
  std::sort(seconds.begin(), seconds.end());
  const double best = seconds.front();
  const double rate =
      static_cast<double>(model.particle_count()) * static_cast<double>(timed) / best;

  if (o.json) {
    nlohmann::ordered_json j;  // keys in the documented order
    j["particles"] = model.particle_count();
    j["steps"] = timed;
    j["threads"] = p.threads;
    j["seconds"] = best;
    j["particle_steps_per_s"] = rate;
    j["peak_resident_mb"] = peak_resident_mb();
    j["tile"] = o.tile;
    j["warmup"] = w;
    j["rebuilds"] = rebuilds;
    j["layers"] = p.layers.size();
    std::cout << j.dump() << '\n';
  } else {
    std::cout << model.particle_count() << " particles x " << timed << " steps on " << p.threads
              << " thread(s): " << best << " s, " << rate
              << " particle-steps/s (bond breaking and observers on; "
              << "wall clock, ";
    if (o.repeats == 1)
      std::cout << "one run";
    else
      std::cout << "best of " << o.repeats << " runs, median " << seconds[seconds.size() / 2]
                << " s";
    std::cout << "; " << broken << " bonds broke; " << rebuilds << " neighbour-list rebuilds";
    if (w > 0) std::cout << " after " << w << " untimed warm-up steps";
    if (!p.layers.empty()) std::cout << "; " << p.layers.size() << " layers";
    std::cout << "; peak resident " << peak_resident_mb() << " MB)\n";
  }
}

}  // namespace

void add_bench_command(CLI::App& root) {
  auto options = std::make_shared<BenchOptions>();
  CLI::App* cmd = root.add_subcommand(
      "bench", "Time the standard DEM model's loop (particle-steps per second)");
  // The physics flags of `tridem simulate` (--steps: steps to time, --threads: OpenMP threads).
  cmd->add_option(
         "--config", options->config_file,
         "a tridem simulate config: its model (every physics key, [[layer]] tables, base configs) "
         "where "
         "the command line leaves it; its steps, threads, frames, windows and files are not used")
      ->configurable(false)
      ->check(CLI::ExistingFile);
  add_param_options(*cmd, options->input, false);
  add_interface_strain_option(*cmd, options->input);
  cmd->add_option("--assembly-cache", options->assembly_cache,
                  "assembly cache directory (none: off)");
  cmd->add_option("--tile", options->tile,
                  "time K copies of the assembly side by side in width (K x --particles discs, the "
                  "same cover "
                  "geometry without a new deposition: the scaling benchmark)")
      ->capture_default_str();
  cmd->add_option(
         "--warmup", options->warmup,
         "advance the model this many steps before timing (not timed; the timed --steps follow): "
         "steady-state cost without the start-up rebuilds of a settled cover")
      ->capture_default_str();
  cmd->add_option("--repeats", options->repeats,
                  "timed runs from the same model; report the best and the median")
      ->capture_default_str();
  auto* stats = cmd->add_flag(
      "--stats", options->stats,
      "also report the model: deposition (the assembly is built afresh, not cached), bonds, "
      "welded discs, critical time step");
  auto* compaction =
      cmd->add_option(
             "--compaction", options->compaction_steps,
             "also run the bonded model this many steps with the basement at rest and report its "
             "gravitational compaction: near-vertical bond strain per 5-unit layer, column strain "
             "(0: off)")
          ->capture_default_str();
  cmd->add_flag("--json", options->json,
                "print {particles, steps, threads, seconds, particle_steps_per_s, "
                "peak_resident_mb, tile, warmup, rebuilds, layers} as JSON")
      ->excludes(stats)
      ->excludes(compaction);
  cmd->callback([options, cmd] { run_bench(*cmd, *options); });
}

}  // namespace tridem::app
