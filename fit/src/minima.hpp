#pragma once
// Internal to fit/src: the landscape's second opinion on a fit. Every distinct local minimum
// the fit's stages found (global-stage starts, local minima of the p/s profile), polished on
// all the data, and the restart of the fit from a misfit-map cell or the map's own minimum that
// beats it.
#include <vector>

#include <ceres/loss_function.h>

#include "evaluator.hpp"
#include "fit/problem.hpp"
#include "polish.hpp"

namespace tridem::fit::detail {

// Scaled max-norm distance between two points (free parameters only matter: fixed ones sit at
// u = 0 in both).
[[nodiscard]] double scaled_distance(const Vector& a, const Vector& b);

// The distinct minima: `best` (the fit, polished on all the data) first, then each candidate
// (scaled start points, e.g. the starts' subset polish, profile minima) that lies farther than
// options.minimum_separation from every point kept so far, first polished on `subset`
// (options.polish_iterations) and, if still distinct, on `full` to convergence; sorted by cost.
// A candidate that ends lower than `best` comes first: the caller adopts it.
[[nodiscard]] std::vector<Solved> distinct_minima(const FitProblem& fp, const Evaluator& full,
                                                  const Evaluator& subset, const Scaling& scaling,
                                                  const FitOptions& options,
                                                  ceres::LossFunction* loss, const Solved& best,
                                                  const std::vector<Vector>& candidates,
                                                  long& evaluations);

// Inserts `s` (polished on all the data) into the sorted minima unless one within
// options.minimum_separation is there already (the lower of the two is kept).
void add_minimum(std::vector<Solved>& minima, Solved s, const FitOptions& options);

// Local minima of a profile's converged nodes (lower than each converged neighbour; an end node
// lower than its one neighbour), as physical values.
[[nodiscard]] std::vector<Vector> profile_minima(const PsProfile& profile);

}  // namespace tridem::fit::detail
