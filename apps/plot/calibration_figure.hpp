#pragma once
// The calibration figure of `tridem plot SWEEP_FOLDER --figure calibration --x KEY`
// (docs/sweep.md "Figures"): ensemble measures of the cases against the value of the simulate key
// KEY, one series per value of one more key that differs.
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "study/ensemble.hpp"
#include "study/folder.hpp"

namespace tridem::app {

// The cases of a calibration figure: a sweep folder's cases (seeds grouped as packings,
// study::group_seeds) that differ in the simulate key `x_key` and at most one more key, each
// with its value of both. Values come from each case's case.toml resolved as `tridem simulate`
// resolves it (a key left out has its default), the seed aside.
struct CalibrationCase {
  study::CaseRuns runs;
  double x = NAN;                // the case's value of x_key
  std::string series;            // its value of series_key, as written in TOML ("" without one)
  study::CaseEnsemble ensemble;  // its measured packings (measure_calibration)
};
struct Calibration {
  std::string x_key;             // as the cases' settings spell it ("breaking-strain")
  std::string series_key;        // the other key that differs, "" when only x_key does
  double dip_deg = NAN;          // the basement dip shared by every case (NaN when it differs)
  double cover_thickness = NAN;  // the cover thickness shared by every case (NaN when it differs)
  std::vector<CalibrationCase> cases;  // series in order of first appearance, x ascending within
};

// The physics settings of a run (key -> TOML value text) as `tridem simulate --config case.toml`
// resolves them (every key listed, defaults included; `resolution` only when refined), without
// its seed.
std::map<std::string, std::string> run_settings(const std::filesystem::path& run_dir);

// Throws InputError naming --x (value and rule) when x_key is empty, not a simulate key that
// changes results, not a number in every case, the same in every case, or when more than one
// other key differs too. `x_key` may spell '-' as '_' (breaking_strain, as the tables do).
Calibration calibration_cases(const std::filesystem::path& dir, const std::string& x_key);
// Measures every case's packings (study::measure_ensembles).
void measure_calibration(const std::filesystem::path& dir, Calibration& calibration);
// The calibration figure of measured cases (docs/sweep.md "Figures"); InputError naming the
// input when no case has a finished run.
void plot_calibration(const Calibration& calibration, const std::string& input,
                      const std::filesystem::path& output);

}  // namespace tridem::app
