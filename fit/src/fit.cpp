// The inversion: NLopt's global search over the scaled box (global.cpp), a Ceres polish of the
// best few distinct global points on a subset, the best of them by the full data's cost
// finished on all the data to convergence (polish.cpp), Ceres' covariance for one-sigma, the
// p/s profile and the (ps, apex) misfit map (uncertainty.cpp).
#include "fit/fit.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "evaluator.hpp"
#include "global.hpp"
#include "polish.hpp"
#include "uncertainty.hpp"

namespace tridem::fit {

using namespace detail;

int subset_stride(int n, int limit) {
  if (limit <= 0 || limit >= n) return 1;
  return (n + limit - 1) / limit;
}

double rms_misfit(const FitProblem& problem, const Vector& values, int increments,
                  double fault_blend) {
  return rms_at(
      Evaluator(problem, strided(problem.observation_count(), 0), increments, fault_blend), values);
}

FitResult fit(const FitProblem& problem, const FitOptions& options) {
  problem.validate();
  options.validate();
  const auto t0 = Clock::now();
  const ParameterSet& set = problem.parameters;
  const Scaling scaling(set);
  const std::unique_ptr<ceres::LossFunction> loss = make_loss(options.loss);

  FitResult result;
  result.n_obs = problem.observation_count();
  result.n_free = set.free_count();

  std::vector<Vector> starts;
  if (options.global_evaluations > 0) {
    const GlobalStage global = global_stage(problem, scaling, options, loss.get());
    result.evaluations += global.evaluations;
    result.global_best_rms = global.best_rms;
    starts = global.starts;
  }
  if (starts.empty()) starts.push_back(scaled_start(scaling, set, set.values()));
  result.global_best = scaling.to_physical(starts.front());
  result.global_seconds = seconds_since(t0);

  // Polish every start on a strided subset when the data are large (a cheap descent into its
  // basin, at most polish_iterations). The winner is the one with the lowest cost on all the
  // data: a subset's own ranking of basins along a flat valley is noise (on the standard run's
  // last frame the subset's best start had the full data's worst cost). It is then polished on
  // all the data to convergence.
  const auto t_polish = Clock::now();
  const Mask none{};
  const Evaluator full(problem, strided(result.n_obs, 0), options.increments, options.fault_blend);
  const bool staged = options.polish_points < result.n_obs;
  Solved best;
  best.cost = std::numeric_limits<double>::infinity();
  {
    const Evaluator subset(problem, strided(result.n_obs, options.polish_points),
                           options.increments, options.fault_blend);
    double best_full_cost = std::numeric_limits<double>::infinity();
    std::string failure;
    for (const Vector& s : starts) {
      Solved p = polish(problem, staged ? subset : full, scaling, options, loss.get(), s, none,
                        staged ? options.polish_iterations : options.final_iterations);
      result.evaluations += p.evaluations;
      ++result.starts_polished;
      double full_cost = p.cost;
      Eigen::Matrix2Xd r;
      if (staged && std::isfinite(p.cost))
        full_cost = full.residuals(scaling.to_physical(p.u), r)
                        ? robust_cost(r, loss.get())
                        : std::numeric_limits<double>::infinity();
      if (!std::isfinite(full_cost)) failure = p.message;
      if (full_cost < best_full_cost) {
        best_full_cost = full_cost;
        best = std::move(p);
      }
    }
    if (!std::isfinite(best_full_cost))
      throw std::runtime_error("fit: the polish failed from every start: " + failure);
  }
  if (staged) {
    Solved p =
        polish(problem, full, scaling, options, loss.get(), best.u, none, options.final_iterations);
    result.evaluations += p.evaluations;
    if (!std::isfinite(p.cost))
      throw std::runtime_error("fit: the final polish failed: " + p.message);
    best = std::move(p);
  }

  // The p/s profile doubles as a structured multi-start along p/s: when its lowest converged
  // node, re-fitted on the profile's subset, beats the best fit evaluated on the same subset,
  // and its values also give a lower cost on all the data, the fit is finished again on all the
  // data from that node (p/s free) and the lower full-data cost wins. (The second test keeps a
  // subset's own noise from restarting a converged fit: on the standard run's history a node
  // at p/s 3.5 beat the best fit on the subset and, polished on all the data, went back to it.)
  // A profile is built around a converged fit only: around any other point its nodes' misfit is
  // not the minimum's neighbourhood.
  const auto t_profile = Clock::now();
  double best_on_subset = 0;
  if (best.converged)
    result.profile =
        ps_profile(problem, options, loss.get(), scaling.to_physical(best.u), best_on_subset);
  result.evaluations += result.profile.evaluations;
  const PsProfile& profile = result.profile;
  std::size_t lowest = profile.ps.size();
  for (std::size_t k = 0; k < profile.ps.size(); ++k)
    if (profile.converged[k] &&
        (lowest == profile.ps.size() || profile.cost[k] < profile.cost[lowest]))
      lowest = k;
  if (lowest < profile.ps.size() && profile.cost[lowest] < (1 - 1e-6) * best_on_subset) {
    Eigen::Matrix2Xd r;
    const double node_full_cost = full.residuals(profile.values[lowest], r)
                                      ? robust_cost(r, loss.get())
                                      : std::numeric_limits<double>::infinity();
    if (node_full_cost < best.cost) {
      Solved p = polish(problem, full, scaling, options, loss.get(),
                        scaled_start(scaling, set, profile.values[lowest]), none,
                        options.final_iterations);
      result.evaluations += p.evaluations;
      result.profile_restarted = true;
      if (p.cost < best.cost) {
        best = std::move(p);
        result.profile_improved = true;
      }
    }
  }
  result.profile_seconds = seconds_since(t_profile);

  result.values = scaling.to_physical(best.u);
  result.robust_cost = best.cost;
  result.converged = best.converged;
  result.termination = best.message;
  result.iterations = best.iterations;
  result.sigma.fill(std::numeric_limits<double>::quiet_NaN());
  if (options.covariance && best.converged)
    result.covariance_ok =
        covariance_sigma(problem, full, scaling, options, loss.get(), best, result.sigma);
  result.polish_seconds = seconds_since(t_polish) - result.profile_seconds;
  result.rms = rms_at(full, result.values);
  result.rms_plain = rms_misfit(problem, result.values, options.increments, 0.0);
  const auto t_map = Clock::now();
  result.map = misfit_map(problem, options, loss.get(), result.values);
  result.map_seconds = seconds_since(t_map);
  result.seconds = seconds_since(t0);
  return result;
}

}  // namespace tridem::fit
