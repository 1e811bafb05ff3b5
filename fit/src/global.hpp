#pragma once
// Internal to fit/src: the global stage, NLopt's controlled random search (CRS2 with local
// mutation) over the scaled box.
#include <vector>

#include <ceres/loss_function.h>

#include "fit/problem.hpp"

namespace tridem::fit::detail {

struct GlobalStage {
  std::vector<Vector> starts;  // scaled: the best `options.starts` distinct evaluated points
  double best_rms = 0;         // rms of the best one on the stage's subsample
  long evaluations = 0;
};

// Runs `options.global_evaluations` objective evaluations (on `options.global_points`
// observations, `options.global_increments` increments, the plain misfit) from the reference
// values; starts are at least 0.1 apart (scaled max-norm) so that the polish starts from
// distinct basins.
[[nodiscard]] GlobalStage global_stage(const FitProblem& problem, const Scaling& scaling,
                                       const FitOptions& options, const ceres::LossFunction* loss);

}  // namespace tridem::fit::detail
