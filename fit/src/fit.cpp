// The inversion: NLopt's global search over the scaled box, then a Ceres polish from the best
// few distinct global points, Ceres' covariance for one-sigma, and an (ps, apex) misfit map.
#include "fit/fit.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>

#include <ceres/ceres.h>
#include <ceres/covariance.h>
#include <nlopt.h>

#include "fit/residuals.hpp"

namespace tridem::fit {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Indices of at most `limit` observations, evenly strided over all n (all when limit <= 0).
std::vector<int> strided(int n, int limit) {
  std::vector<int> idx;
  if (limit <= 0 || limit >= n) {
    idx.resize(static_cast<std::size_t>(n));
    std::iota(idx.begin(), idx.end(), 0);
    return idx;
  }
  idx.reserve(static_cast<std::size_t>(limit));
  for (int k = 0; k < limit; ++k) idx.push_back(static_cast<int>((static_cast<long>(k) * n) / limit));
  return idx;
}

std::unique_ptr<ceres::LossFunction> make_loss(const RobustLoss& loss) {
  switch (loss.kind) {
    case RobustLoss::Kind::none: return nullptr;
    case RobustLoss::Kind::huber: return std::make_unique<ceres::HuberLoss>(loss.scale);
    case RobustLoss::Kind::soft_l1: return std::make_unique<ceres::SoftLOneLoss>(loss.scale);
    case RobustLoss::Kind::cauchy: return std::make_unique<ceres::CauchyLoss>(loss.scale);
    case RobustLoss::Kind::arctan: return std::make_unique<ceres::ArctanLoss>(loss.scale);
    case RobustLoss::Kind::tukey: return std::make_unique<ceres::TukeyLoss>(loss.scale);
  }
  return nullptr;
}

trishear::Params<double> trishear_params(const Vector& v) {
  trishear::Params<double> p;
  p.fault_angle = v[kFaultAngle];
  p.apex_angle = v[kApex];
  p.ps = v[kPs];
  p.s = v[kConcentration];
  p.tip_x = v[kTipX];
  p.tip_y = v[kTipY];
  return p;
}

// Restored-trace residuals for one bed without a known elevation: departure of the restored
// points from their least-squares straight line y = a + b (x - x_ref) (Allmendinger 1998).
struct Line {
  double a = 0, b = 0;
};
Line fit_line(const Eigen::Matrix2Xd& restored, const std::vector<int>& cols, double x_ref) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(cols.size());
  for (int c : cols) {
    const double x = restored(0, c) - x_ref, y = restored(1, c);
    sx += x; sy += y; sxx += x * x; sxy += x * y;
  }
  const double det = n * sxx - sx * sx;
  Line line;
  if (det > 1e-12 * std::max(1.0, n * sxx)) {
    line.b = (n * sxy - sx * sy) / det;
    line.a = (sy - line.b * sx) / n;
  } else {
    line.a = sy / n;
  }
  return line;
}

// The observations of one problem restricted to a subset, with everything precomputed that
// does not depend on the parameters; evaluates residual blocks in double precision.
class Evaluator {
 public:
  Evaluator(const FitProblem& problem, std::vector<int> subset, int increments)
      : problem_(problem), subset_(std::move(subset)) {
    integration_.increments = increments;
    if (problem.mode == Mode::pairs) {
      initial_.resize(2, static_cast<Eigen::Index>(subset_.size()));
      observed_.resize(2, initial_.cols());
      slip_fraction_.setOnes(initial_.cols());
      const bool fractions = problem.pairs.slip_fraction.size() != 0;
      for (std::size_t k = 0; k < subset_.size(); ++k) {
        initial_.col(static_cast<Eigen::Index>(k)) = problem.pairs.initial.col(subset_[k]);
        observed_.col(static_cast<Eigen::Index>(k)) = problem.pairs.observed.col(subset_[k]);
        if (fractions) slip_fraction_(static_cast<Eigen::Index>(k)) = problem.pairs.slip_fraction(subset_[k]);
      }
    } else if (problem.mode == Mode::velocity) {
      initial_.resize(2, static_cast<Eigen::Index>(subset_.size()));
      observed_.resize(2, initial_.cols());
      for (std::size_t k = 0; k < subset_.size(); ++k) {
        initial_.col(static_cast<Eigen::Index>(k)) = problem.velocity.position.col(subset_[k]);
        observed_.col(static_cast<Eigen::Index>(k)) = problem.velocity.displacement.col(subset_[k]);
      }
    } else {
      observed_.resize(2, static_cast<Eigen::Index>(subset_.size()));
      std::map<int, int> bed_index;
      for (std::size_t k = 0; k < subset_.size(); ++k) {
        observed_.col(static_cast<Eigen::Index>(k)) = problem.traces.xy.col(subset_[k]);
        const int bed = problem.traces.bed[static_cast<std::size_t>(subset_[k])];
        auto [it, inserted] = bed_index.emplace(bed, static_cast<int>(beds_.size()));
        if (inserted) {
          BedGroup g;
          g.bed = bed;
          const auto e = problem.traces.elevation.find(bed);
          g.known = e != problem.traces.elevation.end();
          g.elevation = g.known ? e->second : 0.0;
          beds_.push_back(g);
        }
        beds_[static_cast<std::size_t>(it->second)].cols.push_back(static_cast<int>(k));
      }
      for (auto& g : beds_) {
        double sum = 0;
        for (int c : g.cols) sum += observed_(0, c);
        g.x_ref = sum / static_cast<double>(g.cols.size());
      }
    }
  }

  struct BedGroup {
    int bed = 0;
    bool known = false;
    double elevation = 0;
    double x_ref = 0;
    std::vector<int> cols;  // columns of observed_
  };

  [[nodiscard]] int size() const { return static_cast<int>(subset_.size()); }
  [[nodiscard]] const std::vector<BedGroup>& beds() const { return beds_; }

  // Residual blocks as columns: pairs/velocity 2 x n, traces 1 x n (row 1 zero). Returns false
  // when the model produced a non-finite value.
  bool residuals(const Vector& v, Eigen::Matrix2Xd& r) const {
    const trishear::Params<double> p = trishear_params(v);
    switch (problem_.mode) {
      case Mode::pairs:
        r.resize(2, initial_.cols());
        for (Eigen::Index k = 0; k < initial_.cols(); ++k) {
          const Eigen::Vector2d x0 = initial_.col(k);
          r.col(k) = trishear::forward(p, slip_fraction_(k) * v[kSlip], x0, integration_) - observed_.col(k);
        }
        break;
      case Mode::velocity: {
        r.resize(2, initial_.cols());
        for (Eigen::Index k = 0; k < initial_.cols(); ++k) {
          const Eigen::Vector2d x = initial_.col(k);
          r.col(k) = v[kSlip] * trishear::velocity(p, 0.0, x, 1.0) - observed_.col(k);
        }
        break;
      }
      case Mode::traces: {
        const Eigen::Matrix2Xd restored = restore(p, v[kSlip]);
        r.setZero(2, restored.cols());
        for (const auto& g : beds_) {
          if (g.known) {
            for (int c : g.cols) r(0, c) = restored(1, c) - g.elevation;
          } else {
            const Line line = fit_line(restored, g.cols, g.x_ref);
            for (int c : g.cols) r(0, c) = restored(1, c) - (line.a + line.b * (restored(0, c) - g.x_ref));
          }
        }
        break;
      }
    }
    return r.allFinite();
  }

  // Lines of the unknown-elevation beds after restoring with v (the polish's start values).
  std::vector<Line> lines(const Vector& v) const {
    const Eigen::Matrix2Xd restored = restore(trishear_params(v), v[kSlip]);
    std::vector<Line> out;
    for (const auto& g : beds_) out.push_back(g.known ? Line{} : fit_line(restored, g.cols, g.x_ref));
    return out;
  }

  [[nodiscard]] const Eigen::Matrix2Xd& observed() const { return observed_; }

  // Point by point on the calling thread (the fit is single-threaded by design; the library's
  // OpenMP batch version would fork a team on every objective evaluation).
  [[nodiscard]] Eigen::Matrix2Xd restore(const trishear::Params<double>& p, double slip) const {
    Eigen::Matrix2Xd out(2, observed_.cols());
    for (Eigen::Index k = 0; k < observed_.cols(); ++k) {
      const Eigen::Vector2d x = observed_.col(k);
      out.col(k) = trishear::backward(p, slip, x, integration_);
    }
    return out;
  }
  [[nodiscard]] const Eigen::Matrix2Xd& initial() const { return initial_; }
  [[nodiscard]] double slip_fraction(Eigen::Index k) const { return slip_fraction_(k); }

 private:
  const FitProblem& problem_;
  std::vector<int> subset_;
  trishear::Integration integration_;
  Eigen::Matrix2Xd initial_, observed_;
  Eigen::VectorXd slip_fraction_;  // pairs mode: fraction of the slip parameter per column
  std::vector<BedGroup> beds_;
};

// Ceres' cost, 0.5 * sum_blocks rho(|r_block|^2), on a residual matrix.
double robust_cost(const Eigen::Matrix2Xd& r, const ceres::LossFunction* loss) {
  double cost = 0;
  for (Eigen::Index k = 0; k < r.cols(); ++k) {
    const double s = r.col(k).squaredNorm();
    if (loss) {
      double rho[3];
      loss->Evaluate(s, rho);
      cost += rho[0];
    } else {
      cost += s;
    }
  }
  return 0.5 * cost;
}

double rms_of(const Eigen::Matrix2Xd& r) {
  return r.cols() == 0 ? 0.0 : std::sqrt(r.squaredNorm() / static_cast<double>(r.cols()));
}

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
    for (std::size_t k = 0; k < free_index.size(); ++k) u[static_cast<std::size_t>(free_index[k])] = x[k];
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
// ones already taken, so that the polish starts from distinct basins.
std::vector<Candidate> distinct_best(std::vector<Candidate> history, int count, double separation) {
  std::sort(history.begin(), history.end(), [](const Candidate& a, const Candidate& b) { return a.cost < b.cost; });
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

struct Polished {
  Vector u{};
  double cost = 0;
  long evaluations = 0;
  std::string message;
  std::vector<std::array<double, 2>> lines;
};

// Builds the full Ceres problem on block `u` (and one 2-vector line block per unknown-elevation
// bed in trace mode).
void add_residual_blocks(ceres::Problem& problem, const FitProblem& fp, const Evaluator& ev,
                         const Scaling& scaling, const trishear::Integration& integration,
                         ceres::LossFunction* loss, double* u, std::vector<std::array<double, 2>>& lines) {
  const Eigen::Matrix2Xd& obs = ev.observed();
  switch (fp.mode) {
    case Mode::pairs:
      for (Eigen::Index k = 0; k < obs.cols(); ++k)
        problem.AddResidualBlock(
            PairResidual::Create(ev.initial().col(k), obs.col(k), scaling, integration, ev.slip_fraction(k)), loss, u);
      break;
    case Mode::velocity:
      for (Eigen::Index k = 0; k < obs.cols(); ++k)
        problem.AddResidualBlock(VelocityResidual::Create(ev.initial().col(k), obs.col(k), scaling), loss, u);
      break;
    case Mode::traces: {
      const auto& beds = ev.beds();
      for (std::size_t b = 0; b < beds.size(); ++b) {
        const auto& g = beds[b];
        for (int c : g.cols) {
          if (g.known) {
            problem.AddResidualBlock(
                TraceElevationResidual::Create(obs.col(c), g.elevation, scaling, integration), loss, u);
          } else {
            problem.AddResidualBlock(TraceLineResidual::Create(obs.col(c), g.x_ref, scaling, integration),
                                     loss, u, lines[b].data());
          }
        }
      }
      break;
    }
  }
}

void constrain_block(ceres::Problem& problem, const ParameterSet& set, double* u) {
  std::vector<int> fixed;
  for (int i = 0; i < kParamCount; ++i) {
    if (set.spec[static_cast<std::size_t>(i)].free) {
      problem.SetParameterLowerBound(u, i, -1.0);
      problem.SetParameterUpperBound(u, i, 1.0);
    } else {
      fixed.push_back(i);
    }
  }
  if (!fixed.empty()) problem.SetManifold(u, new ceres::SubsetManifold(kParamCount, fixed));
}

ceres::Solver::Options solver_options(const FitOptions& options) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.polish_iterations;
  so.function_tolerance = 1e-12;
  so.gradient_tolerance = 1e-12;
  so.parameter_tolerance = 1e-10;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  return so;
}

// The full Ceres problem on `state`'s blocks (which must outlive it), bounds and manifold set.
std::unique_ptr<ceres::Problem> make_problem(const FitProblem& fp, const Evaluator& ev, const Scaling& scaling,
                                             const FitOptions& options, ceres::LossFunction* loss, Polished& state) {
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  auto problem = std::make_unique<ceres::Problem>(po);
  trishear::Integration integration;
  integration.increments = options.increments;
  add_residual_blocks(*problem, fp, ev, scaling, integration, loss, state.u.data(), state.lines);
  constrain_block(*problem, fp.parameters, state.u.data());
  return problem;
}

Polished polish(const FitProblem& fp, const Evaluator& ev, const Scaling& scaling, const FitOptions& options,
                ceres::LossFunction* loss, const Vector& start, int iterations) {
  Polished out;
  out.u = start;
  const Vector start_physical = scaling.to_physical(start);
  for (const Line& l : ev.lines(start_physical)) out.lines.push_back({l.a, l.b});
  if (fp.mode != Mode::traces) out.lines.clear();

  const std::unique_ptr<ceres::Problem> problem = make_problem(fp, ev, scaling, options, loss, out);

  ceres::Solver::Summary summary;
  ceres::Solver::Options so = solver_options(options);
  so.max_num_iterations = iterations;
  ceres::Solve(so, problem.get(), &summary);
  out.cost = summary.final_cost;
  out.evaluations = std::max(0, summary.num_residual_evaluations) + std::max(0, summary.num_jacobian_evaluations);
  out.message = summary.message;
  if (!summary.IsSolutionUsable()) out.cost = std::numeric_limits<double>::infinity();
  return out;
}

// One-sigma of the free parameters from Ceres' covariance at the best fit, scaled by the
// residual variance estimate 2 cost / (m - n) (m residual components, n free values; the
// classical estimate when no robust loss is used).
bool covariance_sigma(const FitProblem& fp, const Evaluator& ev, const Scaling& scaling, const FitOptions& options,
                      ceres::LossFunction* loss, Polished best, Vector& sigma) {
  const std::unique_ptr<ceres::Problem> problem = make_problem(fp, ev, scaling, options, loss, best);

  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.num_threads = 1;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks = {{best.u.data(), best.u.data()}};
  if (!covariance.Compute(blocks, problem.get())) return false;
  double c[kParamCount * kParamCount];
  if (!covariance.GetCovarianceBlock(best.u.data(), best.u.data(), c)) return false;

  const int m = problem->NumResiduals();
  int n = fp.parameters.free_count() + 2 * static_cast<int>(best.lines.size());
  if (m <= n) return false;
  const double variance = 2.0 * best.cost / static_cast<double>(m - n);
  for (int i = 0; i < kParamCount; ++i) {
    if (!fp.parameters.spec[static_cast<std::size_t>(i)].free) continue;
    const double cu = c[i * kParamCount + i];
    sigma[static_cast<std::size_t>(i)] = scaling.half[static_cast<std::size_t>(i)] * std::sqrt(std::max(0.0, cu * variance));
  }
  return true;
}

MisfitMap misfit_map(const FitProblem& fp, const FitOptions& options, const Vector& best) {
  MisfitMap map;
  const auto& ps = fp.parameters.spec[kPs];
  const auto& apex = fp.parameters.spec[kApex];
  if (options.map_ps <= 0 || options.map_apex <= 0 || !ps.free || !apex.free || fp.mode == Mode::velocity)
    return map;
  const Evaluator ev(fp, strided(fp.observation_count(), options.map_points), options.increments);
  map.points = ev.size();
  auto axis = [](const ParamSpec& s, int n) {
    std::vector<double> a(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) a[static_cast<std::size_t>(i)] = n == 1 ? 0.5 * (s.lower + s.upper) : s.lower + (s.upper - s.lower) * i / (n - 1);
    return a;
  };
  map.ps = axis(ps, options.map_ps);
  map.apex = axis(apex, options.map_apex);
  map.rms.resize(options.map_ps, options.map_apex);
  Eigen::Matrix2Xd r;
  for (int i = 0; i < options.map_ps; ++i) {
    for (int j = 0; j < options.map_apex; ++j) {
      Vector v = best;
      v[kPs] = map.ps[static_cast<std::size_t>(i)];
      v[kApex] = map.apex[static_cast<std::size_t>(j)];
      map.rms(i, j) = ev.residuals(v, r) ? rms_of(r) : std::numeric_limits<double>::quiet_NaN();
    }
  }
  return map;
}

// Scaled coordinates of physical values `v`, free ones clamped into the box [-1, 1] (a start
// taken from another parameter set may lie just outside it).
Vector scaled_start(const Scaling& scaling, const ParameterSet& set, const Vector& v) {
  Vector u = scaling.to_scaled(v);
  for (std::size_t k = 0; k < kParamCount; ++k)
    if (set.spec[k].free) u[k] = std::clamp(u[k], -1.0, 1.0);
  return u;
}

// p/s profile: nodes over the p/s bounds, marched outward from the node nearest the best fit so
// that each polish starts from its neighbour's solution (the valley is followed, not re-found).
// `best_cost` receives the cost per observation of `best` itself on the profile's subset (the
// yardstick for the nodes; infinity when there is no profile).
PsProfile ps_profile(const FitProblem& fp, const FitOptions& options, ceres::LossFunction* loss, const Vector& best,
                     double& best_cost) {
  PsProfile out;
  best_cost = std::numeric_limits<double>::infinity();
  const ParamSpec& ps = fp.parameters.spec[kPs];
  if (options.profile_ps < 2 || !ps.free || fp.mode == Mode::velocity || fp.parameters.free_count() < 2) return out;
  FitProblem held = fp;
  held.parameters.spec[kPs].free = false;
  const Evaluator ev(held, strided(fp.observation_count(), options.profile_points), options.increments);
  out.points = ev.size();
  {
    Eigen::Matrix2Xd r;
    if (ev.residuals(best, r)) best_cost = robust_cost(r, loss) / static_cast<double>(out.points);
  }
  const int n = options.profile_ps;
  out.ps.resize(static_cast<std::size_t>(n));
  out.rms.assign(static_cast<std::size_t>(n), std::numeric_limits<double>::quiet_NaN());
  out.cost.assign(static_cast<std::size_t>(n), std::numeric_limits<double>::quiet_NaN());
  out.values.assign(static_cast<std::size_t>(n), best);
  for (int i = 0; i < n; ++i) out.ps[static_cast<std::size_t>(i)] = ps.lower + (ps.upper - ps.lower) * i / (n - 1);
  int centre = 0;
  for (int i = 1; i < n; ++i)
    if (std::abs(out.ps[static_cast<std::size_t>(i)] - best[kPs]) < std::abs(out.ps[static_cast<std::size_t>(centre)] - best[kPs])) centre = i;
  auto solve_node = [&](int i, const Vector& start_physical) {
    held.parameters.spec[kPs].value = out.ps[static_cast<std::size_t>(i)];
    const Scaling scaling(held.parameters);
    Vector start = start_physical;
    start[kPs] = out.ps[static_cast<std::size_t>(i)];
    const Polished p = polish(held, ev, scaling, options, loss, scaled_start(scaling, held.parameters, start),
                              options.polish_iterations);
    const Vector v = scaling.to_physical(p.u);
    Eigen::Matrix2Xd r;
    out.values[static_cast<std::size_t>(i)] = v;
    out.cost[static_cast<std::size_t>(i)] = p.cost / static_cast<double>(out.points);
    out.rms[static_cast<std::size_t>(i)] = std::isfinite(p.cost) && ev.residuals(v, r) ? rms_of(r) : std::numeric_limits<double>::quiet_NaN();
  };
  solve_node(centre, best);
  for (int i = centre + 1; i < n; ++i) solve_node(i, out.values[static_cast<std::size_t>(i - 1)]);
  for (int i = centre - 1; i >= 0; --i) solve_node(i, out.values[static_cast<std::size_t>(i + 1)]);
  return out;
}

}  // namespace

double rms_misfit(const FitProblem& problem, const Vector& values, int increments) {
  const Evaluator ev(problem, strided(problem.observation_count(), 0), increments);
  Eigen::Matrix2Xd r;
  if (!ev.residuals(values, r)) return std::numeric_limits<double>::quiet_NaN();
  return rms_of(r);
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

  std::vector<int> free_index;
  for (int i = 0; i < kParamCount; ++i)
    if (set.spec[static_cast<std::size_t>(i)].free) free_index.push_back(i);

  // Global stage on a strided subset with a coarser integration.
  std::vector<Candidate> starts;
  const Vector reference_u = scaling.to_scaled(set.values());
  if (options.global_evaluations > 0) {
    const Evaluator coarse(problem, strided(result.n_obs, options.global_points), options.global_increments);
    GlobalObjective objective{&coarse, &scaling, loss.get(), free_index, {}, {}};
    objective.history.reserve(static_cast<std::size_t>(options.global_evaluations) + 64);
    const unsigned n = static_cast<unsigned>(free_index.size());
    nlopt_opt opt = nlopt_create(NLOPT_GN_CRS2_LM, n);
    if (!opt) throw std::runtime_error("NLopt could not create the global optimiser");
    std::vector<double> lo(n, -1.0), hi(n, 1.0), x(n);
    for (unsigned k = 0; k < n; ++k) x[k] = std::clamp(reference_u[static_cast<std::size_t>(free_index[k])], -1.0, 1.0);
    nlopt_set_lower_bounds(opt, lo.data());
    nlopt_set_upper_bounds(opt, hi.data());
    nlopt_set_min_objective(opt, nlopt_objective, &objective);
    nlopt_set_maxeval(opt, options.global_evaluations);
    nlopt_srand(static_cast<unsigned long>(options.seed));  // NLopt's own generator: reproducible runs
    double best = 0;
    nlopt_optimize(opt, x.data(), &best);  // a stop on maxeval is the normal outcome
    nlopt_destroy(opt);
    result.evaluations += static_cast<long>(objective.history.size());
    starts = distinct_best(objective.history, options.starts, 0.1);
    if (!starts.empty()) {
      Eigen::Matrix2Xd r;
      coarse.residuals(scaling.to_physical(starts.front().u), r);
      result.global_best_rms = rms_of(r);
    }
  }
  if (starts.empty()) starts.push_back({0.0, reference_u});
  result.global_best = scaling.to_physical(starts.front().u);
  result.global_seconds = seconds_since(t0);

  // Polish every start (on a strided subset when the data are large); keep the lowest cost,
  // then finish that one on the full data.
  const auto t_polish = Clock::now();
  const Evaluator full(problem, strided(result.n_obs, 0), options.increments);
  const bool staged = options.polish_points < result.n_obs;
  const Evaluator subset(problem, strided(result.n_obs, staged ? options.polish_points : 0), options.increments);
  Polished best;
  best.cost = std::numeric_limits<double>::infinity();
  for (const auto& s : starts) {
    Polished p = polish(problem, staged ? subset : full, scaling, options, loss.get(), s.u, options.polish_iterations);
    result.evaluations += p.evaluations;
    ++result.starts_polished;
    if (p.cost < best.cost) best = std::move(p);
  }
  if (!std::isfinite(best.cost)) throw std::runtime_error("fit: the polish failed from every start: " + best.message);
  if (staged) {
    Polished p = polish(problem, full, scaling, options, loss.get(), best.u, options.final_iterations);
    result.evaluations += p.evaluations;
    if (!std::isfinite(p.cost)) throw std::runtime_error("fit: the final polish failed: " + p.message);
    best = std::move(p);
  }

  // The p/s profile doubles as a structured multi-start along p/s: when a node, re-fitted on the
  // profile's subset, beats the best fit evaluated on the same subset, the fit is finished again
  // on all the data from that node (p/s free) and the lower full-data cost wins.
  const auto t_profile = Clock::now();
  double best_on_subset = 0;
  result.profile = ps_profile(problem, options, loss.get(), scaling.to_physical(best.u), best_on_subset);
  if (!result.profile.ps.empty()) {
    std::size_t lowest = 0;
    for (std::size_t k = 1; k < result.profile.cost.size(); ++k)
      if (result.profile.cost[k] < result.profile.cost[lowest]) lowest = k;
    if (result.profile.cost[lowest] < (1 - 1e-6) * best_on_subset) {
      Polished p = polish(problem, full, scaling, options, loss.get(),
                          scaled_start(scaling, set, result.profile.values[lowest]), options.polish_iterations);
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
  result.termination = best.message;
  result.sigma.fill(std::numeric_limits<double>::quiet_NaN());
  if (options.covariance) result.covariance_ok = covariance_sigma(problem, full, scaling, options, loss.get(), best, result.sigma);
  result.polish_seconds = seconds_since(t_polish) - result.profile_seconds;
  {
    Eigen::Matrix2Xd r;
    result.rms = full.residuals(result.values, r) ? rms_of(r) : std::numeric_limits<double>::quiet_NaN();
  }
  const auto t_map = Clock::now();
  result.map = misfit_map(problem, options, result.values);
  result.map_seconds = seconds_since(t_map);
  result.seconds = seconds_since(t0);
  return result;
}

}  // namespace tridem::fit
