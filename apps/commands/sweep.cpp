// `tridem sweep`: the product of listed config values (command line or a study file), each case
// simulated and fitted by child processes of this executable, resumable, optionally spread over
// MPI ranks; then the study tables from whatever is finished. Reference: docs/sweep.md.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>
#include <thread>

#include "commands/commands.hpp"
#include "common/activity.hpp"
#include "common/errors.hpp"
#include "common/signals.hpp"
#include "config/dem_params.hpp"
#include "study/cases.hpp"
#include "study/folder.hpp"
#include "study/measure.hpp"
#include "study/mpi.hpp"
#include "study/runner.hpp"

namespace tridem::app {

namespace {

namespace fs = std::filesystem;
using namespace study;

// Keys with their own sweep flag (a comma list each), in the order their axes are added; any
// other key through --vary key=a,b,c.
const char* const kAxisKeys[] = {"breaking-strain", "dip", "sense", "steps", "particles", "seed"};

struct SweepOptions {
  std::vector<std::pair<std::string, std::string>> lists;  // kAxisKeys -> comma list
  std::vector<std::string> vary;
  std::vector<std::string> set;
  fs::path study_file;
  bool paper = false;
  int packings = 0;  // 0: the study file's, else 1
  fs::path output;
  int jobs = 0;     // 0: cores / MPI ranks on this node
  int threads = 0;  // 0: cores shared among the running cases
  long checkpoint_every = 100000;
  bool no_fit = false;
  std::vector<std::string> fit_args;
  std::string estimators = "all";  // study/estimators.hpp: `ls` always, then these
  MeasureOptions measure;
  bool list = false;
  bool tables_only = false;
  bool quiet = false;
};

fs::path paper_study_file() {
  return fs::path(TRIDEM_DATA_DIR) / "studies" / "paper.toml";
}

StudyRequest study_request(const SweepOptions& o) {
  if (o.paper && !o.study_file.empty())
    throw input_error("--paper", "with --study", "give one study: --paper or --study FILE");
  if (o.packings < 0) throw input_error("--packings", o.packings, "must be >= 1");
  return StudyRequest{o.paper ? paper_study_file() : o.study_file, o.lists, o.vary, o.set,
                      o.packings};
}

void run_sweep(SweepOptions& o) {
  if (o.output.empty()) throw input_error("-o", "\"\"", "the sweep folder is required");
  if (o.jobs < 0) throw input_error("--jobs", o.jobs, "must be >= 1 (0: the number of cores)");
  if (o.threads < 0) throw input_error("--threads", o.threads, "must be >= 1 (0: automatic)");
  if (o.checkpoint_every < 0)
    throw input_error("--checkpoint-every", o.checkpoint_every, "must be >= 0");
  if (!(o.measure.zone_threshold > 0))
    throw input_error("--zone-threshold", o.measure.zone_threshold, "must be > 0");
  const std::vector<Estimator> estimators = select_estimators(o.estimators, "--estimators");
  const auto start = std::chrono::steady_clock::now();

  const bool have_spec =
      o.paper || !o.study_file.empty() || !o.vary.empty() ||
      std::any_of(o.lists.begin(), o.lists.end(), [](const auto& l) { return !l.second.empty(); });
  if (o.tables_only && !have_spec) {
    const FolderSummary s = write_folder_tables(o.output, {}, o.measure);
    if (!o.quiet)
      std::cout << "sweep: tables of " << s.finished << " finished of " << s.cases << " cases ("
                << s.finished_runs << " of " << s.runs << " runs) in " << o.output.string() << "\n";
    return;
  }

  const StudySpec spec = build_study(study_request(o));
  const int packings = std::max(1, spec.packings);
  const std::vector<Case> cases = distinct_cases(expand(spec));

  if (o.list) {
    for (const Case& c : cases) std::cout << c.name << "\n";
    return;
  }
  // Every packing of every case is a run of its own (whole runs per MPI rank).
  const std::vector<Case> runs = packing_runs(cases, packings);

  MpiWorld world;
  if (world.rank() == 0) {
    refuse_busy_folder(o.output, runs);
    prepare_folder(o.output, runs);
  }
  world.barrier();

  long failed = 0, finished = 0;
  // SIGINT, SIGTERM: the running cases' simulations checkpoint (their children have the signal
  // passed on), no case or fit starts; the finished cases stay; exit 130 or 143 before the tables.
  const StopSignals signals;
  if (!o.tables_only) {
    const Activity activity("running the sweep's cases in " + o.output.string());
    const int cores = std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::size_t> mine;
    for (std::size_t i = 0; i < runs.size(); ++i)
      if (static_cast<int>(i % static_cast<std::size_t>(world.size())) == world.rank())
        mine.push_back(i);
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
    r.estimators = estimators;
    r.quiet = o.quiet;
    for (const CaseOutcome& c : run_cases(runs, mine, r)) {
      failed += c.finished ? 0 : 1;
      finished += c.finished ? 1 : 0;
    }
  }
  if (const int signal = stop_signal(); signal != 0 && !world.active())
    throw Interrupted(signal, "sweep interrupted by " + signal_name(signal) + ": " +
                                  std::to_string(finished) + " of " + std::to_string(runs.size()) +
                                  " runs finished and kept, the running simulations "
                                  "checkpointed, no tables written; the same command resumes");
  failed = world.sum(failed);
  world.barrier();
  const Activity activity("writing the tables of " + o.output.string());

  if (world.rank() == 0) {
    const FolderSummary s = write_folder_tables(o.output, case_runs(cases, packings), o.measure);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!o.quiet)
      std::cout << "sweep: " << s.cases << " cases, " << runs.size() << " runs ("
                << (std::all_of(cases.begin(), cases.end(),
                                [](const Case& c) { return c.packings == 0; })
                        ? std::to_string(packings) + " packing(s) each"
                        : std::string("packings per section"))
                << "), " << s.finished_runs << " runs with a complete run file, " << failed
                << " not finished; "
                << "tables in " << o.output.string() << " (" << static_cast<long>(wall + 0.5)
                << " s wall"
                << (world.active() ? ", " + std::to_string(world.size()) + " MPI ranks" : "")
                << ")\n";
  }
  if (failed > 0)
    throw std::runtime_error(std::to_string(failed) + " case(s) not finished; see their log.txt");
}

}  // namespace

void add_sweep_command(CLI::App& root) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd = root.add_subcommand(
      "sweep", "Simulate and fit every case of a parameter study; write its tables");
  for (const char* key : kAxisKeys) o->lists.emplace_back(key, "");
  for (auto& [key, list] : o->lists)
    cmd->add_option("--" + key, list, "values to sweep, comma list: " + param_help(key));
  cmd->add_option("--vary", o->vary, "any simulate key to sweep: key=v1,v2,... (repeatable)");
  cmd->add_option("--set", o->set, "a simulate key fixed for every case: key=value (repeatable)");
  cmd->add_option("--study", o->study_file, "study file (TOML, see docs/sweep.md)");
  cmd->add_flag("--paper", o->paper,
                "the paper's seven models, 10 packings each on assembly seeds 4-13 "
                "(data/studies/paper.toml)");
  cmd->add_option("--packings", o->packings,
                  "independent packings per case (assembly seeds: the case's seed + 0 ... N-1; "
                  "default: the study "
                  "file's `packings`, else 1)");
  cmd->add_option("-o,--output", o->output, "sweep folder (one directory per case, tables)");
  cmd->add_option("-j,--jobs", o->jobs,
                  "cases run side by side (0: cores, shared among MPI ranks on a node)")
      ->capture_default_str();
  cmd->add_option("--threads", o->threads, "threads of each simulation (0: cores / running cases)")
      ->capture_default_str();
  cmd->add_option("--checkpoint-every", o->checkpoint_every,
                  "simulate checkpoint interval [steps] (0: none)")
      ->capture_default_str();
  cmd->add_flag("--no-fit", o->no_fit, "simulate only; fit columns say n/a");
  cmd->add_option(
         "--fit-arg", o->fit_args,
         "extra argument for every `tridem fit` (repeatable, e.g. --fit-arg=--robust=cauchy:0.5)")
      ->allow_extra_args(false);
  cmd->add_option("--estimators", o->estimators,
                  "p/s estimators fitted per run, comma list of ls, robust, horizons, ls-every, "
                  "ls-early, or all (ls and robust always run; docs/sweep.md \"Estimators\")")
      ->capture_default_str();
  cmd->add_option("--zone-threshold", o->measure.zone_threshold,
                  "deformed-zone width threshold [length]")
      ->capture_default_str();
  cmd->add_flag("--list", o->list, "print the case names and exit");
  cmd->add_flag("--tables-only", o->tables_only,
                "run nothing; rebuild the tables from the finished cases");
  cmd->add_flag("-q,--quiet", o->quiet, "no progress lines, no summary");
  cmd->callback([o] { run_sweep(*o); });
}

}  // namespace tridem::app
