#pragma once
// Internal to fit/src: what the fit reports beyond its best point, the p/s profile and the
// (ps, apex) misfit map.
#include <ceres/loss_function.h>

#include "fit/problem.hpp"

namespace tridem::fit::detail {

// p/s held at each node over its bounds, the other free parameters re-fitted to convergence on
// `options.profile_points` observations, marched outward from the node nearest `best` so that
// each polish starts from its neighbour's solution (the valley is followed, not re-found).
// `best_cost` receives the cost per observation of `best` on the profile's observations
// (infinity when there is no profile).
[[nodiscard]] PsProfile ps_profile(const FitProblem& fp, const FitOptions& options,
                                   ceres::LossFunction* loss, const Vector& best,
                                   double& best_cost);

// rms over the (ps, apex) grid with the other parameters at `best`, on `options.map_points`
// observations, and the map's own minimum; empty unless ps and apex are free (not velocity).
[[nodiscard]] MisfitMap misfit_map(const FitProblem& fp, const FitOptions& options,
                                   ceres::LossFunction* loss, const Vector& best);

}  // namespace tridem::fit::detail
