#pragma once
// The estimator tables (docs/sweep.md "Estimators"): p/s of every estimator of
// study/estimators.hpp side by side. estimators.csv: one row per case and estimator (the mean over
// the packings with its t interval, the runs' bootstrap intervals, how many runs are ambiguous);
// estimator-runs.csv: one row per run and estimator (the fit, its bootstrap, its minima);
// estimators.md: the answer first (p/s against cover strength and dip per estimator, with 95 %
// intervals), then the trend of p/s with cover strength per estimator. Pure functions of the
// measures.
#include <string>
#include <vector>

#include "study/ensemble.hpp"

namespace tridem::app::study {

std::string estimators_csv(const std::vector<CaseEnsemble>& cases);
std::string estimator_runs_csv(const std::vector<CaseEnsemble>& cases);
std::string estimators_markdown(const std::vector<CaseEnsemble>& cases);

}  // namespace tridem::app::study
