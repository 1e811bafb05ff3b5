#include "global.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <nlopt.h>

#include "evaluator.hpp"

namespace tridem::fit::detail {
namespace {

struct Candidate {
  double cost;
  Vector u;
};

// The global stage's objective over the free scaled coordinates.
struct GlobalObjective {
  const Evaluator* evaluator;
  const Scaling* scaling;
  const ceres::LossFunction* loss;
  std::vector<int> free_index;
  std::vector<Candidate> history;
  Eigen::Matrix2Xd r;

  double operator()(const double* x) {
    Vector u{};
    for (std::size_t k = 0; k < free_index.size(); ++k)
      u[static_cast<std::size_t>(free_index[k])] = x[k];
    double cost = std::numeric_limits<double>::max();
    if (evaluator->residuals(scaling->to_physical(u), r)) cost = robust_cost(r, loss);
    history.push_back({cost, u});
    return cost;
  }
};

double nlopt_objective(unsigned n, const double* x, double* grad, void* data) {
  (void)n;
  (void)grad;  // derivative-free algorithm
  return (*static_cast<GlobalObjective*>(data))(x);
}

// The best `count` evaluated points, each at least `separation` (scaled, max-norm) from the
// ones already taken.
std::vector<Candidate> distinct_best(std::vector<Candidate> history, int count, double separation) {
  std::sort(history.begin(), history.end(),
            [](const Candidate& a, const Candidate& b) { return a.cost < b.cost; });
  std::vector<Candidate> out;
  for (const auto& c : history) {
    if (static_cast<int>(out.size()) >= count) break;
    if (!std::isfinite(c.cost) || c.cost == std::numeric_limits<double>::max()) continue;
    bool far = true;
    for (const auto& o : out) {
      double d = 0;
      for (std::size_t i = 0; i < kParamCount; ++i) d = std::max(d, std::abs(c.u[i] - o.u[i]));
      if (d < separation) far = false;
    }
    if (far) out.push_back(c);
  }
  return out;
}

}  // namespace

GlobalStage global_stage(const FitProblem& problem, const Scaling& scaling,
                         const FitOptions& options, const ceres::LossFunction* loss) {
  GlobalStage out;
  const ParameterSet& set = problem.parameters;
  std::vector<int> free_index;
  for (int i = 0; i < kParamCount; ++i)
    if (set.spec[static_cast<std::size_t>(i)].free) free_index.push_back(i);
  // The plain misfit: the stage needs no continuity (no derivatives), and the fault blend would
  // credit wrong parameters whose fault runs through misfit points.
  const Evaluator coarse(problem, strided(problem.observation_count(), options.global_points),
                         options.global_increments, 0.0);
  GlobalObjective objective{&coarse, &scaling, loss, free_index, {}, {}};
  objective.history.reserve(static_cast<std::size_t>(options.global_evaluations) + 64);
  const unsigned n = static_cast<unsigned>(free_index.size());
  nlopt_opt opt = nlopt_create(NLOPT_GN_CRS2_LM, n);
  if (!opt) throw std::runtime_error("NLopt could not create the global optimiser");
  const Vector reference_u = scaling.to_scaled(set.values());
  std::vector<double> lo(n, -1.0), hi(n, 1.0), x(n);
  for (unsigned k = 0; k < n; ++k)
    x[k] = std::clamp(reference_u[static_cast<std::size_t>(free_index[k])], -1.0, 1.0);
  nlopt_set_lower_bounds(opt, lo.data());
  nlopt_set_upper_bounds(opt, hi.data());
  nlopt_set_min_objective(opt, nlopt_objective, &objective);
  nlopt_set_maxeval(opt, options.global_evaluations);
  nlopt_srand(
      static_cast<unsigned long>(options.seed));  // NLopt's own generator: reproducible runs
  double best = 0;
  nlopt_optimize(opt, x.data(), &best);  // a stop on maxeval is the normal outcome
  nlopt_destroy(opt);
  out.evaluations = static_cast<long>(objective.history.size());
  for (const Candidate& c : distinct_best(objective.history, options.starts, 0.1))
    out.starts.push_back(c.u);
  if (!out.starts.empty()) out.best_rms = rms_at(coarse, scaling.to_physical(out.starts.front()));
  return out;
}

}  // namespace tridem::fit::detail
