#include "evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <omp.h>

#include "fit/residuals.hpp"

namespace tridem::fit::detail {
namespace {

Line fit_line(const Eigen::Matrix2Xd& restored, const std::vector<int>& cols, double x_ref) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(cols.size());
  for (int c : cols) {
    const double x = restored(0, c) - x_ref, y = restored(1, c);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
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

}  // namespace

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::vector<int> strided(int n, int limit) {
  const int stride = subset_stride(n, limit);
  std::vector<int> idx;
  idx.reserve(static_cast<std::size_t>((n + stride - 1) / stride));
  for (int k = 0; k < n; k += stride) idx.push_back(k);
  return idx;
}

std::unique_ptr<ceres::LossFunction> make_loss(const RobustLoss& loss) {
  switch (loss.kind) {
    case RobustLoss::Kind::none:
      return nullptr;
    case RobustLoss::Kind::huber:
      return std::make_unique<ceres::HuberLoss>(loss.scale);
    case RobustLoss::Kind::soft_l1:
      return std::make_unique<ceres::SoftLOneLoss>(loss.scale);
    case RobustLoss::Kind::cauchy:
      return std::make_unique<ceres::CauchyLoss>(loss.scale);
    case RobustLoss::Kind::arctan:
      return std::make_unique<ceres::ArctanLoss>(loss.scale);
    case RobustLoss::Kind::tukey:
      return std::make_unique<ceres::TukeyLoss>(loss.scale);
  }
  return nullptr;
}

int thread_count(const FitOptions& options) {
  return options.threads > 0 ? options.threads : std::max(1, omp_get_max_threads());
}

Evaluator::Evaluator(const FitProblem& problem, std::vector<int> subset, int increments,
                     double fault_blend)
    : problem_(problem), subset_(std::move(subset)), fault_blend_(fault_blend) {
  integration_.increments = increments;
  std::vector<int> trace_subset;  // indices into problem.traces
  if (problem.mode == Mode::pairs) {
    // Observations 0 .. n_pairs - 1 are the pairs, the rest the traces (FitProblem::traces).
    const auto n_pairs = static_cast<int>(problem.pairs.initial.cols());
    std::vector<int> pair_subset;
    for (int k : subset_)
      (k < n_pairs ? pair_subset : trace_subset).push_back(k < n_pairs ? k : k - n_pairs);
    initial_.resize(2, static_cast<Eigen::Index>(pair_subset.size()));
    observed_.resize(2, initial_.cols());
    slip_fraction_.setOnes(initial_.cols());
    slip_start_fraction_.setZero(initial_.cols());
    const bool fractions = problem.pairs.slip_fraction.size() != 0;
    const bool starts = problem.pairs.slip_start_fraction.size() != 0;
    for (std::size_t k = 0; k < pair_subset.size(); ++k) {
      const auto c = static_cast<Eigen::Index>(k);
      initial_.col(c) = problem.pairs.initial.col(pair_subset[k]);
      observed_.col(c) = problem.pairs.observed.col(pair_subset[k]);
      if (fractions) slip_fraction_(c) = problem.pairs.slip_fraction(pair_subset[k]);
      if (starts) slip_start_fraction_(c) = problem.pairs.slip_start_fraction(pair_subset[k]);
    }
  } else if (problem.mode == Mode::velocity) {
    initial_.resize(2, static_cast<Eigen::Index>(subset_.size()));
    observed_.resize(2, initial_.cols());
    for (std::size_t k = 0; k < subset_.size(); ++k) {
      initial_.col(static_cast<Eigen::Index>(k)) = problem.velocity.position.col(subset_[k]);
      observed_.col(static_cast<Eigen::Index>(k)) = problem.velocity.displacement.col(subset_[k]);
    }
  } else {
    trace_subset = subset_;
  }
  traced_.resize(2, static_cast<Eigen::Index>(trace_subset.size()));
  std::map<int, int> bed_index;
  for (std::size_t k = 0; k < trace_subset.size(); ++k) {
    traced_.col(static_cast<Eigen::Index>(k)) = problem.traces.xy.col(trace_subset[k]);
    const int bed = problem.traces.bed[static_cast<std::size_t>(trace_subset[k])];
    auto [it, inserted] = bed_index.emplace(bed, static_cast<int>(beds_.size()));
    if (inserted) {
      BedGroup g;
      g.bed = bed;
      const auto e = problem.traces.elevation.find(bed);
      g.known = e != problem.traces.elevation.end();
      g.elevation = g.known ? e->second : 0.0;
      const auto d = problem.traces.deposition_slip.find(bed);
      g.growth = d != problem.traces.deposition_slip.end();
      g.deposition_slip = g.growth ? d->second : 0.0;
      beds_.push_back(g);
    }
    beds_[static_cast<std::size_t>(it->second)].cols.push_back(static_cast<int>(k));
  }
  for (auto& g : beds_) {
    double sum = 0;
    for (int c : g.cols) sum += traced_(0, c);
    g.x_ref = sum / static_cast<double>(g.cols.size());
    has_growth_beds_ = has_growth_beds_ || g.growth;
  }
}

// A growth bed's restored level: the mean restored y (its line is flat). Out of line, like every
// growth path here: the pre-growth loops keep the code the compiler made of them
// (fit/residuals.hpp).
namespace {
[[gnu::noinline]] Line growth_level(const Eigen::Matrix2Xd& restored,
                                    const std::vector<int>& cols) {
  double sum = 0;
  for (int c : cols) sum += restored(1, c);
  return Line{sum / static_cast<double>(cols.size()), 0.0};
}
}  // namespace

bool Evaluator::residuals(const Vector& v, Eigen::Matrix2Xd& r) const {
  const trishear::Params<double> p = trishear_params(v);
  switch (problem_.mode) {
    case Mode::pairs:
      r.resize(2, initial_.cols() + traced_.cols());
      for (Eigen::Index k = 0; k < initial_.cols(); ++k) {
        if (slip_start_fraction_(k) != 0.0) {
          r.col(k) = growth_pair(p, v[kSlip], k);
          continue;
        }
        const Eigen::Vector2d x0 = initial_.col(k);
        const double slip = slip_fraction_(k) * v[kSlip];
        const Eigen::Vector2d x = trishear::forward(p, slip, x0, integration_);
        r.col(k) = fault_blended_misfit(p, slip, x, observed_.col(k), fault_blend_);
      }
      if (traced_.cols() != 0) pair_fit_traces(p, v[kSlip], r);
      break;
    case Mode::velocity:
      r.resize(2, initial_.cols());
      for (Eigen::Index k = 0; k < initial_.cols(); ++k) {
        const Eigen::Vector2d x = initial_.col(k);
        r.col(k) = v[kSlip] * trishear::velocity(p, 0.0, x, 1.0) - observed_.col(k);
      }
      break;
    case Mode::traces: {
      const Eigen::Matrix2Xd restored = restore(p, v[kSlip]);
      r.setZero(2, restored.cols());
      for (const auto& g : beds_) {
        if (g.known) {
          for (int c : g.cols) r(0, c) = restored(1, c) - g.elevation;
        } else {
          const Line line =
              g.growth ? growth_level(restored, g.cols) : fit_line(restored, g.cols, g.x_ref);
          for (int c : g.cols)
            r(0, c) = restored(1, c) - (line.a + line.b * (restored(0, c) - g.x_ref));
        }
      }
      break;
    }
  }
  return r.allFinite();
}

std::vector<Line> Evaluator::lines(const Vector& v) const {
  const Eigen::Matrix2Xd restored = restore(trishear_params(v), v[kSlip]);
  std::vector<Line> out;
  for (const auto& g : beds_)
    out.push_back(g.known ? Line{}
                          : (g.growth ? growth_level(restored, g.cols)
                                      : fit_line(restored, g.cols, g.x_ref)));
  return out;
}

int Evaluator::nuisance_count() const {
  int n = 0;
  for (const auto& g : beds_) n += g.nuisance();
  return n;
}

Eigen::Matrix2Xd Evaluator::restore(const trishear::Params<double>& p, double slip) const {
  Eigen::Matrix2Xd out(2, traced_.cols());
  for (Eigen::Index k = 0; k < traced_.cols(); ++k) {
    const Eigen::Vector2d x = traced_.col(k);
    out.col(k) = trishear::backward(p, slip, x, integration_);
  }
  if (has_growth_beds_) restore_growth(p, slip, out);
  return out;
}

[[gnu::noinline]] Eigen::Vector2d Evaluator::growth_pair(const trishear::Params<double>& p,
                                                         double slip, Eigen::Index k) const {
  const Eigen::Vector2d x0 = initial_.col(k);
  return growth_pair_misfit(p, slip, slip_start_fraction_(k), slip_fraction_(k), x0,
                            observed_.col(k), integration_, fault_blend_);
}

// A growth bed's points restored by the slip after their deposition (restore() moved them by all of
// it).
[[gnu::noinline]] void Evaluator::restore_growth(const trishear::Params<double>& p, double slip,
                                                 Eigen::Matrix2Xd& out) const {
  for (const auto& g : beds_)
    if (g.growth)
      for (int c : g.cols)
        out.col(c) =
            restored_growth_point(p, slip, g.deposition_slip, traced_.col(c), integration_);
}

// A pairs fit's traces, in the residual columns after the pairs'.
[[gnu::noinline]] void Evaluator::pair_fit_traces(const trishear::Params<double>& p, double slip,
                                                  Eigen::Matrix2Xd& r) const {
  const Eigen::Index first = initial_.cols();
  r.rightCols(traced_.cols()).setZero();
  const Eigen::Matrix2Xd restored = restore(p, slip);
  for (const auto& g : beds_) {
    if (g.known) {
      for (int c : g.cols) r(0, first + c) = restored(1, c) - g.elevation;
    } else {
      const Line line =
          g.growth ? growth_level(restored, g.cols) : fit_line(restored, g.cols, g.x_ref);
      for (int c : g.cols)
        r(0, first + c) = restored(1, c) - (line.a + line.b * (restored(0, c) - g.x_ref));
    }
  }
}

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

double rms_at(const Evaluator& ev, const Vector& v) {
  Eigen::Matrix2Xd r;
  return ev.residuals(v, r) ? rms_of(r) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace tridem::fit::detail
