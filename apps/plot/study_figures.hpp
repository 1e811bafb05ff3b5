#pragma once
// Study figures for `tridem plot` (helper "sweep"): a sweep folder gives p/s against breaking
// strain and against dip (fit with one-sigma bars, and the tracked-tip p/s); a run file with
// --figure frames gives four frames stacked (paper figs 4-10); --figure vectors gives the
// incremental displacement vectors of a window with the best-fit trishear zone (fig. 11); a sweep
// folder with --figure calibration --x KEY gives the ensemble measures against KEY's value
// (plot/calibration_figure).
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>

namespace tridem::app {

struct StudyPlotOptions {
  std::string figure = "auto";  // auto | frames | vectors | calibration
  std::string x_key;            // calibration: the simulate key on the x axis (e.g. gravity)
  std::vector<std::string> series_keys;  // ps: the keys naming the series (empty: all that differ)
  std::string window;        // vectors: displacement window a_b (default: the first stored)
  double exaggeration = 10;  // vectors: drawn length = displacement * exaggeration (paper: 10)
  double grid = 2.0;         // vectors: averaging cell [length]
  std::string
      fit_file;  // vectors: velocity fit JSON (default: fit-velocity-<a_b>.json beside the run)
  double png_dpi = 300;  // frames, vectors: pixels per inch of a PNG (the report draws at 120)
  int width_px = 0;      // frames, vectors: a PNG this many pixels wide (0: png_dpi decides)
};

void add_study_plot_options(CLI::App& cmd, StudyPlotOptions& options);

// Draws the figure if `input` is a sweep folder or a study figure was asked for; returns false
// (nothing done) otherwise, so `tridem plot` carries on with its own plotters.
bool plot_study(const StudyPlotOptions& options, const std::filesystem::path& input,
                const std::filesystem::path& output);

}  // namespace tridem::app
