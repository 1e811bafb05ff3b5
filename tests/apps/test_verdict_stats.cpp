// The verdicts' distributions and tests (apps/study/verdicts/stats.hpp) against table values of
// Student's t (e.g. Abramowitz & Stegun table 26.10: t_{0.975,4} = 2.776445), closed forms
// (df 1: Cauchy; df 2: F(t) = 1/2 + t / (2 sqrt(2 + t^2))), hand-computed examples and, for the
// Jonckheere-Terpstra variance with ties, the exact permutation distribution.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "study/verdicts/stats.hpp"

using namespace tridem::verdicts;

namespace {
const double kPi = std::acos(-1.0);
}

TEST_CASE("verdict stats: the regularised incomplete beta function's closed forms",
          "[verdicts][stats]") {
  for (double x : {0.0, 0.1, 0.37, 0.5, 0.93, 1.0}) {
    CHECK(incomplete_beta(1, 1, x) == Approx(x).margin(1e-14));
    CHECK(incomplete_beta(3.5, 1, x) == Approx(std::pow(x, 3.5)).margin(1e-13));
    CHECK(incomplete_beta(1, 4, x) == Approx(1 - std::pow(1 - x, 4)).margin(1e-13));
  }
  CHECK(incomplete_beta(7.3, 7.3, 0.5) == Approx(0.5).margin(1e-13));
  CHECK(std::isnan(incomplete_beta(0, 1, 0.5)));
  CHECK(std::isnan(incomplete_beta(1, 1, 1.5)));
}

TEST_CASE("verdict stats: Student t quantiles against the table and the df 1, 2 closed forms",
          "[verdicts][stats]") {
  struct Row {
    double p, df, t;
  };
  // Two-sided 95 % and one-sided 95 % / 99.5 % points (A&S table 26.10, 6 decimals).
  const Row table[] = {{0.975, 4, 2.776445}, {0.975, 9, 2.262157},  {0.975, 8, 2.306004},
                       {0.95, 10, 1.812461}, {0.975, 30, 2.042272}, {0.995, 1, 63.656741},
                       {0.975, 3, 3.182446}, {0.995, 4, 4.604095}};
  for (const Row& r : table) {
    CHECK(student_t_quantile(r.p, r.df) == Approx(r.t).margin(1e-6));
    CHECK(student_t_cdf(r.t, r.df) == Approx(r.p).margin(1e-7));
    CHECK(student_t_quantile(1 - r.p, r.df) == Approx(-r.t).margin(1e-6));
  }
  for (double p : {0.6, 0.84, 0.975}) {
    CHECK(student_t_quantile(p, 1) == Approx(std::tan(kPi * (p - 0.5))).epsilon(1e-10));
    const double u = 2 * p - 1;  // df 2: t^2 = 2 u^2 / (1 - u^2)
    CHECK(student_t_quantile(p, 2) == Approx(std::sqrt(2 * u * u / (1 - u * u))).epsilon(1e-10));
  }
  CHECK(student_t_cdf(0, 5) == Approx(0.5).margin(1e-15));
  CHECK(student_t_cdf(INFINITY, 5) == 1);
  // Large df tends to the normal: t_{0.975,1e6} = 1.959966 (z_{0.975} = 1.959964).
  CHECK(student_t_quantile(0.975, 1e6) == Approx(1.959966).margin(2e-6));
  CHECK(normal_cdf(1.959964) == Approx(0.975).margin(1e-7));
  CHECK(std::isnan(student_t_cdf(1, 0)));
  CHECK(std::isnan(student_t_quantile(1, 4)));
}

TEST_CASE("verdict stats: t intervals of a mean with n - 1 df (68 and 95 %)", "[verdicts][stats]") {
  const Stats five{10, 2, 5};
  const Interval i95 = t_interval(five, 0.95);
  CHECK(i95.lo == Approx(10 - 2.776445 * 2 / std::sqrt(5.0)).margin(1e-6));
  CHECK(i95.hi == Approx(10 + 2.776445 * 2 / std::sqrt(5.0)).margin(1e-6));
  // n = 3 (df 2), 68 %: the 0.84 point of df 2 in closed form.
  const double u = 0.68, t84 = std::sqrt(2 * u * u / (1 - u * u));
  const Interval i68 = t_interval(Stats{1, 0.3, 3}, 0.68);
  CHECK(i68.hi - 1 == Approx(t84 * 0.3 / std::sqrt(3.0)).epsilon(1e-10));
  CHECK(std::isnan(t_interval(Stats{1, NAN, 1}, 0.95).lo));
}

TEST_CASE("verdict stats: one-sample t and Welch's test, p at the table's 5 % points",
          "[verdicts][stats]") {
  // mean 1 +- 1 (5) against mu = 1 - t_{0.975,4} / sqrt 5: T = t_{0.975,4}, p = 0.05.
  const TestResult one = one_sample_t(Stats{1, 1, 5}, 1 - 2.776445 / std::sqrt(5.0));
  CHECK(one.df == 4);
  CHECK(one.statistic == Approx(2.776445).epsilon(1e-12));
  CHECK(one.p == Approx(0.05).margin(1e-6));
  CHECK(one_sample_t(Stats{3, 0, 4}, 2).p == 0);  // no scatter, a real difference
  CHECK(std::isnan(one_sample_t(Stats{3, 0, 4}, 3).p));
  CHECK(std::isnan(one_sample_t(Stats{3, NAN, 1}, 2).p));
  // Equal sd and n: Welch-Satterthwaite df = 2 (n - 1) = 8; difference t_{0.975,8} sqrt(2/5).
  const Stats a{0, 1, 5}, b{2.306004 * std::sqrt(0.4), 1, 5};
  const TestResult w = welch_t(a, b);
  CHECK(w.df == Approx(8).epsilon(1e-12));
  CHECK(w.statistic == Approx(2.306004).epsilon(1e-12));
  CHECK(w.p == Approx(0.05).margin(1e-6));
  CHECK(welch_t(b, a).statistic == Approx(-2.306004).epsilon(1e-12));
  // Unequal: v_a = 1/5, v_b = 4/10: df = 0.36 / (0.04/4 + 0.16/9) = 12.96.
  CHECK(welch_t(Stats{0, 1, 5}, Stats{1, 2, 10}).df == Approx(12.96).epsilon(1e-12));
  CHECK(std::isnan(welch_t(Stats{0, 1, 1}, b).p));
}

TEST_CASE("verdict stats: Holm's step-down adjusted p-values", "[verdicts][stats]") {
  // m = 4: sorted 0.005, 0.01, 0.03, 0.04 -> 4 x 0.005, 3 x 0.01, 2 x 0.03, max(0.06, 1 x 0.04).
  const std::vector<double> p = {0.01, 0.04, 0.03, 0.005};
  const std::vector<double> h = holm_adjusted(p);
  CHECK(h[0] == Approx(0.03));
  CHECK(h[1] == Approx(0.06));
  CHECK(h[2] == Approx(0.06));
  CHECK(h[3] == Approx(0.02));
  // NaN is not in the family (m = 2 here) and stays NaN; adjusted values are capped at 1.
  const std::vector<double> q = {0.02, NAN, 0.7};
  const std::vector<double> g = holm_adjusted(q);
  CHECK(g[0] == Approx(0.04));
  CHECK(std::isnan(g[1]));
  CHECK(g[2] == Approx(0.7));
  CHECK(holm_adjusted(std::vector<double>{0.6, 0.9})[0] == 1);
}

TEST_CASE("verdict stats: OLS slope, its t interval with n - 2 df and its p", "[verdicts][stats]") {
  // y = 1 + 2x plus residuals e orthogonal to 1 and x (sum e = sum x e = 0): slope 2 exactly,
  // SSE = 6 k^2, se = sqrt(SSE / 3 / Sxx) with Sxx = 10. k chosen so that t = t_{0.975,3}.
  const double k = std::sqrt(5.0) * 2 / 3.182446;
  const std::vector<double> x = {0, 1, 2, 3, 4}, e = {0, 1, -2, 1, 0};
  std::vector<double> y;
  for (std::size_t i = 0; i < x.size(); ++i) y.push_back(1 + 2 * x[i] + k * e[i]);
  const SlopeTest s = ols_slope(x, y);
  CHECK(s.n == 5);
  CHECK(s.slope == Approx(2).epsilon(1e-12));
  CHECK(s.se == Approx(std::sqrt(6 * k * k / 3 / 10)).epsilon(1e-12));
  CHECK(s.p == Approx(0.05).margin(1e-6));
  CHECK(s.lo == Approx(0).margin(1e-6));  // t = t_{0.975,3}: the interval's end touches 0
  CHECK(s.hi == Approx(4).margin(1e-6));
  const std::vector<double> two = {0, 1};
  CHECK(std::isnan(ols_slope(two, two).slope));
}

TEST_CASE(
    "verdict stats: Jonckheere-Terpstra mean and tie-corrected variance are the exact "
    "permutation moments",
    "[verdicts][stats]") {
  // Groups of sizes 2, 3, 2 over pooled values with ties; every assignment of the 7 values to
  // the 7 places equally likely (the null): J's mean and variance over all 5040 orders.
  const std::vector<double> pooled = {1, 1, 2, 3, 3, 3, 5};
  const std::vector<int> sizes = {2, 3, 2};
  std::vector<int> order(pooled.size());
  std::iota(order.begin(), order.end(), 0);
  double sum = 0, sum2 = 0, count = 0;
  JTTest any;
  do {
    std::vector<std::vector<double>> g;
    std::size_t at = 0;
    for (int n : sizes) {
      g.emplace_back();
      for (int k = 0; k < n; ++k) g.back().push_back(pooled[static_cast<std::size_t>(order[at++])]);
    }
    any = jonckheere_terpstra(g);
    sum += any.statistic, sum2 += any.statistic * any.statistic, count += 1;
  } while (std::next_permutation(order.begin(), order.end()));
  const double mean = sum / count, variance = sum2 / count - mean * mean;
  CHECK(any.mean == Approx(mean).epsilon(1e-12));
  CHECK(any.variance == Approx(variance).epsilon(1e-10));
  // Three singletons 1 < 2 < 3: J = 3, mean 1.5, variance 66 / 72, z = 1.5 / sqrt(66 / 72).
  const JTTest t = jonckheere_terpstra({{1}, {2}, {3}});
  CHECK(t.statistic == 3);
  CHECK(t.variance == Approx(66.0 / 72.0));
  CHECK(t.p_increasing == Approx(normal_cdf(-1.5 / std::sqrt(66.0 / 72.0))).epsilon(1e-12));
  CHECK(std::isnan(jonckheere_terpstra({{1, NAN}}).p_increasing));
}

TEST_CASE("verdicts: the median of the finite values, the middle pair's mean of an even count",
          "[apps][verdicts][stats]") {
  CHECK(tridem::verdicts::median_of({3.0, 1.0, NAN, 2.0}) == 2.0);
  CHECK(tridem::verdicts::median_of({4.0, 1.0, 3.0, 2.0}) == 2.5);
  CHECK(std::isnan(tridem::verdicts::median_of({NAN})));
}
