#pragma once
// The statistics of an ensemble over packings (docs/sweep.md "Packings", "The paper's
// statements"): plain numbers in, plain numbers out; no file, stream or table is known here.
// A new statistic is a function of Stats (or of the values) beside these.
#include <cmath>
#include <span>

namespace tridem::verdicts {

// Mean, sample standard deviation (n - 1; NaN for n < 2) and count of the finite values.
struct Stats {
  double mean = NAN, sd = NAN;
  int n = 0;
};
[[nodiscard]] Stats stats_of(std::span<const double> values);

// sd / sqrt(n); NaN without scatter (n < 2 or a non-finite sd).
[[nodiscard]] double standard_error(const Stats& s);

// mean -+ 2 standard errors; NaN bounds without scatter.
struct Interval {
  double lo = NAN, hi = NAN;
};
[[nodiscard]] Interval two_se_interval(const Stats& s);

// 2 x the standard error of the difference of two means, 2 sqrt(sd_a^2 / n_a + sd_b^2 / n_b);
// NaN without scatter in either.
[[nodiscard]] double pair_margin(const Stats& a, const Stats& b);

// +1: b's mean exceeds a's by pair_margin, -1: a's exceeds b's, 0: not separated (or either
// mean, or the margin, not finite).
[[nodiscard]] int separated(const Stats& a, const Stats& b);

}  // namespace tridem::verdicts
