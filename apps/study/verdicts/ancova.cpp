#include "study/verdicts/ancova.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace tridem::verdicts {

double f_survival(double f, double d1, double d2) {
  if (!(d1 > 0) || !(d2 > 0) || !(f >= 0)) return NAN;
  if (std::isinf(f)) return 0;
  return incomplete_beta(0.5 * d2, 0.5 * d1, d2 / (d2 + d1 * f));
}

namespace {

struct Fit {
  Eigen::VectorXd beta;
  Eigen::MatrixXd inverse_normal;  // (X^T X)^-1
  double rss = NAN;
  int p = 0;
  bool ok = false;
};

Fit least_squares(const Eigen::MatrixXd& X, const Eigen::VectorXd& y) {
  Fit f;
  f.p = static_cast<int>(X.cols());
  const Eigen::MatrixXd normal = X.transpose() * X;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(normal);
  if (lu.rank() < f.p || X.rows() <= f.p) return f;  // collinear, or no residual df
  f.inverse_normal = lu.inverse();
  f.beta = f.inverse_normal * (X.transpose() * y);
  f.rss = (y - X * f.beta).squaredNorm();
  f.ok = true;
  return f;
}

TestResult nested(const Fit& small, const Fit& big, int n, double& df2) {
  TestResult t;
  if (!small.ok || !big.ok) return t;
  t.df = big.p - small.p;
  df2 = n - big.p;
  if (big.rss == 0) {
    t.statistic = small.rss > 0 ? INFINITY : NAN;
    t.p = small.rss > 0 ? 0 : NAN;
    return t;
  }
  t.statistic = std::max(0.0, (small.rss - big.rss) / t.df) / (big.rss / df2);
  t.p = f_survival(t.statistic, t.df, df2);
  return t;
}

}  // namespace

CollapseTest collapse_test(const std::vector<double>& x, const std::vector<double>& y,
                           const std::vector<int>& group, double level) {
  CollapseTest r;
  std::vector<int> keep;
  int groups = 0;
  for (std::size_t i = 0; i < x.size() && i < y.size() && i < group.size(); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i]) && group[i] >= 0) {
      keep.push_back(static_cast<int>(i));
      groups = std::max(groups, group[i] + 1);
    }
  const int n = static_cast<int>(keep.size());
  r.n = n;
  r.groups = groups;
  if (groups < 2) return r;
  Eigen::VectorXd yv(n);
  Eigen::MatrixXd X0(n, 2), X1(n, 1 + groups), X2(n, 2 * groups);
  X1.setZero();
  X2.setZero();
  for (int k = 0; k < n; ++k) {
    const int i = keep[k], g = group[i];
    yv[k] = y[i];
    X0(k, 0) = 1, X0(k, 1) = x[i];
    X1(k, 0) = 1, X1(k, 1) = x[i];
    if (g > 0) X1(k, 1 + g) = 1;
    X2(k, 2 * g) = 1, X2(k, 2 * g + 1) = x[i];
  }
  const Fit m0 = least_squares(X0, yv), m1 = least_squares(X1, yv), m2 = least_squares(X2, yv);
  r.offsets = nested(m0, m1, n, r.offsets_df2);
  r.lines = nested(m0, m2, n, r.lines_df2);
  if (!m1.ok) return r;
  const double df = n - m1.p, s2 = m1.rss / df, t = student_t_quantile(0.5 * (1 + level), df);
  auto interval = [&](int j) {
    const double half = t * std::sqrt(s2 * m1.inverse_normal(j, j));
    return Interval{m1.beta[j] - half, m1.beta[j] + half};
  };
  r.slope = m1.beta[1];
  r.slope_ci = interval(1);
  for (int g = 1; g < groups; ++g) {
    r.offset.push_back(m1.beta[1 + g]);
    r.offset_ci.push_back(interval(1 + g));
  }
  return r;
}

}  // namespace tridem::verdicts
