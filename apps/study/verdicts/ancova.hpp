#pragma once
// Does y collapse onto one line in x across groups? The analysis of covariance of nested linear
// models (e.g. Weisberg, Applied Linear Regression, 4th ed., sections 5.1 and 6.2), fitted by least
// squares: M0 y = a + b x (one line), M1 y = a + b x + c_g (an offset per group, common slope),
// M2 y = a_g + b_g x (a line per group). Each nested pair is compared by its F statistic
// F = ((RSS_small - RSS_big) / (p_big - p_small)) / (RSS_big / (n - p_big)), with
// P(F_{d1,d2} > F) = I_{d2/(d2 + d1 F)}(d2/2, d1/2) (Abramowitz & Stegun 26.6.2). Used for p/s
// against the gravity number G across calibrations (docs/resolution.md "Calibration robustness").
#include <string>
#include <vector>

#include "study/verdicts/stats.hpp"

namespace tridem::verdicts {

// P(F > f) for an F distribution with d1, d2 > 0 degrees of freedom; NaN for bad arguments.
[[nodiscard]] double f_survival(double f, double d1, double d2);

struct CollapseTest {
  int n = 0, groups = 0;
  // M0 against M1 (offsets) and against M2 (offsets and slopes).
  TestResult offsets, lines;  // statistic F, df = the numerator's (the denominator's in *_df2)
  double offsets_df2 = NAN, lines_df2 = NAN;
  // M1's common slope, and each group's offset from the first group, with 95 % t intervals.
  double slope = NAN;
  Interval slope_ci;
  std::vector<double> offset;  // offset[g - 1]: group g against group 0
  std::vector<Interval> offset_ci;
};

// x, y and each point's group index (0 ... groups - 1); non-finite pairs are left out. NaN
// results when a model has no residual degrees of freedom or a group has no spread in x (M2).
[[nodiscard]] CollapseTest collapse_test(const std::vector<double>& x, const std::vector<double>& y,
                                         const std::vector<int>& group, double level = 0.95);

}  // namespace tridem::verdicts
