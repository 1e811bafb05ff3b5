#include "uncertainty.hpp"

#include <cmath>
#include <limits>

#include "evaluator.hpp"
#include "polish.hpp"

namespace tridem::fit::detail {

PsProfile ps_profile(const FitProblem& fp, const FitOptions& options, ceres::LossFunction* loss,
                     const Vector& best, double& best_cost) {
  PsProfile out;
  best_cost = std::numeric_limits<double>::infinity();
  const ParamSpec& ps = fp.parameters.spec[kPs];
  if (options.profile_ps < 2 || !ps.free || fp.mode == Mode::velocity ||
      fp.parameters.free_count() < 2)
    return out;
  const int n_obs = fp.observation_count();
  const Evaluator ev(fp, strided(n_obs, options.profile_points), options.increments,
                     options.fault_blend);
  out.points = ev.size();
  out.stride = subset_stride(n_obs, options.profile_points);
  {
    Eigen::Matrix2Xd r;
    if (ev.residuals(best, r)) best_cost = robust_cost(r, loss) / static_cast<double>(out.points);
  }
  const auto n = static_cast<std::size_t>(options.profile_ps);
  out.ps.resize(n);
  out.rms.assign(n, std::numeric_limits<double>::quiet_NaN());
  out.cost.assign(n, std::numeric_limits<double>::quiet_NaN());
  out.values.assign(n, best);
  out.converged.assign(n, false);
  out.iterations.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    out.ps[i] =
        ps.lower + (ps.upper - ps.lower) * static_cast<double>(i) / static_cast<double>(n - 1);
  std::size_t centre = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (std::abs(out.ps[i] - best[kPs]) < std::abs(out.ps[centre] - best[kPs])) centre = i;
  const Scaling scaling(fp.parameters);
  Mask held{};
  held[kPs] = true;
  auto solve_node = [&](std::size_t i, const Vector& start_physical) {
    Vector start = start_physical;
    start[kPs] = out.ps[i];
    const Solved p =
        polish(fp, ev, scaling, options, loss, scaled_start(scaling, fp.parameters, start), held,
               options.profile_iterations);
    const Vector v = scaling.to_physical(p.u);
    out.values[i] = v;
    out.cost[i] = p.cost / static_cast<double>(out.points);
    out.rms[i] = std::isfinite(p.cost) ? rms_at(ev, v) : std::numeric_limits<double>::quiet_NaN();
    out.converged[i] = p.converged;
    out.iterations[i] = p.iterations;
    out.evaluations += p.evaluations;
  };
  solve_node(centre, best);
  for (std::size_t i = centre + 1; i < n; ++i) solve_node(i, out.values[i - 1]);
  for (std::size_t i = centre; i-- > 0;) solve_node(i, out.values[i + 1]);
  return out;
}

MisfitMap misfit_map(const FitProblem& fp, const FitOptions& options, ceres::LossFunction* loss,
                     const Vector& best) {
  MisfitMap map;
  const auto& ps = fp.parameters.spec[kPs];
  const auto& apex = fp.parameters.spec[kApex];
  if (options.map_ps <= 0 || options.map_apex <= 0 || !ps.free || !apex.free ||
      fp.mode == Mode::velocity)
    return map;
  const int n_obs = fp.observation_count();
  const Evaluator ev(fp, strided(n_obs, options.map_points), options.increments,
                     options.fault_blend);
  map.points = ev.size();
  map.stride = subset_stride(n_obs, options.map_points);
  auto axis = [](const ParamSpec& s, int n) {
    std::vector<double> a(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
      a[static_cast<std::size_t>(i)] =
          n == 1 ? 0.5 * (s.lower + s.upper) : s.lower + (s.upper - s.lower) * i / (n - 1);
    return a;
  };
  map.ps = axis(ps, options.map_ps);
  map.apex = axis(apex, options.map_apex);
  map.rms.resize(options.map_ps, options.map_apex);
  const int nodes = options.map_ps * options.map_apex;
  // Nodes are independent: the map is the same for any thread count.
#pragma omp parallel for schedule(dynamic, 4) num_threads(thread_count(options))
  for (int node = 0; node < nodes; ++node) {
    const int i = node / options.map_apex, j = node % options.map_apex;
    Vector v = best;
    v[kPs] = map.ps[static_cast<std::size_t>(i)];
    v[kApex] = map.apex[static_cast<std::size_t>(j)];
    map.rms(i, j) = rms_at(ev, v);
  }
  map.best_fit_rms = rms_at(ev, best);
  // The map's own minimum: p/s and apex re-fitted on the map's observations with the other
  // parameters held at the best fit (what the map shows), from the best fit and from the lowest
  // node, the lower end kept (from the best fit alone the re-fit can stop in a shallow basin
  // of the subset's misfit outside the map's lowest contour).
  const Scaling scaling(fp.parameters);
  Mask held = free_mask(fp.parameters);
  held[kPs] = held[kApex] = false;
  Eigen::Index low_i = 0, low_j = 0;
  map.rms.minCoeff(&low_i, &low_j);
  Vector lowest_node = best;
  lowest_node[kPs] = map.ps[static_cast<std::size_t>(low_i)];
  lowest_node[kApex] = map.apex[static_cast<std::size_t>(low_j)];
  Solved m;
  m.cost = std::numeric_limits<double>::infinity();
  for (const Vector& start : {best, lowest_node}) {
    Solved s = polish(fp, ev, scaling, options, loss, scaled_start(scaling, fp.parameters, start),
                      held, options.final_iterations);
    if (std::isfinite(s.cost) && !(s.cost >= m.cost)) m = std::move(s);
  }
  const Vector v = scaling.to_physical(m.u);
  map.minimum_ps = v[kPs];
  map.minimum_apex = v[kApex];
  map.minimum_rms =
      std::isfinite(m.cost) ? rms_at(ev, v) : std::numeric_limits<double>::quiet_NaN();
  map.minimum_converged = m.converged;
  return map;
}

}  // namespace tridem::fit::detail
