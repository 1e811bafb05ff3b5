#pragma once
// Study figures for `tridem plot` (helper "sweep"): a sweep folder gives p/s against breaking
// strain and against dip (fit with one-sigma bars, and the tracked-tip p/s); a run file with
// --figure frames gives four frames stacked (paper figs 4-10); --figure vectors gives the
// incremental displacement vectors of a window with the best-fit trishear zone (fig. 11); a sweep
// folder with --figure calibration --x KEY gives the ensemble measures against KEY's value.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "study/ensemble.hpp"
#include "study/folder.hpp"

namespace tridem::app {

struct StudyPlotOptions {
  std::string figure = "auto";  // auto | frames | vectors | calibration
  std::string x_key;            // calibration: the simulate key on the x axis (e.g. gravity)
  std::string window;           // vectors: displacement window a_b (default: the first stored)
  double exaggeration = 10;     // vectors: drawn length = displacement * exaggeration (paper: 10)
  double grid = 2.0;            // vectors: averaging cell [length]
  std::string fit_file;         // vectors: velocity fit JSON (default: fit-velocity-<a_b>.json beside the run)
};

// The cases of a calibration figure: a sweep folder's cases (seeds grouped as packings,
// study::group_seeds) that differ in the simulate key `x_key` and at most one more key, each
// with its value of both. Values come from each case's case.toml resolved as `tridem simulate`
// resolves it (a key left out has its default), the seed aside.
struct CalibrationCase {
  study::CaseRuns runs;
  double x = NAN;                 // the case's value of x_key
  std::string series;             // its value of series_key, as written in TOML ("" without one)
  study::CaseEnsemble ensemble;   // its measured packings (measure_calibration)
};
struct Calibration {
  std::string x_key;              // as the cases' settings spell it ("breaking-strain")
  std::string series_key;         // the other key that differs, "" when only x_key does
  double dip_deg = NAN;           // the basement dip shared by every case (NaN when it differs)
  double cover_thickness = NAN;   // the cover thickness shared by every case (NaN when it differs)
  std::vector<CalibrationCase> cases;  // series in order of first appearance, x ascending within
};

// Throws InputError naming --x (value and rule) when x_key is empty, not a simulate key that
// changes results, not a number in every case, the same in every case, or when more than one
// other key differs too. `x_key` may spell '-' as '_' (breaking_strain, as the tables do).
Calibration calibration_cases(const std::filesystem::path& dir, const std::string& x_key);
// Measures every case's packings (study::measure_ensembles).
void measure_calibration(const std::filesystem::path& dir, Calibration& calibration);
// The calibration figure of measured cases (docs/sweep.md "Figures"); InputError naming the
// input when no case has a finished run.
void plot_calibration(const Calibration& calibration, const std::string& input, const std::filesystem::path& output);

void add_study_plot_options(CLI::App& cmd, StudyPlotOptions& options);

// Draws the figure if `input` is a sweep folder or a study figure was asked for; returns false
// (nothing done) otherwise, so `tridem plot` carries on with its own plotters.
bool plot_study(const StudyPlotOptions& options, const std::filesystem::path& input,
                const std::filesystem::path& output);

}  // namespace tridem::app
