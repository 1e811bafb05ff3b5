#pragma once
// A sweep folder's study figure (`tridem plot FOLDER`, docs/sweep.md "Figures"): p/s against
// breaking strain (cases at dip 45, or a normal-fault study's most frequent dip) and against dip
// (cases at 0.05). Its points are also the report's first table (apps/report), so both show
// the same numbers.
#include <filesystem>
#include <string>
#include <vector>

#include "plot/chart.hpp"
#include "study/ensemble.hpp"

namespace tridem::app {

// One panel: per case a point of each series at the case's x (breaking strain or dip), the mean
// over its packings with the 95 % t interval of the mean (n - 1 df) as lo/hi; with one packing
// the history fit's p/s-profile range (fitted), the study estimator's bootstrap 95 % interval,
// and no bar (tracked tip, front).
struct SweepPsPanel {
  std::string title, x_label;
  double x_min, x_max;
  plot::Series estimator;  // the study estimator (study::kStudyEstimator), converged fits
  plot::Series fitted;     // the least-squares history fit (else the last-frame fit)
  plot::Series tracked;    // the tracked DEM fault tip's p/s
  plot::Series front;      // the broken-bond front's p/s
};
struct SweepPs {
  SweepPsPanel strength, dip;
  double y_max = 3.5;  // the panels' shared p/s axis
};

// The panels of the ensembles (study::measure_ensembles); an InputError naming `folder` when no
// case has finished.
SweepPs sweep_ps(const std::vector<study::CaseEnsemble>& cases, const std::string& folder);

// The two panels side by side with their legend (PNG at 300 dpi, SVG or PDF by extension).
void write_sweep_ps_figure(const SweepPs& ps, const std::filesystem::path& output);

}  // namespace tridem::app
