#include "fit/bootstrap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>

#include <Eigen/Dense>

#include "evaluator.hpp"
#include "polish.hpp"

namespace tridem::fit {

using namespace detail;

std::string_view method_name(BootstrapMethod m) {
  return m == BootstrapMethod::polish ? "polish" : "linearized";
}

BootstrapMethod parse_bootstrap_method(const std::string& text, const std::string& field) {
  if (text == "linearized") return BootstrapMethod::linearized;
  if (text == "polish") return BootstrapMethod::polish;
  throw std::invalid_argument(field + " = " + text + ": expected linearized or polish");
}

void BootstrapOptions::validate() const {
  auto fail = [](const std::string& field, long v, const std::string& rule) {
    throw std::invalid_argument(field + " = " + std::to_string(v) + ": " + rule);
  };
  if (resamples < 1) fail("bootstrap resamples", resamples, "must be >= 1");
  if (basins < 1) fail("bootstrap basins", basins, "must be >= 1");
  if (polish_iterations < 1) fail("bootstrap polish_iterations", polish_iterations, "must be >= 1");
}

std::vector<int> observation_groups(const FitProblem& problem, int& count) {
  const int n = problem.observation_count();
  std::vector<int> group(static_cast<std::size_t>(n));
  std::map<std::pair<int, int>, int> number;  // (kind, id) -> group: pairs' ids, beds apart
  auto assign = [&](int k, int kind, int id) {
    const auto [it, inserted] =
        number.emplace(std::pair{kind, id}, static_cast<int>(number.size()));
    group[static_cast<std::size_t>(k)] = it->second;
  };
  switch (problem.mode) {
    case Mode::pairs: {
      const auto n_pairs = static_cast<int>(problem.pairs.initial.cols());
      const bool grouped = !problem.pairs.group.empty();
      for (int k = 0; k < n_pairs; ++k)
        assign(k, 0, grouped ? problem.pairs.group[static_cast<std::size_t>(k)] : k);
      for (int k = n_pairs; k < n; ++k)
        assign(k, 1, problem.traces.bed[static_cast<std::size_t>(k - n_pairs)]);
      break;
    }
    case Mode::traces:
      for (int k = 0; k < n; ++k) assign(k, 1, problem.traces.bed[static_cast<std::size_t>(k)]);
      break;
    case Mode::velocity:
      for (int k = 0; k < n; ++k) assign(k, 0, k);
      break;
  }
  count = static_cast<int>(number.size());
  return group;
}

namespace {

// Type-7 quantile (linear between order statistics) of sorted values.
double quantile(const std::vector<double>& sorted, double q) {
  const double h = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

// The Gauss-Newton model of one basin: per group, H = sum J^T W J, g = sum J^T W r and
// c = sum rho over the group's residual blocks, at the basin's minimum (scaled coordinates of
// the free parameters). A resample with multiplicities m has cost
// 0.5 sum m c + (sum m g)^T d + 0.5 d^T (sum m H) d for a step d.
struct BasinModel {
  Vector u{};
  std::vector<Eigen::MatrixXd> H;
  std::vector<Eigen::VectorXd> g;
  std::vector<double> c;
};

// Jacobian step in scaled units: central differences, one-sided at a bound (the model is not
// evaluated outside the box). 1e-5 of the half-width is ~1e-4 length units for the fit's boxes,
// well above the forward model's rounding and below its curvature scale.
constexpr double kJacobianStep = 1e-5;

BasinModel basin_model(const Evaluator& full, const Scaling& scaling,
                       const ceres::LossFunction* loss, const std::vector<int>& free_index,
                       const Vector& values, const std::vector<int>& group, int groups) {
  BasinModel m;
  m.u = scaling.to_scaled(values);
  const auto p = static_cast<Eigen::Index>(free_index.size());
  Eigen::Matrix2Xd r0;
  if (!full.residuals(values, r0))
    throw std::runtime_error("bootstrap: the model is not finite at a minimum");
  const Eigen::Index n = r0.cols();
  std::vector<Eigen::Matrix2Xd> J(static_cast<std::size_t>(p));
  for (Eigen::Index a = 0; a < p; ++a) {
    const auto i = static_cast<std::size_t>(free_index[static_cast<std::size_t>(a)]);
    Vector up = m.u, down = m.u;
    const double hi = std::min(m.u[i] + kJacobianStep, 1.0);
    const double lo = std::max(m.u[i] - kJacobianStep, -1.0);
    up[i] = hi;
    down[i] = lo;
    Eigen::Matrix2Xd rp, rm;
    if (!full.residuals(scaling.to_physical(up), rp) ||
        !full.residuals(scaling.to_physical(down), rm))
      throw std::runtime_error("bootstrap: the model is not finite beside a minimum");
    J[static_cast<std::size_t>(a)] = (rp - rm) / (hi - lo);
  }
  m.H.assign(static_cast<std::size_t>(groups), Eigen::MatrixXd::Zero(p, p));
  m.g.assign(static_cast<std::size_t>(groups), Eigen::VectorXd::Zero(p));
  m.c.assign(static_cast<std::size_t>(groups), 0.0);
  Eigen::MatrixXd Jk(2, p);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double s = r0.col(k).squaredNorm();
    double rho[3] = {s, 1.0, 0.0};
    if (loss) loss->Evaluate(s, rho);
    for (Eigen::Index a = 0; a < p; ++a) Jk.col(a) = J[static_cast<std::size_t>(a)].col(k);
    const auto gk = static_cast<std::size_t>(group[static_cast<std::size_t>(k)]);
    // Written out: Eigen's dynamic products here trip GCC 12's -Wmaybe-uninitialized (AVX-512).
    for (Eigen::Index a = 0; a < p; ++a) {
      m.g[gk](a) += rho[1] * (Jk(0, a) * r0(0, k) + Jk(1, a) * r0(1, k));
      for (Eigen::Index b = 0; b < p; ++b)
        m.H[gk](a, b) += rho[1] * (Jk(0, a) * Jk(0, b) + Jk(1, a) * Jk(1, b));
    }
    m.c[gk] += rho[0];
  }
  return m;
}

// -H^-1 g by Cholesky, written out: Eigen's dynamic LDLT trips GCC 12's
// -Wmaybe-uninitialized under AVX-512. H is symmetric positive semi-definite (J^T W J, W >= 0);
// a non-positive pivot (a direction the data do not see) gets no step.
Eigen::VectorXd newton_step(const Eigen::MatrixXd& H, const Eigen::VectorXd& g) {
  const Eigen::Index p = H.rows();
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(p, p);
  std::vector<bool> flat(static_cast<std::size_t>(p), false);
  for (Eigen::Index j = 0; j < p; ++j) {
    double d = H(j, j);
    for (Eigen::Index k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!(d > 0)) {
      flat[static_cast<std::size_t>(j)] = true;
      continue;
    }
    L(j, j) = std::sqrt(d);
    for (Eigen::Index i = j + 1; i < p; ++i) {
      double v = H(i, j);
      for (Eigen::Index k = 0; k < j; ++k) v -= L(i, k) * L(j, k);
      L(i, j) = v / L(j, j);
    }
  }
  Eigen::VectorXd y = Eigen::VectorXd::Zero(p), x = Eigen::VectorXd::Zero(p);
  for (Eigen::Index i = 0; i < p; ++i) {
    if (flat[static_cast<std::size_t>(i)]) continue;
    double v = -g(i);
    for (Eigen::Index k = 0; k < i; ++k) v -= L(i, k) * y(k);
    y(i) = v / L(i, i);
  }
  for (Eigen::Index i = p; i-- > 0;) {
    if (flat[static_cast<std::size_t>(i)]) continue;
    double v = y(i);
    for (Eigen::Index k = i + 1; k < p; ++k) v -= L(k, i) * x(k);
    x(i) = v / L(i, i);
  }
  return x;
}

}  // namespace

BootstrapResult bootstrap(const FitProblem& problem, const FitOptions& options,
                          const FitResult& result, const BootstrapOptions& bopt) {
  bopt.validate();
  if (result.minima.empty())
    throw std::invalid_argument("bootstrap minima = 0: needs a finished fit (FitResult::minima)");
  const auto t0 = Clock::now();
  BootstrapResult out;
  out.resamples = bopt.resamples;
  out.method = bopt.method;
  out.seed = bopt.seed;
  const std::vector<int> group = observation_groups(problem, out.groups);
  std::vector<std::vector<int>> members(static_cast<std::size_t>(out.groups));
  for (std::size_t k = 0; k < group.size(); ++k)
    members[static_cast<std::size_t>(group[k])].push_back(static_cast<int>(k));

  const ParameterSet& set = problem.parameters;
  const Scaling scaling(set);
  std::vector<int> free_index;
  for (int i = 0; i < kParamCount; ++i)
    if (set.spec[static_cast<std::size_t>(i)].free) free_index.push_back(i);
  const std::unique_ptr<ceres::LossFunction> loss = make_loss(options.loss);
  const std::size_t basins = std::min(result.minima.size(), static_cast<std::size_t>(bopt.basins));
  const Evaluator full(problem, strided(problem.observation_count(), 0), options.increments,
                       options.fault_blend);

  std::vector<BasinModel> models;
  if (bopt.method == BootstrapMethod::linearized)
    for (std::size_t b = 0; b < basins; ++b)
      models.push_back(basin_model(full, scaling, loss.get(), free_index, result.minima[b].values,
                                   group, out.groups));

  std::mt19937_64 rng(bopt.seed);
  std::uniform_int_distribution<int> draw(0, out.groups - 1);
  std::vector<int> basin_count(result.minima.size(), 0);
  std::vector<int> multiplicity(static_cast<std::size_t>(out.groups));
  const auto p = static_cast<Eigen::Index>(free_index.size());
  for (int s = 0; s < bopt.resamples; ++s) {
    std::fill(multiplicity.begin(), multiplicity.end(), 0);
    for (int d = 0; d < out.groups; ++d) ++multiplicity[static_cast<std::size_t>(draw(rng))];
    double best_cost = std::numeric_limits<double>::infinity();
    std::size_t best_basin = 0;
    Vector best_u = scaling.to_scaled(result.minima.front().values);
    if (bopt.method == BootstrapMethod::linearized) {
      for (std::size_t b = 0; b < basins; ++b) {
        const BasinModel& m = models[b];
        Eigen::MatrixXd H = Eigen::MatrixXd::Zero(p, p);
        Eigen::VectorXd g = Eigen::VectorXd::Zero(p);
        double c = 0;
        for (std::size_t q = 0; q < multiplicity.size(); ++q) {
          const int k = multiplicity[q];
          if (k == 0) continue;
          H += k * m.H[q];
          g += k * m.g[q];
          c += k * m.c[q];
        }
        // A flat direction (a parameter the data do not see) is kept still by a ridge of
        // 1e-12 of the mean curvature, far below any resolved one.
        H.diagonal().array() += 1e-12 * std::max(H.trace() / static_cast<double>(p), 1e-300);
        Eigen::VectorXd step = newton_step(H, g);
        Vector u = m.u;
        for (Eigen::Index a = 0; a < p; ++a) {
          const auto i = static_cast<std::size_t>(free_index[static_cast<std::size_t>(a)]);
          u[i] = std::clamp(m.u[i] + step(a), -1.0, 1.0);
          step(a) = u[i] - m.u[i];  // the projected step
        }
        double cost = 0.5 * c;
        for (Eigen::Index a = 0; a < p; ++a) {
          cost += g(a) * step(a);
          for (Eigen::Index b = 0; b < p; ++b) cost += 0.5 * step(a) * H(a, b) * step(b);
        }
        if (cost < best_cost) {
          best_cost = cost;
          best_basin = b;
          best_u = u;
        }
      }
    } else {
      std::vector<int> subset;
      for (std::size_t q = 0; q < multiplicity.size(); ++q)
        for (int k = 0; k < multiplicity[q]; ++k)
          subset.insert(subset.end(), members[q].begin(), members[q].end());
      std::sort(subset.begin(), subset.end());
      const Evaluator resampled(problem, std::move(subset), options.increments,
                                options.fault_blend);
      for (std::size_t b = 0; b < basins; ++b) {
        const Solved sol = polish(problem, resampled, scaling, options, loss.get(),
                                  scaled_start(scaling, set, result.minima[b].values), Mask{},
                                  bopt.polish_iterations);
        if (sol.cost < best_cost) {
          best_cost = sol.cost;
          best_basin = b;
          best_u = sol.u;
        }
      }
    }
    ++basin_count[best_basin];
    out.samples.push_back(scaling.to_physical(best_u));
  }
  for (int c : basin_count)
    out.basin_fraction.push_back(static_cast<double>(c) / static_cast<double>(bopt.resamples));
  for (int i : free_index) {
    std::vector<double> v;
    for (const Vector& x : out.samples) v.push_back(x[static_cast<std::size_t>(i)]);
    std::sort(v.begin(), v.end());
    BootstrapInterval& b = out.interval[static_cast<std::size_t>(i)];
    b.median = quantile(v, 0.5);
    b.ci68 = {quantile(v, 0.16), quantile(v, 0.84)};
    b.ci95 = {quantile(v, 0.025), quantile(v, 0.975)};
  }
  out.seconds = seconds_since(t0);
  return out;
}

}  // namespace tridem::fit
