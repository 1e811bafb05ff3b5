// `tridem sweep`: the product of listed config values (command line or a study file), each case
// simulated and fitted by child processes of this executable, resumable, optionally spread over
// MPI ranks; then the study tables from whatever is finished. Reference: docs/sweep.md.
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "dem_config.hpp"
#include "study/cases.hpp"
#include "study/folder.hpp"
#include "study/measure.hpp"
#include "study/mpi.hpp"
#include "study/runner.hpp"

namespace tridem::app {

namespace {

namespace fs = std::filesystem;
using namespace study;

struct SweepOptions {
  // Axes with their own flags (comma lists); any other key through --vary key=a,b,c.
  std::string breaking_strain, dip, steps, particles, seed;
  std::vector<std::string> vary;
  std::vector<std::string> set;
  fs::path study_file;
  bool paper = false;
  fs::path output;
  int jobs = 0;             // 0: cores / MPI ranks on this node
  int threads = 0;          // 0: cores shared among the running cases
  long checkpoint_every = 100000;
  bool no_fit = false;
  std::vector<std::string> fit_args;
  MeasureOptions measure;
  bool list = false;
  bool tables_only = false;
  bool quiet = false;
};

fs::path paper_study_file() { return fs::path(TRIDEM_DATA_DIR) / "studies" / "paper.toml"; }

StudySpec build_spec(const SweepOptions& o) {
  StudySpec spec;
  if (o.paper && !o.study_file.empty()) throw input_error("--paper", "with --study", "give one study: --paper or --study FILE");
  if (o.paper) spec = read_study_file(paper_study_file());
  if (!o.study_file.empty()) spec = read_study_file(o.study_file);

  Product cli;
  auto add_axis = [&](const std::string& key, const std::string& list, const std::string& field) {
    if (list.empty()) return;
    Axis axis{key, {}};
    for (const std::string& v : split_values(list)) axis.values.push_back(canonical_value(v, field));
    cli.axes.push_back(std::move(axis));
  };
  add_axis("breaking-strain", o.breaking_strain, "--breaking-strain");
  add_axis("dip", o.dip, "--dip");
  add_axis("steps", o.steps, "--steps");
  add_axis("particles", o.particles, "--particles");
  add_axis("seed", o.seed, "--seed");
  for (const std::string& v : o.vary) {
    const auto eq = v.find('=');
    if (eq == std::string::npos) throw input_error("--vary", v, "expected key=v1,v2,... (a simulate config key)");
    const auto [key, first] = parse_assignment(v.substr(0, eq) + "=x", "--vary");
    (void)first;
    add_axis(key, v.substr(eq + 1), "--vary " + key);
  }
  if (!cli.axes.empty()) {
    // A key swept on the command line replaces the same key in the study file's products.
    for (Product& p : spec.products)
      for (const Axis& a : cli.axes)
        std::erase_if(p.axes, [&](const Axis& b) { return b.key == a.key; });
    if (spec.products.empty()) spec.products.push_back(std::move(cli));
    else
      for (Product& p : spec.products) p.axes.insert(p.axes.end(), cli.axes.begin(), cli.axes.end());
  }
  for (const Product& p : spec.products)
    for (const Axis& a : p.axes) spec.fixed.erase(a.key);  // a swept key is not also fixed
  // --set wins over a study file: over its top-level keys, and over a swept key (which becomes a
  // one-value axis, so the case names keep their shape).
  for (const std::string& s : o.set) {
    const auto [key, value] = parse_assignment(s, "--set");
    bool swept = false;
    for (Product& p : spec.products)
      for (Axis& a : p.axes)
        if (a.key == key) a.values = {value}, swept = true;
    if (!swept) spec.fixed[key] = value;
  }
  return spec;
}

// simulate's messages name the temporary config file; the user wrote --set / --vary / a study.
std::string tidy(std::string message, const fs::path& tmp) {
  const std::string name = tmp.string();
  for (auto at = message.find(name); at != std::string::npos; at = message.find(name))
    message.replace(at, name.size(), "the case's settings");
  return message;
}

// `tridem simulate`'s own resolution of the case's config (defaults, validation), in-process.
// Throws InputError naming the case.
SimulateOptions resolve_case(const Case& c) {
  const fs::path tmp = fs::temp_directory_path() / ("tridem-sweep-" + std::to_string(::getpid()) + "-case.toml");
  {
    std::ofstream out(tmp);
    out << case_config_toml(c);
  }
  try {
    CLI::App app;
    SimulateOptions o;
    add_simulate_options(app, o);
    app.parse("--config " + tmp.string() + " -o case.h5", false);
    apply_config_file(app, o.config_file);
    o.frames_given = app.count("--frames") > 0;
    o.windows_given = app.count("--windows") > 0;
    resolve_simulate_options(o);
    fs::remove(tmp);
    return o;
  } catch (const CLI::ParseError& e) {
    fs::remove(tmp);
    throw InputError("case " + c.name + ": " + tidy(e.what(), tmp));
  } catch (const std::invalid_argument& e) {
    fs::remove(tmp);
    throw InputError("case " + c.name + ": " + tidy(e.what(), tmp));
  }
}

// Unless the frames are set, every displacement window's start step is stored as a frame too:
// the velocity figure (Fig. 11) and the transition-zone measure need the positions at the
// window start. Returns the physics-only resolved config (the case's identity).
std::string complete_case(Case& c) {
  SimulateOptions o = resolve_case(c);
  if (c.settings.count("frames") == 0) {
    std::set<long> frames(o.params.frame_steps.begin(), o.params.frame_steps.end());
    const std::size_t before = frames.size();
    for (const auto& [a, b] : o.params.displacement_windows)
      if (a > 0) frames.insert(a);
    if (frames.size() != before) {
      std::string list = "[";
      for (long f : frames) list += (list.size() > 1 ? ", " : "") + std::to_string(f);
      c.settings["frames"] = list + "]";
      o = resolve_case(c);
    }
  }
  return resolved_config_toml(o, true);
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Creates the folder and every case directory with its case.toml; refuses (exit 2, before any
// run) a directory whose case.toml says other settings than this sweep's.
void prepare_folder(const SweepOptions& o, const std::vector<Case>& cases) {
  std::error_code ec;
  fs::create_directories(o.output, ec);
  if (!fs::is_directory(o.output)) throw input_error("-o", o.output.string(), "cannot create the sweep folder");
  for (const Case& c : cases) {
    const fs::path dir = o.output / c.name;
    const fs::path toml = dir / "case.toml";
    const std::string text = case_config_toml(c);
    if (fs::exists(toml)) {
      if (read_text(toml) != text)
        throw input_error("-o", dir.string(),
                          "this case directory was made with other settings (" + toml.string() +
                              "); use a new output folder or remove the case");
      continue;
    }
    fs::create_directories(dir, ec);
    write_text_file(toml, text);
  }
}

void run_sweep(SweepOptions& o) {
  if (o.output.empty()) throw input_error("-o", "\"\"", "the sweep folder is required");
  if (o.jobs < 0) throw input_error("--jobs", o.jobs, "must be >= 1 (0: the number of cores)");
  if (o.threads < 0) throw input_error("--threads", o.threads, "must be >= 1 (0: automatic)");
  if (o.checkpoint_every < 0) throw input_error("--checkpoint-every", o.checkpoint_every, "must be >= 0");
  if (!(o.measure.zone_threshold > 0)) throw input_error("--zone-threshold", o.measure.zone_threshold, "must be > 0");
  const auto start = std::chrono::steady_clock::now();

  const bool have_spec = o.paper || !o.study_file.empty() || !o.breaking_strain.empty() || !o.dip.empty() ||
                         !o.steps.empty() || !o.particles.empty() || !o.seed.empty() || !o.vary.empty();
  if (o.tables_only && !have_spec) {
    const FolderSummary s = write_folder_tables(o.output, {}, o.measure);
    if (!o.quiet) std::cout << "sweep: tables of " << s.finished << " finished of " << s.cases << " cases in " << o.output.string() << "\n";
    return;
  }

  std::vector<Case> expanded = expand(build_spec(o));
  // Identical physics under different names (e.g. a default value spelled out) run once.
  std::vector<Case> cases;
  std::set<std::string> resolved;
  for (Case& c : expanded)
    if (resolved.insert(complete_case(c)).second) cases.push_back(std::move(c));

  if (o.list) {
    for (const Case& c : cases) std::cout << c.name << "\n";
    return;
  }

  MpiWorld world;
  if (world.rank() == 0) prepare_folder(o, cases);
  world.barrier();

  long failed = 0;
  if (!o.tables_only) {
    const int cores = std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::size_t> mine;
    for (std::size_t i = 0; i < cases.size(); ++i)
      if (static_cast<int>(i % static_cast<std::size_t>(world.size())) == world.rank()) mine.push_back(i);
    RunnerOptions r;
    r.executable = fs::read_symlink("/proc/self/exe");
    r.output = o.output;
    const int share = std::max(1, cores / world.local_size());
    r.jobs = o.jobs > 0 ? o.jobs : share;
    const int running = std::max(1, std::min<int>(r.jobs, static_cast<int>(mine.size())));
    r.threads = o.threads > 0 ? o.threads : std::max(1, share / running);
    r.checkpoint_every = o.checkpoint_every;
    r.fit = !o.no_fit && fit_available(r.executable);
    if (!o.no_fit && !r.fit && world.rank() == 0 && !o.quiet)
      std::cerr << "sweep: note: this tridem has no `fit` command; fit columns will say n/a\n";
    r.fit_args = o.fit_args;
    r.quiet = o.quiet;
    for (const CaseOutcome& c : run_cases(cases, mine, r)) failed += c.finished ? 0 : 1;
  }
  failed = world.sum(failed);
  world.barrier();

  if (world.rank() == 0) {
    std::vector<std::string> names;
    for (const Case& c : cases) names.push_back(c.name);
    const FolderSummary s = write_folder_tables(o.output, names, o.measure);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!o.quiet)
      std::cout << "sweep: " << s.cases << " cases, " << s.finished << " with a complete run file, " << failed
                << " not finished; "
                << "tables in " << o.output.string() << " (" << static_cast<long>(wall + 0.5) << " s wall"
                << (world.active() ? ", " + std::to_string(world.size()) + " MPI ranks" : "") << ")\n";
  }
  if (failed > 0) throw std::runtime_error(std::to_string(failed) + " case(s) not finished; see their log.txt");
}

}  // namespace

void add_sweep_command(CLI::App& root) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd = root.add_subcommand("sweep", "Simulate and fit every case of a parameter study; write its tables");
  cmd->add_option("--breaking-strain", o->breaking_strain, "breaking strains to sweep (comma list)");
  cmd->add_option("--dip", o->dip, "basement fault dips to sweep [deg] (comma list)");
  cmd->add_option("--steps", o->steps, "run lengths to sweep (comma list)");
  cmd->add_option("--particles", o->particles, "disc counts to sweep (comma list)");
  cmd->add_option("--seed", o->seed, "assembly seeds to sweep (comma list)");
  cmd->add_option("--vary", o->vary, "any simulate key to sweep: key=v1,v2,... (repeatable)");
  cmd->add_option("--set", o->set, "a simulate key fixed for every case: key=value (repeatable)");
  cmd->add_option("--study", o->study_file, "study file (TOML, see docs/sweep.md)");
  cmd->add_flag("--paper", o->paper, "the paper's seven models (data/studies/paper.toml)");
  cmd->add_option("-o,--output", o->output, "sweep folder (one directory per case, tables)");
  cmd->add_option("-j,--jobs", o->jobs, "cases run side by side (0: cores, shared among MPI ranks on a node)")
      ->capture_default_str();
  cmd->add_option("--threads", o->threads, "threads of each simulation (0: cores / running cases)")->capture_default_str();
  cmd->add_option("--checkpoint-every", o->checkpoint_every, "simulate checkpoint interval [steps] (0: none)")
      ->capture_default_str();
  cmd->add_flag("--no-fit", o->no_fit, "simulate only; fit columns say n/a");
  cmd->add_option("--fit-arg", o->fit_args, "extra argument for every `tridem fit` (repeatable, e.g. --fit-arg=--robust=cauchy:0.5)")
      ->allow_extra_args(false);
  cmd->add_option("--zone-threshold", o->measure.zone_threshold, "deformed-zone width threshold [length]")
      ->capture_default_str();
  cmd->add_flag("--list", o->list, "print the case names and exit");
  cmd->add_flag("--tables-only", o->tables_only, "run nothing; rebuild the tables from the finished cases");
  cmd->add_flag("-q,--quiet", o->quiet, "no progress lines, no summary");
  cmd->callback([o] { run_sweep(*o); });
}

}  // namespace tridem::app
