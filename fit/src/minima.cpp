#include "minima.hpp"

#include <algorithm>
#include <cmath>

namespace tridem::fit::detail {

double scaled_distance(const Vector& a, const Vector& b) {
  double d = 0;
  for (std::size_t i = 0; i < kParamCount; ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

namespace {

bool near_any(const std::vector<Solved>& kept, const Vector& u, double separation) {
  return std::any_of(kept.begin(), kept.end(),
                     [&](const Solved& k) { return scaled_distance(k.u, u) <= separation; });
}

void sort_by_cost(std::vector<Solved>& minima) {
  std::stable_sort(minima.begin(), minima.end(),
                   [](const Solved& a, const Solved& b) { return a.cost < b.cost; });
}

}  // namespace

void add_minimum(std::vector<Solved>& minima, Solved s, const FitOptions& options) {
  if (!std::isfinite(s.cost)) return;
  for (Solved& k : minima)
    if (scaled_distance(k.u, s.u) <= options.minimum_separation) {
      if (s.cost < k.cost) k = std::move(s);
      sort_by_cost(minima);
      return;
    }
  minima.push_back(std::move(s));
  sort_by_cost(minima);
}

std::vector<Solved> distinct_minima(const FitProblem& fp, const Evaluator& full,
                                    const Evaluator& subset, const Scaling& scaling,
                                    const FitOptions& options, ceres::LossFunction* loss,
                                    const Solved& best, const std::vector<Vector>& candidates,
                                    long& evaluations) {
  std::vector<Solved> minima{best};
  const Mask none{};
  const bool staged = subset.size() < full.size();
  for (const Vector& start : candidates) {
    if (near_any(minima, start, options.minimum_separation)) continue;
    // A cheap descent first: most candidates fall back into a basin already listed.
    Vector u = start;
    if (staged) {
      const Solved cheap =
          polish(fp, subset, scaling, options, loss, start, none, options.polish_iterations);
      evaluations += cheap.evaluations;
      if (!std::isfinite(cheap.cost) || near_any(minima, cheap.u, options.minimum_separation))
        continue;
      u = cheap.u;
    }
    Solved s = polish(fp, full, scaling, options, loss, u, none, options.final_iterations);
    evaluations += s.evaluations;
    add_minimum(minima, std::move(s), options);
  }
  return minima;
}

std::vector<Vector> profile_minima(const PsProfile& profile) {
  std::vector<Vector> out;
  const std::size_t n = profile.ps.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (!profile.converged[k] || !std::isfinite(profile.cost[k])) continue;
    const bool below_left =
        k == 0 || !profile.converged[k - 1] || profile.cost[k] < profile.cost[k - 1];
    const bool below_right =
        k + 1 == n || !profile.converged[k + 1] || profile.cost[k] < profile.cost[k + 1];
    if (below_left && below_right) out.push_back(profile.values[k]);
  }
  return out;
}

}  // namespace tridem::fit::detail
