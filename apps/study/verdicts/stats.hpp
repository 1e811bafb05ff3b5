#pragma once
// The statistics of an ensemble over packings (docs/sweep.md "Packings", "The paper's
// statements"): plain numbers in, plain numbers out; no file, stream or table is known here.
// A new statistic is a function of Stats (or of the values) beside these.
#include <cmath>
#include <span>
#include <vector>

namespace tridem::verdicts {

// Mean, sample standard deviation (n - 1; NaN for n < 2) and count of the finite values.
struct Stats {
  double mean = NAN, sd = NAN;
  int n = 0;
};
[[nodiscard]] Stats stats_of(std::span<const double> values);

// sd / sqrt(n); NaN without scatter (n < 2 or a non-finite sd).
[[nodiscard]] double standard_error(const Stats& s);

// The median of the finite values (the mean of the two middle ones of an even count); NaN
// without one.
[[nodiscard]] double median_of(std::vector<double> values);

struct Interval {
  double lo = NAN, hi = NAN;
};

// --- Distributions (stats_dist.cpp) ---

// I_x(a, b), the regularised incomplete beta function, by its continued fraction (modified
// Lentz; Press et al., Numerical Recipes, 3rd ed., section 6.4), |error| < 1e-14. a, b > 0,
// 0 <= x <= 1; NaN otherwise.
[[nodiscard]] double incomplete_beta(double a, double b, double x);

// Student's t with df > 0 degrees of freedom (real df: Welch): P(T <= t) =
// 1 - I_{df/(df+t^2)}(df/2, 1/2) / 2 for t >= 0 (Abramowitz & Stegun 26.7.1, 26.5.27); NaN for
// df <= 0 or a NaN t.
[[nodiscard]] double student_t_cdf(double t, double df);
// The p-quantile (0 < p < 1): the inverse of student_t_cdf, by bisection to 1e-12 relative.
[[nodiscard]] double student_t_quantile(double p, double df);

// The standard normal's P(Z <= z) = erfc(-z / sqrt 2) / 2.
[[nodiscard]] double normal_cdf(double z);

// --- Tests (stats_tests.cpp) ---

// The t interval of a mean: mean -+ t_{(1+level)/2, n-1} sd / sqrt(n); NaN bounds for n < 2.
[[nodiscard]] Interval t_interval(const Stats& s, double level);

// A test's statistic, its degrees of freedom and its p-value. NaN p: no test (n < 2, or no
// scatter and no difference).
struct TestResult {
  double statistic = NAN, df = NAN, p = NAN;
};

// One-sample t test of mean = mu: T = (mean - mu) / (sd / sqrt n), n - 1 df, two-sided p. Without
// scatter (sd = 0) a mean off mu is certain: T = +-inf, p = 0.
[[nodiscard]] TestResult one_sample_t(const Stats& s, double mu);

// Welch's t test of mean_a = mean_b (Welch 1947): T = (mean_b - mean_a) / sqrt(v_a + v_b) with
// v = sd^2 / n, Welch-Satterthwaite df = (v_a + v_b)^2 / (v_a^2 / (n_a - 1) + v_b^2 / (n_b - 1)),
// two-sided p. Both n >= 2. Both without scatter: p = 0 for different means.
[[nodiscard]] TestResult welch_t(const Stats& a, const Stats& b);

// Holm's (1979) step-down adjusted p-values of a family, in the input's order: with the m finite
// p sorted ascending, p~_(i) = max_{j <= i} min(1, (m - j + 1) p_(j)). NaN entries are not in the
// family and stay NaN.
[[nodiscard]] std::vector<double> holm_adjusted(std::span<const double> p);

// The ordinary least-squares slope of y on x (finite pairs only), its standard error
// sqrt(SSE / (n - 2) / Sxx), the t interval at `level` with n - 2 df and the two-sided p of
// slope = 0. n < 3 or no spread in x: NaN.
struct SlopeTest {
  double slope = NAN, se = NAN, lo = NAN, hi = NAN, p = NAN;
  int n = 0;
};
[[nodiscard]] SlopeTest ols_slope(std::span<const double> x, std::span<const double> y,
                                  double level = 0.95);

// The Jonckheere-Terpstra test of ordered groups (Jonckheere 1954; Hollander & Wolfe,
// Nonparametric Statistical Methods, 2nd ed., section 6.2): J = sum over group pairs i < j of the
// pairs (a in i, b in j) with b > a, ties counting 1/2. Normal approximation: mean
// (N^2 - sum n_i^2) / 4 and the tie-corrected variance (Hollander & Wolfe eq. 6.19); one-sided
// p for an increasing trend, P(Z >= z) with z = (J - mean) / sd (no continuity correction).
// Groups of non-finite values drop those values; fewer than two non-empty groups: NaN.
struct JTTest {
  double statistic = NAN, mean = NAN, variance = NAN, z = NAN, p_increasing = NAN;
};
[[nodiscard]] JTTest jonckheere_terpstra(const std::vector<std::vector<double>>& groups);

}  // namespace tridem::verdicts
