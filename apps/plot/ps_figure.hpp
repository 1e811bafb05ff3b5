#pragma once
// The p/s figure of `tridem plot SWEEP_FOLDER --figure ps --x X [--series KEYS]` (docs/sweep.md
// "Figures"): the study estimator's p/s of every case (mean over its packings, 95 % t interval)
// against X, one series per value of the other keys that differ (the resolution ladder: p/s
// against breaking strain, one series per k; the calibrations: p/s against the gravity number G,
// one series per calibration). Also writes <output without extension>.csv, the points drawn, and
// <output without extension>-trend.csv: per series (and pooled), the OLS slope of the packings'
// p/s against x (log10 x on a log axis) with its 95 % t interval and p, and the one-sided
// Jonckheere-Terpstra p of p/s increasing with x; with two series or more also
// <output without extension>-collapse.csv: do the series collapse onto one line of p/s against x
// (the analysis of covariance of verdicts/ancova.hpp: the common slope, each series' offset from
// the first with its 95 % t interval, and the F tests of the offsets and of a line per series).
#include <filesystem>
#include <string>
#include <vector>

namespace tridem::app {

// X: a simulate key that differs between the cases (its value), or a table column
// (docs/sweep.md, e.g. gravity_number: the mean over the case's packings). series_keys: the keys
// naming the series (empty: every key that differs, X aside). InputError naming --x / --series
// for a key or column that is not there, and naming the input when no case is finished.
void plot_ps_figure(const std::filesystem::path& dir, const std::string& x,
                    const std::vector<std::string>& series_keys,
                    const std::filesystem::path& output);

}  // namespace tridem::app
