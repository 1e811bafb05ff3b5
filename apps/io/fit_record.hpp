#pragma once
// One trishear fit as `tridem fit` stores it (docs/fit.md "Output"): the JSON of --json and
// -o fit.json, and the HDF5 group of -o fit.h5 (/fit) and of a run file (/fit/<name>). Both
// forms hold the same keys in the same shapes: the field table io/fit_schema.hpp declares every
// stored field once and drives the JSON writer and reader (io/fit_json.cpp) and the HDF5 writer
// and reader (io/fit_hdf5.cpp); `tridem fit` writes records, `tridem plot --figure fit|misfit`
// and the sweep read them. Values are in interface units: angles in degrees, lengths in model
// units. A new field is one member here plus one row in the table.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fit/fit.hpp"

namespace tridem::app {

namespace h5 {
class Group;
}

// One parameter (fit::Param order). Bounds and sigma belong to free parameters only.
struct FitParameter {
  double value = NAN;  // best fit (fixed: as given)
  bool free = false;
  double lower = NAN, upper = NAN;  // bounds
  double sigma = NAN;               // one-sigma; NaN when unavailable (JSON null)
};

// rms misfit over (ps, apex), the other parameters at the best fit: rms(i, j) at
// (ps[i], apex_deg[j]); empty when the fit made none.
struct FitMapRecord {
  std::vector<double> ps, apex_deg;
  Eigen::MatrixXd rms;  // [length]
  int points = 0;       // observations per node ...
  int stride = 1;       // ... every stride-th one of the fit's, from the first
  // The map's own minimum (fit::MisfitMap): p/s and apex re-fitted on the map's observations,
  // the other parameters at the best fit; best_fit_rms: the full-data best fit's rms on them.
  double minimum_ps = NAN, minimum_apex_deg = NAN, minimum_rms = NAN, best_fit_rms = NAN;
  bool minimum_converged = false;
};

// The p/s profile: p/s held at each node, the other free parameters re-fitted.
struct FitProfileRecord {
  std::vector<double> ps, rms, cost;
  std::vector<fit::Vector> refitted;  // per node: the values other than ps (re-fitted or held)
  std::vector<bool> converged;        // per node: its re-fit stopped on Ceres' tolerances
  std::vector<int> iterations;        // per node: Ceres iterations of its re-fit
  int points = 0;
  int stride = 1;  // observations 0, stride, 2 stride, ... of the fit's
  double seconds = NAN;
  bool restarted = false, improved = false;
};

// One distinct local minimum of the fit (fit::Minimum), angles in degrees.
struct FitMinimumRecord {
  double ps = NAN, apex_deg = NAN, tip_x = NAN, tip_y = NAN, slip = NAN;
  double rms = NAN;  // [length], all observations
  bool converged = false;
};

// Percentile summary of one parameter over the bootstrap's resamples (fit::BootstrapInterval).
struct FitIntervalRecord {
  double median = NAN;
  std::vector<double> ci68, ci95;  // [lo, hi]
};

// fit::BootstrapResult; resamples 0: no bootstrap was run (nothing stored).
struct FitBootstrapRecord {
  long resamples = 0;
  std::string method;
  long groups = 0;
  long seed = 0;
  FitIntervalRecord ps, apex_deg, slip;  // free ones only
  std::vector<double> ps_samples;        // each resample's p/s
  std::vector<double> basin_fraction;    // per entry of `minima`
  double seconds = NAN;
};

// `--observe horizons`: the pre-growth bed tops fitted (io/run_observe.hpp).
struct FitHorizonsRecord {
  int beds = 0, points = 0;
};

// `--robust <kind>:noise-floor`: the hanging wall's rigid-block scatter that set the loss scale
// (robust = <kind>:<kNoiseFloorScaleFactor x sigma>); sigma NaN when none was measured.
struct FitNoiseFloorRecord {
  double sigma = NAN, sigma_x = NAN, sigma_y = NAN;  // [length]
  long discs = 0;
  std::string region;  // the block's rule
};

struct FitRecord {
  bool present = false;  // not stored: false for no fit (e.g. a case's missing fit file)
  std::array<FitParameter, fit::kParamCount> param{};
  std::vector<std::string> at_bound;  // fit::param_name of the free parameters on a bound
  std::string mode = "pairs";         // pairs | traces | velocity
  std::string input;                  // what was fitted (file, frames)
  std::string robust;                 // the robust loss (fit::to_string)
  double rms = NAN, robust_cost = NAN;
  double rms_plain = NAN;  // rms without the fault blend (fit::FitResult::rms_plain)
  int n_obs = 0;
  long evaluations = 0;
  bool covariance_ok = false;
  int starts_polished = 0;
  bool converged = false;   // the final polish stopped on Ceres' tolerances (no sigma,
                            // profile restart or statement rests on an unconverged fit)
  std::string termination;  // Ceres' message for the final polish
  int iterations = 0;       // Ceres iterations of the final polish
  double seconds = NAN, global_seconds = NAN, polish_seconds = NAN, map_seconds = NAN;
  std::optional<long> frame;  // run-file mode: the fitted frame (multi-frame: the last)
  std::vector<long> frames;   // run-file mode: every fitted frame, ascending
  FitMapRecord map;
  FitProfileRecord profile;
  bool map_restarted = false, map_improved = false;  // fit::FitResult
  std::vector<FitMinimumRecord> minima;              // sorted by cost, first the fit's own
  bool ambiguous = false;
  double second_minimum_rms_ratio = NAN;
  FitBootstrapRecord bootstrap;
  std::string observe;  // run-file frame fits: discs | horizons (empty for other inputs)
  FitHorizonsRecord horizons;
  FitNoiseFloorRecord noise_floor;
  std::string version;
  std::string source;  // not stored: the file (and group) it was read from

  [[nodiscard]] double value(fit::Param p) const { return param[p].value; }
  // Whether the free parameter p sits on a bound (its name is in at_bound).
  [[nodiscard]] bool on_bound(fit::Param p) const {
    return std::find(at_bound.begin(), at_bound.end(), fit::param_name(p)) != at_bound.end();
  }
  [[nodiscard]] double sigma(fit::Param p) const { return param[p].sigma; }
};

// The record of a finished fit of `problem`: `input` describes the data, `frames` the run-file
// frames fitted together (empty otherwise; `frame` becomes the last).
FitRecord make_fit_record(const fit::FitProblem& problem, const fit::FitOptions& options,
                          const fit::FitResult& result, const std::string& input,
                          const std::vector<long>& frames);

// The bootstrap's summary (fit::bootstrap of the fit the record holds) into the record.
void add_bootstrap(FitRecord& record, const fit::BootstrapResult& bootstrap);

// Physical values as the library takes them (angles in radians), for drawing a stored fit.
fit::Vector model_values(const FitRecord& record);
// The record's misfit map with the apex in radians (fit::MisfitMap's unit).
fit::MisfitMap model_map(const FitRecord& record);

// JSON text (indent 2), as printed by --json.
std::string fit_json(const FitRecord& record);
// Reads a fit JSON; InputError naming `field` when the file is missing, not JSON, not an object,
// lacks one of ps, apex_deg, tip_x, tip_y, slip, fault_deg (s defaults to 1, numbers to NaN,
// everything else to empty), holds a key of the wrong shape, or a map or profile whose sizes
// disagree.
FitRecord read_fit_json(const std::filesystem::path& path, const std::string& field);

// ---- files (io/fit_files.cpp) -----------------------------------------------------------------
// The file's fit group `group` (e.g. "fit/1056000", or "fit" of -o fit.h5: the groups that
// write_fit_file and store_fit_in_run_file write); nullopt when there is no such group.
// InputError naming `field` when the file is missing, not HDF5 or damaged (checksums), or the
// group lacks a parameter, holds a field of the wrong shape or a map or profile whose sizes
// disagree, or is in the layout written before the field table (the message says to rerun
// tridem fit).
std::optional<FitRecord> read_fit_group(const std::filesystem::path& file, const std::string& group,
                                        const std::string& field = "run file");
// The run file's fit of frame `step`: /fit/<step>, else a multi-frame /fit/frames_<a>_..._<b>
// that includes `step`; nullopt when there is neither. Opens the file once.
std::optional<FitRecord> read_frame_fit(const std::filesystem::path& run_file, long step,
                                        const std::string& field = "run file");
// The same in a run file already open (RunReader::file()).
std::optional<FitRecord> read_frame_fit(const h5::Group& run_file, long step,
                                        const std::string& field = "run file");

// -o fit.json | fit.h5 (group /fit), written through AtomicOutput.
void write_fit_file(const std::filesystem::path& path, const FitRecord& record);
// Before a fit that stores its record: the run file, if it exists, must be writable (InputError
// naming `field`), since the record is written into it in place.
void check_fit_store_target(const std::filesystem::path& run_file, const std::string& field);
// /fit/<name> in the run file (replaced if present), written in place: the file is opened for
// writing once and never copied. The record is written complete under the staging name
// /fit/.incomplete-<name> and flushed, and only then renamed to /fit/<name> (an old record of
// that name unlinked just before), so /fit/<name> never names a half-written record; no dataset
// of the run is rewritten (docs/fit.md "Output" says what a crash can leave).
// `before_rename` runs between the two steps (a test stops a store there).
void store_fit_in_run_file(const std::filesystem::path& run_file, const std::string& name,
                           const FitRecord& record,
                           const std::function<void()>& before_rename = {});

// The terminal summary of `tridem fit`: one line per parameter, rms, evaluations, timings, the
// warnings (not converged, parameters on a bound, one frame's p/s-tip trade-off) and the p/s
// profile.
void print_fit_summary(std::ostream& out, const FitRecord& record);

}  // namespace tridem::app
