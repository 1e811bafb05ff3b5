#pragma once
// Internal to fit/src: a problem's observations restricted to a subset, evaluated in double
// precision (the global stage, rms, the map, the profile's yardstick), and the small helpers
// every stage shares.
#include <chrono>
#include <memory>
#include <vector>

#include <ceres/loss_function.h>

#include <Eigen/Core>
#include <trishear/trishear.hpp>

#include "fit/problem.hpp"

namespace tridem::fit::detail {

using Clock = std::chrono::steady_clock;
[[nodiscard]] double seconds_since(Clock::time_point t0);

// Indices 0, stride, 2 stride, ... of every stride-th observation, stride = subset_stride(n,
// limit).
[[nodiscard]] std::vector<int> strided(int n, int limit);

[[nodiscard]] std::unique_ptr<ceres::LossFunction> make_loss(const RobustLoss& loss);

// Threads of the Ceres evaluations and the map: FitOptions::threads, or for 0 OpenMP's default
// (OMP_NUM_THREADS, else one per core).
[[nodiscard]] int thread_count(const FitOptions& options);

// Trace mode: a restored bed's least-squares straight line y = a + b (x - x_ref)
// (Allmendinger 1998); a growth bed's level a (b = 0).
struct Line {
  double a = 0, b = 0;
};

class Evaluator {
 public:
  // fault_blend: pairs mode, see fault_blended_misfit (0: the plain misfit).
  Evaluator(const FitProblem& problem, std::vector<int> subset, int increments, double fault_blend);

  struct BedGroup {
    int bed = 0;
    bool known = false;
    double elevation = 0;
    bool growth = false;         // a growth bed: restored by the slip after its deposition,
    double deposition_slip = 0;  // ... flat (level a nuisance unless known); 0 pre-growth
    double x_ref = 0;
    std::vector<int> cols;  // columns of traced()
    // Nuisance values of its line: a pre-growth bed's (a, b), counted for every such bed as the
    // covariance always has; a growth bed's level (none when known).
    [[nodiscard]] int nuisance() const { return growth ? (known ? 0 : 1) : 2; }
  };

  [[nodiscard]] int size() const { return static_cast<int>(subset_.size()); }
  [[nodiscard]] const std::vector<BedGroup>& beds() const { return beds_; }
  [[nodiscard]] const Eigen::Matrix2Xd& observed() const { return observed_; }  // pairs, velocity
  [[nodiscard]] const Eigen::Matrix2Xd& traced() const { return traced_; }      // trace points
  [[nodiscard]] double slip_start_fraction(Eigen::Index k) const { return slip_start_fraction_(k); }
  [[nodiscard]] const Eigen::Matrix2Xd& initial() const { return initial_; }
  [[nodiscard]] double slip_fraction(Eigen::Index k) const { return slip_fraction_(k); }
  [[nodiscard]] double fault_blend() const { return fault_blend_; }
  [[nodiscard]] int increments() const { return integration_.increments; }

  // Residual blocks as columns at physical values v: pairs/velocity 2 x n, traces 1 x n (row 1
  // zero); a pairs fit with traces: the pairs' columns, then the traces'. Returns false when the
  // model produced a non-finite value.
  bool residuals(const Vector& v, Eigen::Matrix2Xd& r) const;
  // Lines of the unknown-elevation beds after restoring with v (the polish's start values).
  [[nodiscard]] std::vector<Line> lines(const Vector& v) const;
  // Nuisance values of the beds' lines (BedGroup::nuisance), for the covariance's count.
  [[nodiscard]] int nuisance_count() const;

 private:
  // Point by point on the calling thread: an OpenMP team forked on every objective evaluation
  // of the global stage made it 20 times slower on the loaded 2-core machine (0.26 -> 5.4 s).
  [[nodiscard]] Eigen::Matrix2Xd restore(const trishear::Params<double>& p, double slip) const;
  // Growth observations and a pairs fit's traces, out of line (evaluator.cpp).
  [[nodiscard]] Eigen::Vector2d growth_pair(const trishear::Params<double>& p, double slip,
                                            Eigen::Index k) const;
  void restore_growth(const trishear::Params<double>& p, double slip, Eigen::Matrix2Xd& out) const;
  void pair_fit_traces(const trishear::Params<double>& p, double slip, Eigen::Matrix2Xd& r) const;

  const FitProblem& problem_;
  std::vector<int> subset_;
  trishear::Integration integration_;
  double fault_blend_;
  Eigen::Matrix2Xd initial_, observed_;
  Eigen::VectorXd slip_fraction_;        // pairs mode: fraction of the slip parameter per column
  Eigen::VectorXd slip_start_fraction_;  // pairs mode: ... at which it starts (0: at slip 0)
  Eigen::Matrix2Xd traced_;              // trace points (trace mode, or a pairs fit's traces)
  std::vector<BedGroup> beds_;
  bool has_growth_beds_ = false;
};

// Ceres' cost, 0.5 * sum_blocks rho(|r_block|^2), on a residual matrix.
[[nodiscard]] double robust_cost(const Eigen::Matrix2Xd& r, const ceres::LossFunction* loss);
// sqrt(sum of squared residual components / number of blocks).
[[nodiscard]] double rms_of(const Eigen::Matrix2Xd& r);
// rms of `ev` at v, NaN where the model is not finite.
[[nodiscard]] double rms_at(const Evaluator& ev, const Vector& v);

}  // namespace tridem::fit::detail
