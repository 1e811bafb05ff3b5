// `tridem simulate`: options resolved (config/simulate_config), assembly (cached) or checkpoint,
// dem::run with a sink that gathers the observers into a RunData, checkpoints, progress line; the
// run file and its XDMF sidecar are written under temporary names and renamed only when the run
// is complete.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "config/simulate_config.hpp"
#include "dem/observers.hpp"
#include "dem/run.hpp"
#include "dem/simulation.hpp"
#include "io/assembly_cache.hpp"
#include "io/run_file.hpp"
#include "version.hpp"

namespace tridem::app {

namespace {

namespace fs = std::filesystem;

// Thrown by the sink after the checkpoint at or past --stop-after (tests of resume).
struct StopRequested {};

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  return buf;
}

// One self-overwriting line on a terminal's stderr; silent when stderr is not a terminal.
class ProgressLine {
 public:
  ProgressLine(bool enabled, long first_step, long last_step)
      : enabled_(enabled), first_step_(first_step), last_step_(last_step),
        start_(std::chrono::steady_clock::now()) {}
  ~ProgressLine() { finish(); }

  void update(const dem::Simulation& sim) {
    if (!enabled_) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const long done = sim.step() - first_step_;
    const double rate = elapsed > 0 ? done / elapsed : 0.0;
    const double eta = rate > 0 ? (last_step_ - sim.step()) / rate : NAN;
    std::fprintf(stderr, "\r  step %ld/%ld (%.1f%%)  %.0f steps/s  slip %.3f  broken bonds %zu  ETA %s   ",
                 sim.step(), last_step_, 100.0 * sim.step() / last_step_, rate, sim.slip(),
                 sim.broken_bond_count(), format_duration(eta).c_str());
    std::fflush(stderr);
    shown_ = true;
  }
  void finish() {
    if (shown_) std::fputc('\n', stderr);
    shown_ = false;
  }

 private:
  bool enabled_;
  long first_step_, last_step_;
  std::chrono::steady_clock::time_point start_;
  bool shown_ = false;
};

// What the run file says about the run in the user's terms: the resolved config and the dip as
// given [deg] (dem::Params holds it in radians).
struct RunLabel {
  std::string config;
  double fault_dip_deg;
};

// Everything the file holds that is not an observer: root attributes, particles, bonds.
void fill_static(RunData& d, const dem::Simulation& sim, const RunLabel& label) {
  const dem::Params& p = sim.params();
  const dem::Geometry& g = sim.geometry();
  d.version = kRunFileVersion;
  d.config = label.config;
  d.units = kRunUnits;
  d.seed = p.seed;
  d.fault_dip_deg = label.fault_dip_deg;
  d.breaking_strain = p.breaking_strain;
  d.slip_per_step = p.slip_per_step;
  d.tip_x = g.tip_x;
  d.tip_y = g.tip_y;
  d.basement_top_y = g.basement_top_y;
  d.width = g.width;
  d.particles = sim.particle_count();
  d.steps = p.steps;
  d.mean_bonds_per_particle = sim.mean_bonds_per_particle();
  d.radius = sim.radii();
  d.mass = sim.masses();
  d.initial_position = sim.initial_positions();
  d.kind.clear();
  for (dem::Kind k : sim.kinds()) d.kind.push_back(static_cast<std::int8_t>(k));
  d.bed.clear();
  for (int b : sim.beds()) d.bed.push_back(b);
  const dem::Bonds bonds = sim.bonds();
  d.bond_i.assign(bonds.i.begin(), bonds.i.end());
  d.bond_j.assign(bonds.j.begin(), bonds.j.end());
  d.rest_length = bonds.rest_length;
  d.break_step.assign(bonds.break_step.begin(), bonds.break_step.end());
}

// Gathers every observer into `data` (which a checkpoint carries, so a resumed run writes the
// same file) and writes checkpoints.
class SimulateSink final : public dem::RunSink {
 public:
  SimulateSink(RunData& data, ProgressLine& progress, fs::path checkpoint_path, RunLabel label,
               std::uint64_t config_hash, long stop_after)
      : data_(data), progress_(progress), checkpoint_path_(std::move(checkpoint_path)), label_(std::move(label)),
        config_hash_(config_hash), stop_after_(stop_after) {}

  void on_frame(const dem::Simulation& sim) override {
    RunFrame f;
    f.step = sim.step();
    f.slip = sim.slip();
    f.time = sim.time();
    f.position = sim.positions();
    f.velocity = sim.velocities();
    f.hanging_wall_outline = points(sim.hanging_wall_outline());
    f.footwall_outline = points(sim.footwall_outline());
    const dem::Bonds bonds = sim.bonds();
    f.bond_intact.resize(bonds.break_step.size());
    for (std::size_t k = 0; k < bonds.break_step.size(); ++k) f.bond_intact[k] = bonds.break_step[k] < 0 ? 1 : 0;
    f.broken_bonds = static_cast<long>(sim.broken_bond_count());
    data_.frames[f.step] = std::move(f);

    // The surface profile and forelimb dip at every frame step (paper figs 4-7).
    const dem::SurfaceProfile profile = dem::surface_profile(sim);
    SurfaceSample s{profile.x, profile.y, dem::forelimb_dip_deg(profile)};
    data_.surface[sim.step()] = std::move(s);
  }
  void on_displacement(long a, long b, const Eigen::Matrix2Xd& d) override { data_.displacement[{a, b}] = d; }
  void on_tip(const dem::TipSample& t) override {
    data_.tip.step.push_back(t.step);
    data_.tip.slip.push_back(t.slip);
    data_.tip.x.push_back(t.x);
    data_.tip.y.push_back(t.y);
  }
  void on_progress(const dem::Simulation& sim) override { progress_.update(sim); }
  void on_checkpoint(const dem::Simulation& sim) override {
    Checkpoint c;
    c.data = data_;
    fill_static(c.data, sim, label_);  // a checkpoint is a readable partial run file
    c.data.complete = false;
    c.config_hash = config_hash_;
    c.step = sim.step();
    std::ostringstream state;
    sim.save_checkpoint(state);
    c.state = std::move(state).str();
    AtomicOutput out(checkpoint_path_, "--checkpoint");
    write_checkpoint(out.temp_path(), c);
    out.commit();
    if (stop_after_ > 0 && sim.step() >= stop_after_) throw StopRequested{};
  }

 private:
  static Eigen::Matrix2Xd points(const std::vector<Eigen::Vector2d>& outline) {
    Eigen::Matrix2Xd m(2, static_cast<Eigen::Index>(outline.size()));
    for (std::size_t k = 0; k < outline.size(); ++k) m.col(static_cast<Eigen::Index>(k)) = outline[k];
    return m;
  }

  RunData& data_;
  ProgressLine& progress_;
  fs::path checkpoint_path_;
  RunLabel label_;
  std::uint64_t config_hash_;
  long stop_after_;
};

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
  Checkpoint c = read_checkpoint(checkpoint_path, config_hash, "--resume");
  std::istringstream state(c.state);
  std::optional<dem::Simulation> sim;
  try {
    sim.emplace(dem::Simulation::load_checkpoint(state, p));
  } catch (const std::invalid_argument& e) {
    throw input_error("--resume", checkpoint_path.string(), std::string("unusable checkpoint: ") + e.what());
  }
  if (sim->step() != c.step) throw input_error("--resume", checkpoint_path.string(), "checkpoint step and DEM state disagree");
  data = std::move(c.data);
  return std::move(*sim);
}

void write_xdmf(const fs::path& path, const RunData& data, const fs::path& output) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write " + path.string());
  const std::string text = xdmf_text(data, output.filename().string());
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("cannot write " + path.string());
}

void run_simulate(CLI::App& cmd, SimulateOptions& o) {
  resolve_simulate_options(cmd, o);
  if (o.print_config) {
    std::cout << resolved_config_toml(o);
    return;
  }
  const dem::Params& p = o.input.params;
  const RunLabel label{resolved_config_toml(o), o.input.degrees.at("dip")};
  const std::uint64_t config_hash = fnv1a64(resolved_config_toml(o, true));
  const fs::path checkpoint_path = o.checkpoint_file.empty() ? fs::path(o.output.string() + ".ckpt") : o.checkpoint_file;

  AtomicOutput out(o.output, "-o");  // checks the directory before hours of work
  AtomicOutput xdmf_out(xdmf_path_for(o.output), "-o");
  if (o.checkpoint_every > 0) AtomicOutput probe(checkpoint_path, "--checkpoint");

  RunData data;
  dem::Simulation sim = start_simulation(o, checkpoint_path, config_hash, data);
  sim.set_threads(p.threads);
  ProgressLine progress(!o.quiet && ::isatty(STDERR_FILENO) == 1, sim.step(), p.steps);
  SimulateSink sink(data, progress, checkpoint_path, label, config_hash, o.stop_after);
  dem::RunSchedule schedule;
  schedule.checkpoint_every = o.checkpoint_every;
  schedule.progress_every = o.progress_every;
  try {
    dem::run(sim, schedule, sink);
  } catch (const StopRequested&) {
    progress.finish();
    if (!o.quiet)
      std::cerr << "tridem: stopped at step " << sim.step() << " (--stop-after); resume from "
                << checkpoint_path.string() << " with --resume\n";
    return;  // no run file: the temporaries are removed
  }
  progress.finish();

  fill_static(data, sim, label);
  data.complete = true;
  write_run_file(out.temp_path(), data);
  write_xdmf(xdmf_out.temp_path(), data, o.output);
  out.commit();
  xdmf_out.commit();
  if (!o.keep_checkpoint) {
    std::error_code ignored;
    fs::remove(checkpoint_path, ignored);
  }
  if (!o.quiet) {
    std::cout << "wrote " << o.output.string() << ": " << data.particles << " discs, " << p.steps << " steps, slip "
              << sim.slip() << ", " << sim.broken_bond_count() << " of " << sim.bond_count()
              << " bonds broken, " << data.frames.size() << " frames\n";
  }
}

}  // namespace

void add_simulate_command(CLI::App& root) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* cmd = root.add_subcommand("simulate", "Run the bonded-disc DEM of a blind basement fault (HDF5 run file)");
  add_simulate_options(*cmd, *options);
  cmd->callback([cmd, options] { run_simulate(*cmd, *options); });
}

}  // namespace tridem::app
