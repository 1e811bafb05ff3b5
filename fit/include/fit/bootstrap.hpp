#pragma once
// The uncertainty of one fit by a bootstrap over observation groups (Efron & Tibshirani 1993,
// ch. 6 and 13: resampling cases; a group is a DEM disc with every frame of it, a bed of a
// traces fit, an observation otherwise). Each resample is re-fitted from each of the fit's
// distinct minima (FitResult::minima, the full-data basins) rather than searched afresh, and
// takes the lowest-cost basin's estimate; percentile intervals (ch. 13). docs/fit.md
// "Bootstrap".
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fit/problem.hpp"

namespace tridem::fit {

enum class BootstrapMethod {
  // Gauss-Newton model of each basin at its minimum: per-group sums of J^T W J, J^T W r and
  // sum rho (W the IRLS weights rho'(|r|^2) of a robust loss, 1 for least squares) computed
  // once, so a resample costs O(groups p^2); the step -H^-1 g is projected onto the box.
  linearized,
  // A Ceres polish of the resampled observations from each basin (at most `polish_iterations`).
  polish,
};
[[nodiscard]] std::string_view method_name(BootstrapMethod m);
// "linearized" | "polish"; std::invalid_argument naming `field` otherwise.
[[nodiscard]] BootstrapMethod parse_bootstrap_method(const std::string& text,
                                                     const std::string& field);

struct BootstrapOptions {
  int resamples = 200;
  std::uint64_t seed = 1;  // std::mt19937_64: the same seed gives the same resamples
  BootstrapMethod method = BootstrapMethod::linearized;
  int basins = 3;              // at most this many of FitResult::minima (lowest cost first)
  int polish_iterations = 20;  // method polish: iteration cap per basin and resample
  void validate() const;       // std::invalid_argument naming the field
};

// Percentile summary of one parameter over the resamples (type-7 quantiles) [physical units].
struct BootstrapInterval {
  double median = 0;
  std::array<double, 2> ci68{};  // 16th and 84th percentiles
  std::array<double, 2> ci95{};  // 2.5th and 97.5th
};

struct BootstrapResult {
  int resamples = 0;
  BootstrapMethod method = BootstrapMethod::linearized;
  int groups = 0;  // groups resampled (each resample draws this many with replacement)
  std::uint64_t seed = 1;
  std::array<BootstrapInterval, kParamCount> interval{};  // free parameters only
  std::vector<Vector> samples;         // each resample's estimate, physical values
  std::vector<double> basin_fraction;  // per FitResult::minima entry: share of the resamples
                                       // whose lowest-cost basin it was (sums to 1)
  double seconds = 0;
};

// Observation groups of a problem: group[k] for observation k (FitProblem::observation_count
// order), numbered 0 .. count - 1. Pairs: Pairs::group (empty: one per pair), a pairs fit's
// traces by bed; traces: by bed; velocity: one per vector.
[[nodiscard]] std::vector<int> observation_groups(const FitProblem& problem, int& count);

// Requires a fit of `problem` with these options (result.minima not empty).
[[nodiscard]] BootstrapResult bootstrap(const FitProblem& problem, const FitOptions& options,
                                        const FitResult& result, const BootstrapOptions& bootstrap);

}  // namespace tridem::fit
