// Intervals and tests on ensembles over packings (stats.hpp).
#include <algorithm>
#include <limits>
#include <map>
#include <numeric>

#include "study/verdicts/stats.hpp"

namespace tridem::verdicts {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Two-sided p of a t statistic; an infinite |t| (no scatter, a real difference) gives 0.
double two_sided(double t, double df) {
  if (std::isinf(t)) return 0;
  return 2 * student_t_cdf(-std::abs(t), df);
}

}  // namespace

Interval t_interval(const Stats& s, double level) {
  if (s.n < 2 || !std::isfinite(s.sd) || !(level > 0 && level < 1)) return {};
  const double half =
      student_t_quantile(0.5 * (1 + level), s.n - 1) * s.sd / std::sqrt(static_cast<double>(s.n));
  return {s.mean - half, s.mean + half};
}

TestResult one_sample_t(const Stats& s, double mu) {
  TestResult r;
  if (s.n < 2 || !std::isfinite(s.sd) || !std::isfinite(s.mean) || !std::isfinite(mu)) return r;
  r.df = s.n - 1;
  const double d = s.mean - mu, se = standard_error(s);
  if (se == 0) {
    if (d == 0) return r;
    r.statistic = d > 0 ? kInf : -kInf;
  } else {
    r.statistic = d / se;
  }
  r.p = two_sided(r.statistic, r.df);
  return r;
}

TestResult welch_t(const Stats& a, const Stats& b) {
  TestResult r;
  if (a.n < 2 || b.n < 2 || !std::isfinite(a.sd) || !std::isfinite(b.sd) ||
      !std::isfinite(a.mean) || !std::isfinite(b.mean))
    return r;
  const double va = a.sd * a.sd / a.n, vb = b.sd * b.sd / b.n, d = b.mean - a.mean;
  if (va + vb == 0) {
    if (d == 0) return r;
    r.df = a.n + b.n - 2;
    r.statistic = d > 0 ? kInf : -kInf;
    r.p = 0;
    return r;
  }
  r.df = (va + vb) * (va + vb) / (va * va / (a.n - 1) + vb * vb / (b.n - 1));
  r.statistic = d / std::sqrt(va + vb);
  r.p = two_sided(r.statistic, r.df);
  return r;
}

std::vector<double> holm_adjusted(std::span<const double> p) {
  std::vector<double> out(p.size(), NAN);
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::isfinite(p[i])) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](auto i, auto j) { return p[i] < p[j]; });
  const double m = static_cast<double>(order.size());
  double running = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    running = std::max(running, std::min(1.0, (m - static_cast<double>(k)) * p[order[k]]));
    out[order[k]] = running;
  }
  return out;
}

SlopeTest ols_slope(std::span<const double> x, std::span<const double> y, double level) {
  SlopeTest r;
  std::vector<double> xs, ys;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i])) xs.push_back(x[i]), ys.push_back(y[i]);
  r.n = static_cast<int>(xs.size());
  if (r.n < 3) return r;
  const double mx = std::accumulate(xs.begin(), xs.end(), 0.0) / r.n,
               my = std::accumulate(ys.begin(), ys.end(), 0.0) / r.n;
  double sxx = 0, sxy = 0;
  for (int i = 0; i < r.n; ++i)
    sxx += (xs[i] - mx) * (xs[i] - mx), sxy += (xs[i] - mx) * (ys[i] - my);
  if (!(sxx > 0)) return r;
  r.slope = sxy / sxx;
  double sse = 0;
  for (int i = 0; i < r.n; ++i) {
    const double e = ys[i] - my - r.slope * (xs[i] - mx);
    sse += e * e;
  }
  const double df = r.n - 2;
  r.se = std::sqrt(sse / df / sxx);
  const double half = student_t_quantile(0.5 * (1 + level), df) * r.se;
  r.lo = r.slope - half, r.hi = r.slope + half;
  if (r.se == 0)
    r.p = r.slope == 0 ? NAN : 0;
  else
    r.p = two_sided(r.slope / r.se, df);
  return r;
}

JTTest jonckheere_terpstra(const std::vector<std::vector<double>>& groups) {
  JTTest r;
  std::vector<std::vector<double>> g;
  for (const auto& group : groups) {
    std::vector<double> finite;
    std::copy_if(group.begin(), group.end(), std::back_inserter(finite),
                 [](double v) { return std::isfinite(v); });
    if (!finite.empty()) g.push_back(std::move(finite));
  }
  if (g.size() < 2) return r;
  double j = 0;
  for (std::size_t a = 0; a < g.size(); ++a)
    for (std::size_t b = a + 1; b < g.size(); ++b)
      for (double u : g[a])
        for (double v : g[b]) j += v > u ? 1.0 : v == u ? 0.5 : 0.0;
  // Group sizes n_i and tie-group sizes t_j of the pooled values.
  double big_n = 0, sum_n2 = 0, n_a = 0, n_b = 0, n_c = 0;
  std::map<double, double> ties;
  for (const auto& group : g) {
    const double n = static_cast<double>(group.size());
    big_n += n, sum_n2 += n * n;
    n_a += n * (n - 1) * (2 * n + 5), n_b += n * (n - 1) * (n - 2), n_c += n * (n - 1);
    for (double v : group) ties[v] += 1;
  }
  double t_a = 0, t_b = 0, t_c = 0;
  for (const auto& [value, t] : ties)
    t_a += t * (t - 1) * (2 * t + 5), t_b += t * (t - 1) * (t - 2), t_c += t * (t - 1);
  const double n = big_n;
  r.statistic = j;
  r.mean = (n * n - sum_n2) / 4;
  r.variance = (n * (n - 1) * (2 * n + 5) - n_a - t_a) / 72 +
               (n > 2 ? n_b * t_b / (36 * n * (n - 1) * (n - 2)) : 0.0) +
               n_c * t_c / (8 * n * (n - 1));
  if (!(r.variance > 0)) return r;
  r.z = (j - r.mean) / std::sqrt(r.variance);
  r.p_increasing = normal_cdf(-r.z);
  return r;
}

}  // namespace tridem::verdicts
