#pragma once
// Runs the cases of a sweep as child processes of the same executable (`tridem simulate`, then
// `tridem fit` for the last frame and every displacement window), up to `jobs` cases at once.
// Every output is written atomically by the child, so a case directory holds either finished
// files or none; a case whose files are all there is not run again, and a simulate checkpoint
// left by a killed sweep is resumed.
#include <filesystem>
#include <string>
#include <vector>

#include "study/cases.hpp"
#include "study/estimators.hpp"

namespace tridem::app::study {

struct RunnerOptions {
  std::filesystem::path executable;   // the tridem binary (/proc/self/exe)
  std::filesystem::path output;       // sweep folder; case i lives in output / cases[i].name
  int jobs = 1;                       // cases run side by side
  int threads = 1;                    // --threads of each simulate
  long checkpoint_every = 100000;     // simulate --checkpoint-every (0: none)
  bool fit = true;                    // run the fits (false: DEM only)
  std::vector<std::string> fit_args;  // extra arguments for every `tridem fit`
  std::vector<Estimator> estimators = study::estimators();  // the p/s estimators fitted per run
  bool quiet = false;                                       // no per-case progress lines on stderr
};

struct CaseOutcome {
  std::string name;
  bool finished = false;      // run.h5 complete and every fit file present (when fitting)
  bool ran_simulate = false;  // this sweep ran (or resumed) the simulation
  int ran_fits = 0;           // fits run by this sweep
  std::string note;           // why it is not finished (failed step, lock held), "" if fine
  double seconds = 0;         // wall time spent on it by this sweep
};

// InputError (field -o) when another sweep (or a child it left) holds the lock of one of the
// cases in `output`: two sweeps on one folder would split its cases and write its tables twice.
void refuse_busy_folder(const std::filesystem::path& output, const std::vector<Case>& cases);

// True if <dir>/run.h5 is a complete run file (root attribute complete = 1).
bool run_file_complete(const std::filesystem::path& run_file);
// The stop_reason of a run file that stopped on a blow-up (root attribute stopped_at_step,
// docs/run-file.md "A run that blows up"); "" for any other file, or none.
std::string run_file_stop_reason(const std::filesystem::path& run_file);

// The fit files a finished case needs: fit.json, one per estimator of `chosen`, and
// fit-velocity-<a>_<b>.json per window stored in its run file (fit-growth.json for growth).
std::vector<std::filesystem::path> required_fit_files(const std::filesystem::path& case_dir,
                                                      const std::vector<Estimator>& chosen);

// True if `fit` is a subcommand of `executable` (it may not be built yet).
bool fit_available(const std::filesystem::path& executable);

// Runs cases[i] for every i in `mine` (an MPI rank's share, or all) with up to options.jobs at
// once; the case directories and their case.toml must exist. Returns one outcome per entry of
// `mine`, in that order.
std::vector<CaseOutcome> run_cases(const std::vector<Case>& cases,
                                   const std::vector<std::size_t>& mine,
                                   const RunnerOptions& options);

}  // namespace tridem::app::study
