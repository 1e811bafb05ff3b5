#pragma once
// Internal to fit/src: the Ceres polish (Levenberg-Marquardt from a start to convergence, with
// an active set for the bounds) and the covariance at its result.
#include <array>
#include <string>
#include <vector>

#include <ceres/loss_function.h>

#include "evaluator.hpp"
#include "fit/problem.hpp"

namespace ceres {
class Problem;
}

namespace tridem::fit {
struct ParameterBlock;
}

namespace tridem::fit::detail {

// Which parameters a polish may move.
using Mask = std::array<bool, kParamCount>;
[[nodiscard]] Mask free_mask(const ParameterSet& set);

struct Solved {
  Vector u{};                                // scaled values of every parameter
  std::vector<std::array<double, 2>> lines;  // trace mode: (a, b) of each bed's line
  double cost = 0;                           // Ceres cost 0.5 sum rho; infinity if it failed
  long evaluations = 0;                      // Ceres residual and Jacobian evaluations
  int iterations = 0;
  bool converged = false;  // stopped on Ceres' tolerances, bounds settled
  std::string message;     // Ceres' message (+ the bounds it holds)
};

// Polish from the scaled start `u` on `ev`'s observations, moving the free parameters not in
// `held`, to convergence or `iterations`.
[[nodiscard]] Solved polish(const FitProblem& fp, const Evaluator& ev, const Scaling& scaling,
                            const FitOptions& options, ceres::LossFunction* loss, const Vector& u,
                            const Mask& held, int iterations);

// One-sigma of the free parameters at `best` (see fit.cpp); false when Ceres cannot compute it.
bool covariance_sigma(const FitProblem& fp, const Evaluator& ev, const Scaling& scaling,
                      const FitOptions& options, ceres::LossFunction* loss, Solved best,
                      Vector& sigma);

// Adds to `problem` the growth observations (growth.cpp: pairs that start at a fraction of the
// slip, growth beds' points) and, in pairs mode, the traces: pre-growth beds with their line
// block, growth beds of unknown level with their level block (the first of lines[g]).
void add_growth_residuals(const FitProblem& fp, const Evaluator& ev, const Scaling& scaling,
                          ceres::LossFunction* loss, const ParameterBlock& block, double* b,
                          std::vector<std::array<double, 2>>& lines, ceres::Problem& problem);

// Scaled coordinates of physical values `v`, free ones clamped into the box [-1, 1] (a start
// taken from another parameter set may lie just outside it).
[[nodiscard]] Vector scaled_start(const Scaling& scaling, const ParameterSet& set, const Vector& v);

}  // namespace tridem::fit::detail
