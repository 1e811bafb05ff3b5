#include "polish.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <ceres/ceres.h>
#include <ceres/covariance.h>

#include "fit/residuals.hpp"

namespace tridem::fit::detail {
namespace {

// Convergence of every solve, in the scaled coordinates u in [-1, 1] (Ceres' tests):
// - function: a step changes the cost by less than 1e-8 of itself, i.e. the rms by < 5e-9
//   relative: below what the forward model resolves (its positions are accurate to ~1e-7 at
//   the fit's increments, docs/trishear.md, which moves the cost of data with an rms misfit
//   ~1 by ~2e-7 relative);
// - parameter: a step shorter than 1e-8 (|u| + 1e-8), i.e. ~1e-7 length units for a box
//   half-width of ~10-40 units;
// - gradient: projected gradient below 1e-10 per residual component.
// The iteration cap is a safeguard, not the rule: a polish that reaches it is not converged.
constexpr double kFunctionTolerance = 1e-8;
constexpr double kParameterTolerance = 1e-8;
constexpr double kGradientTolerancePerResidual = 1e-10;
constexpr int kMaxActiveSetRounds = 2 * kParamCount;

ceres::Solver::Options solver_options(const FitOptions& options, int iterations, int residuals) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = std::max(1, iterations);
  so.function_tolerance = kFunctionTolerance;
  so.parameter_tolerance = kParameterTolerance;
  so.gradient_tolerance = kGradientTolerancePerResidual * residuals;
  // On a bounded problem Ceres runs a projected line search on every step, and its cubic
  // interpolation evaluates the full Jacobian at each trial point: two Jacobians per iteration
  // instead of one. Bounds are handled by the active set below, so the plain projected step
  // suffices (measured on the standard run: 56 -> 15 Jacobians in 15 iterations).
  so.max_num_line_search_step_size_iterations = 0;
  so.num_threads = thread_count(options);
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  return so;
}

ParameterBlock block_of(const Mask& movable, const Vector& u) {
  ParameterBlock b;
  b.held = u;
  for (int i = 0; i < kParamCount; ++i)
    if (movable[static_cast<std::size_t>(i)]) b.index[static_cast<std::size_t>(b.size++)] = i;
  return b;
}

std::array<double, kParamCount> block_values(const ParameterBlock& block, const Vector& u) {
  std::array<double, kParamCount> b{};
  for (int k = 0; k < block.size; ++k)
    b[static_cast<std::size_t>(k)] =
        u[static_cast<std::size_t>(block.index[static_cast<std::size_t>(k)])];
  return b;
}

// The Ceres problem of one block: the parameter block `b` (block.size values, bounds [-1, 1])
// and, in trace mode, one unbounded 2-vector line block per unknown-elevation bed. Growth
// observations (and a pairs fit's traces) are added by add_growth_residuals (growth.cpp).
std::unique_ptr<ceres::Problem> make_problem(const FitProblem& fp, const Evaluator& ev,
                                             const Scaling& scaling, ceres::LossFunction* loss,
                                             const ParameterBlock& block, double* b,
                                             std::vector<std::array<double, 2>>& lines) {
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  auto problem = std::make_unique<ceres::Problem>(po);
  const trishear::Integration integration{ev.increments()};
  const Eigen::Matrix2Xd& obs = ev.observed();
  switch (fp.mode) {
    case Mode::pairs:
      for (Eigen::Index k = 0; k < obs.cols(); ++k)
        if (ev.slip_start_fraction(k) == 0.0)
          problem->AddResidualBlock(
              PairResidual::Create(ev.initial().col(k), obs.col(k), scaling, integration,
                                   ev.slip_fraction(k), ev.fault_blend(), block),
              loss, b);
      break;
    case Mode::velocity:
      for (Eigen::Index k = 0; k < obs.cols(); ++k)
        problem->AddResidualBlock(
            VelocityResidual::Create(ev.initial().col(k), obs.col(k), scaling, block), loss, b);
      break;
    case Mode::traces: {
      const Eigen::Matrix2Xd& traced = ev.traced();
      const auto& beds = ev.beds();
      for (std::size_t g = 0; g < beds.size(); ++g) {
        const auto& bed = beds[g];
        if (bed.growth) continue;
        for (int c : bed.cols) {
          if (bed.known) {
            problem->AddResidualBlock(TraceElevationResidual::Create(traced.col(c), bed.elevation,
                                                                     scaling, integration, block),
                                      loss, b);
          } else {
            problem->AddResidualBlock(
                TraceLineResidual::Create(traced.col(c), bed.x_ref, scaling, integration, block),
                loss, b, lines[g].data());
          }
        }
      }
      break;
    }
  }
  add_growth_residuals(fp, ev, scaling, loss, block, b, lines, *problem);
  for (int k = 0; k < block.size; ++k) {
    problem->SetParameterLowerBound(b, k, -1.0);
    problem->SetParameterUpperBound(b, k, 1.0);
  }
  return problem;
}

// Stops a solve once a block entry has sat on a bound for two successful iterations: Ceres
// projects a step that leaves the box back onto it, and from then on its Levenberg-Marquardt
// steps (computed as if unbounded) shrink the trust region without converging (on the
// standard run's last frame with p/s on its bound 0: 50 iterations to a cost 0.4 % above the
// one 7 iterations reach with p/s held there). The caller decides from the gradient whether
// to hold the parameter on the bound.
class BoundWatch : public ceres::IterationCallback {
 public:
  BoundWatch(const double* b, const ParameterBlock& block, const Mask& watched)
      : b_(b), block_(block), watched_(watched) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    if (!summary.step_is_successful) return ceres::SOLVER_CONTINUE;
    for (int k = 0; k < block_.size; ++k) {
      const auto p = static_cast<std::size_t>(block_.index[static_cast<std::size_t>(k)]);
      auto& streak = streak_[static_cast<std::size_t>(k)];
      streak = watched_[p] && std::abs(b_[k]) >= 1.0 ? streak + 1 : 0;
      if (streak >= 2) {
        stopped_ = true;
        return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
      }
    }
    return ceres::SOLVER_CONTINUE;
  }
  [[nodiscard]] bool stopped() const { return stopped_; }

 private:
  const double* b_;
  const ParameterBlock& block_;
  Mask watched_;
  std::array<int, kParamCount> streak_{};
  bool stopped_ = false;
};

// Gradient of the Ceres cost with respect to the scaled parameters in `movable` at `s` (zero
// elsewhere): its sign on a bound says whether the cost falls outside the box.
Vector cost_gradient(const FitProblem& fp, const Evaluator& ev, const Scaling& scaling,
                     const FitOptions& options, ceres::LossFunction* loss, const Mask& movable,
                     Solved s) {
  Vector g{};
  const ParameterBlock block = block_of(movable, s.u);
  if (block.size == 0) return g;
  std::array<double, kParamCount> b = block_values(block, s.u);
  const std::unique_ptr<ceres::Problem> problem =
      make_problem(fp, ev, scaling, loss, block, b.data(), s.lines);
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = {b.data()};
  eo.num_threads = thread_count(options);
  double cost = 0;
  std::vector<double> gradient;
  problem->Evaluate(eo, &cost, nullptr, &gradient, nullptr);
  for (int k = 0; k < block.size; ++k)
    g[static_cast<std::size_t>(block.index[static_cast<std::size_t>(k)])] =
        gradient[static_cast<std::size_t>(k)];
  return g;
}

// One Levenberg-Marquardt solve of the parameters in `movable` from `start`.
Solved solve(const FitProblem& fp, const Evaluator& ev, const Scaling& scaling,
             const FitOptions& options, ceres::LossFunction* loss, const Solved& start,
             const Mask& movable, const Mask& watched, int iterations, bool& stopped_on_bound) {
  Solved out = start;
  out.evaluations = 0;
  out.iterations = 0;
  stopped_on_bound = false;
  const ParameterBlock block = block_of(movable, start.u);
  if (block.size == 0) {
    out.converged = true;
    out.message = "every free parameter is held on a bound";
    return out;
  }
  std::array<double, kParamCount> b = block_values(block, start.u);
  const std::unique_ptr<ceres::Problem> problem =
      make_problem(fp, ev, scaling, loss, block, b.data(), out.lines);
  ceres::Solver::Options so = solver_options(options, iterations, problem->NumResiduals());
  BoundWatch watch(b.data(), block, watched);
  so.callbacks.push_back(&watch);
  so.update_state_every_iteration = true;
  ceres::Solver::Summary summary;
  ceres::Solve(so, problem.get(), &summary);
  for (int k = 0; k < block.size; ++k)
    out.u[static_cast<std::size_t>(block.index[static_cast<std::size_t>(k)])] =
        b[static_cast<std::size_t>(k)];
  out.cost =
      summary.IsSolutionUsable() ? summary.final_cost : std::numeric_limits<double>::infinity();
  out.evaluations =
      std::max(0, summary.num_residual_evaluations) + std::max(0, summary.num_jacobian_evaluations);
  out.iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.message = summary.message;
  stopped_on_bound = watch.stopped();
  return out;
}

}  // namespace

Mask free_mask(const ParameterSet& set) {
  Mask m{};
  for (std::size_t i = 0; i < kParamCount; ++i) m[i] = set.spec[i].free;
  return m;
}

// Bounds by an active set around Ceres: a parameter that ends on a bound with the cost falling
// outward is held there and the others re-solved; a held one whose cost falls inward is
// released; until the set settles (the Karush-Kuhn-Tucker conditions). Converged: the last
// solve stopped on Ceres' tolerances and the set settled.
Solved polish(const FitProblem& fp, const Evaluator& ev, const Scaling& scaling,
              const FitOptions& options, ceres::LossFunction* loss, const Vector& u,
              const Mask& held, int iterations) {
  Solved s;
  s.u = u;
  s.cost = std::numeric_limits<double>::infinity();
  if (!ev.beds().empty())
    for (const Line& l : ev.lines(scaling.to_physical(u))) s.lines.push_back({l.a, l.b});
  Mask candidates = free_mask(fp.parameters);
  for (std::size_t i = 0; i < kParamCount; ++i) candidates[i] = candidates[i] && !held[i];
  Mask on_bound{};            // held on a bound by the active set
  Mask watched = candidates;  // parameters whose arrival on a bound stops a solve
  long evaluations = 0;
  int used = 0;
  bool settled = false;
  for (int round = 0; round < kMaxActiveSetRounds && !settled && used < iterations; ++round) {
    Mask movable{};
    for (std::size_t i = 0; i < kParamCount; ++i) movable[i] = candidates[i] && !on_bound[i];
    bool stopped_on_bound = false;
    Solved next = solve(fp, ev, scaling, options, loss, s, movable, watched, iterations - used,
                        stopped_on_bound);
    evaluations += next.evaluations;
    used += next.iterations;
    s = std::move(next);
    if (!std::isfinite(s.cost)) break;
    bool any_on_bound = false;
    for (std::size_t i = 0; i < kParamCount; ++i)
      any_on_bound = any_on_bound || (candidates[i] && std::abs(s.u[i]) >= 1.0);
    settled = !stopped_on_bound;
    if (!any_on_bound) continue;
    const Vector g = cost_gradient(fp, ev, scaling, options, loss, candidates, s);
    ++evaluations;
    for (std::size_t i = 0; i < kParamCount; ++i) {
      if (!candidates[i]) continue;
      const double side = s.u[i] >= 1.0 ? 1.0 : (s.u[i] <= -1.0 ? -1.0 : 0.0);
      const bool outward = side != 0.0 && side * g[i] < 0.0;  // the cost falls beyond the bound
      if (on_bound[i] != outward) {
        on_bound[i] = outward;
        settled = false;
      }
      if (side != 0.0 && !outward)
        watched[i] = false;  // on a bound but pulled inward: the solver may move it
    }
  }
  s.evaluations = evaluations;
  s.iterations = used;
  s.converged = s.converged && settled && std::isfinite(s.cost);
  std::string bounds;
  for (std::size_t i = 0; i < kParamCount; ++i)
    if (on_bound[i])
      bounds += (bounds.empty() ? "" : ", ") + std::string(param_name(static_cast<Param>(i)));
  if (!bounds.empty()) s.message += " (held on a bound: " + bounds + ")";
  if (std::isfinite(s.cost) && !settled && used < iterations)
    s.message += " (the active set of bounds did not settle)";
  return s;
}

// Ceres' covariance (dense SVD) at the best fit, scaled by the residual variance estimate
// 2 cost / (m - n) (m residual components, n free values; the classical estimate when no
// robust loss is used).
bool covariance_sigma(const FitProblem& fp, const Evaluator& ev, const Scaling& scaling,
                      const FitOptions& options, ceres::LossFunction* loss, Solved best,
                      Vector& sigma) {
  const ParameterBlock block = block_of(free_mask(fp.parameters), best.u);
  std::array<double, kParamCount> b = block_values(block, best.u);
  const std::unique_ptr<ceres::Problem> problem =
      make_problem(fp, ev, scaling, loss, block, b.data(), best.lines);

  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.num_threads = thread_count(options);
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks = {{b.data(), b.data()}};
  if (!covariance.Compute(blocks, problem.get())) return false;
  double c[kParamCount * kParamCount];
  if (!covariance.GetCovarianceBlock(b.data(), b.data(), c)) return false;

  const int m = problem->NumResiduals();
  const int n = block.size + ev.nuisance_count();
  if (m <= n) return false;
  const double variance = 2.0 * best.cost / static_cast<double>(m - n);
  for (int k = 0; k < block.size; ++k) {
    const auto i = static_cast<std::size_t>(block.index[static_cast<std::size_t>(k)]);
    sigma[i] = scaling.half[i] * std::sqrt(std::max(0.0, c[k * block.size + k] * variance));
  }
  return true;
}

Vector scaled_start(const Scaling& scaling, const ParameterSet& set, const Vector& v) {
  Vector u = scaling.to_scaled(v);
  for (std::size_t k = 0; k < kParamCount; ++k)
    if (set.spec[k].free) u[k] = std::clamp(u[k], -1.0, 1.0);
  return u;
}

}  // namespace tridem::fit::detail
