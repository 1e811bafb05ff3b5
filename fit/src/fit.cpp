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
#include "minima.hpp"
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
  const Evaluator subset(problem, strided(result.n_obs, options.polish_points), options.increments,
                         options.fault_blend);
  const bool staged = options.polish_points < result.n_obs;
  auto full_cost_at = [&](const Vector& values) {
    Eigen::Matrix2Xd r;
    return full.residuals(values, r) ? robust_cost(r, loss.get())
                                     : std::numeric_limits<double>::infinity();
  };
  Solved best;
  best.cost = std::numeric_limits<double>::infinity();
  std::vector<Vector> other_starts;  // the starts' subset polish, candidates for `minima`
  {
    double best_full_cost = std::numeric_limits<double>::infinity();
    std::string failure;
    for (const Vector& s : starts) {
      Solved p = polish(problem, staged ? subset : full, scaling, options, loss.get(), s, none,
                        staged ? options.polish_iterations : options.final_iterations);
      result.evaluations += p.evaluations;
      ++result.starts_polished;
      double full_cost = p.cost;
      if (staged && std::isfinite(p.cost)) full_cost = full_cost_at(scaling.to_physical(p.u));
      if (!std::isfinite(full_cost)) failure = p.message;
      if (std::isfinite(p.cost)) other_starts.push_back(p.u);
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
  // node beats the best fit on the profile's observations, and its values also give a lower
  // cost on all the data, the fit is finished again on all the data from that node (p/s free)
  // and the lower full-data cost wins. (The second test matters only for a profile on a subset,
  // FitOptions::profile_points > 0: there a subset's own noise could restart a converged fit.)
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
  if (lowest < profile.ps.size() && profile.cost[lowest] < (1 - 1e-6) * best_on_subset &&
      full_cost_at(profile.values[lowest]) < best.cost) {
    Solved p =
        polish(problem, full, scaling, options, loss.get(),
               scaled_start(scaling, set, profile.values[lowest]), none, options.final_iterations);
    result.evaluations += p.evaluations;
    result.profile_restarted = true;
    if (p.cost < best.cost) {
      best = std::move(p);
      result.profile_improved = true;
    }
  }
  result.profile_seconds = seconds_since(t_profile);

  // Every distinct minimum: the other global starts and the profile's local minima, each
  // polished with p/s free (minima.cpp). One that ends below the fit becomes the fit.
  const auto t_minima = Clock::now();
  std::vector<Vector> candidates = other_starts;
  for (const Vector& v : profile_minima(profile))
    candidates.push_back(scaled_start(scaling, set, v));
  std::vector<Solved> minima = distinct_minima(problem, full, subset, scaling, options, loss.get(),
                                               best, candidates, result.evaluations);
  best = minima.front();
  result.minima_seconds = seconds_since(t_minima);

  // The misfit map around the fit, and its second opinion: when its lowest cell (by rms) or its
  // own minimum has a lower cost than the fit on all the data, the fit is polished again from there
  // (p/s free) and the lower cost wins; the map is then drawn again around the moved fit (at most
  // twice: a map costs about one tenth of the map's cells' polish, docs/fit.md).
  const auto t_map = Clock::now();
  result.map = misfit_map(problem, options, loss.get(), scaling.to_physical(best.u));
  for (int round = 0; round < 2 && !result.map.ps.empty(); ++round) {
    const MisfitMap& map = result.map;
    Eigen::Index i = 0, j = 0;
    const double low = map.rms.minCoeff(&i, &j);
    Vector cell = scaling.to_physical(best.u);
    cell[kPs] = map.ps[static_cast<std::size_t>(i)];
    cell[kApex] = map.apex[static_cast<std::size_t>(j)];
    Vector map_minimum = scaling.to_physical(best.u);
    map_minimum[kPs] = map.minimum_ps;
    map_minimum[kApex] = map.minimum_apex;
    bool moved = false;
    for (const auto& [start, rms] :
         {std::pair{cell, low}, std::pair{map_minimum, map.minimum_rms}}) {
      (void)rms;  // the test is the full data's cost, the one the fit minimises
      if (!(full_cost_at(start) < (1 - 1e-9) * best.cost)) continue;
      Solved p = polish(problem, full, scaling, options, loss.get(),
                        scaled_start(scaling, set, start), none, options.final_iterations);
      result.evaluations += p.evaluations;
      result.map_restarted = true;
      if (p.cost < best.cost) {
        result.map_improved = moved = true;
        best = p;
      }
      add_minimum(minima, std::move(p), options);
    }
    if (!moved) break;
    result.map = misfit_map(problem, options, loss.get(), scaling.to_physical(best.u));
  }
  result.map_seconds = seconds_since(t_map);

  result.values = scaling.to_physical(best.u);
  result.robust_cost = best.cost;
  result.converged = best.converged;
  result.termination = best.message;
  result.iterations = best.iterations;
  result.sigma.fill(std::numeric_limits<double>::quiet_NaN());
  if (options.covariance && best.converged)
    result.covariance_ok =
        covariance_sigma(problem, full, scaling, options, loss.get(), best, result.sigma);
  result.polish_seconds =
      seconds_since(t_polish) - result.profile_seconds - result.map_seconds - result.minima_seconds;
  result.rms = rms_at(full, result.values);
  result.rms_plain = rms_misfit(problem, result.values, options.increments, 0.0);
  for (const Solved& m : minima) {
    const Vector v = scaling.to_physical(m.u);
    result.minima.push_back({v, rms_at(full, v), m.cost, m.converged});
  }
  if (minima.size() > 1 && minima[0].cost > 0) {
    result.second_minimum_rms_ratio = std::sqrt(minima[1].cost / minima[0].cost);
    result.ambiguous = result.second_minimum_rms_ratio < options.ambiguous_rms_ratio;
  }
  result.seconds = seconds_since(t0);
  return result;
}

}  // namespace tridem::fit
