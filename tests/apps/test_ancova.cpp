// The collapse test (apps/study/verdicts/ancova.hpp) against F table values and a worked example
// whose reference numbers come from an independent implementation (numpy.linalg.lstsq for the
// residual sums, scipy 1.10.1 stats.f.sf and stats.t.ppf for the distributions).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "study/verdicts/ancova.hpp"

using namespace tridem::verdicts;

TEST_CASE("f_survival matches F table values") {
  // F_{0.95; 2, 10} = 4.1028 and F_{0.99; 4, 54} = 3.6880 (scipy stats.f.isf)
  CHECK(f_survival(4.1028210151304005, 2, 10) == Approx(0.05).epsilon(1e-9));
  CHECK(f_survival(3.6880183201440384, 4, 54) == Approx(0.01).epsilon(1e-9));
  // d1 = 2: P(F > f) = (1 + 2 f / d2)^(-d2 / 2) in closed form
  CHECK(f_survival(1.7, 2, 7) == Approx(std::pow(1 + 2 * 1.7 / 7, -3.5)).epsilon(1e-12));
  CHECK(f_survival(0, 3, 9) == Approx(1.0));
  CHECK(std::isnan(f_survival(1, 0, 5)));
  CHECK(std::isnan(f_survival(-1, 2, 5)));
}

TEST_CASE("collapse_test reproduces an independent analysis of covariance") {
  const std::vector<double> x{0, 1, 2, 3, 0.5, 1.5, 2.5, 3.5, 0, 1, 2, 3};
  const std::vector<double> y{1.1, 2.9, 5.2, 6.8, 2.4, 4.1, 6.3, 7.9, 0.2, 2.5, 3.9, 6.4};
  const std::vector<int> g{0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2};
  const CollapseTest t = collapse_test(x, y, g);
  CHECK(t.n == 12);
  CHECK(t.groups == 3);
  CHECK(t.offsets.statistic == Approx(20.02184777952303).epsilon(1e-9));
  CHECK(t.offsets.df == 2);
  CHECK(t.offsets_df2 == 8);
  CHECK(t.offsets.p == Approx(0.000768801678433503).epsilon(1e-7));
  CHECK(t.lines.statistic == Approx(8.582409349715318).epsilon(1e-9));
  CHECK(t.lines.df == 4);
  CHECK(t.lines_df2 == 6);
  CHECK(t.lines.p == Approx(0.011701967464730241).epsilon(1e-7));
  CHECK(t.slope == Approx(1.9366666666666656).epsilon(1e-10));
  CHECK(t.slope_ci.lo == Approx(1.8039739886849757).epsilon(1e-9));
  CHECK(t.slope_ci.hi == Approx(2.0693593446483556).epsilon(1e-9));
  REQUIRE(t.offset.size() == 2);
  CHECK(t.offset[0] == Approx(0.2066666666666666).epsilon(1e-9));
  CHECK(t.offset_ci[0].lo == Approx(-0.16273411517079978).epsilon(1e-8));
  CHECK(t.offset_ci[0].hi == Approx(0.576067448504133).epsilon(1e-8));
  CHECK(t.offset[1] == Approx(-0.75).epsilon(1e-9));
}

TEST_CASE(
    "collapse_test: groups on one line give F = 0 and p = 1, non-finite points are left out") {
  // three groups sampling y = 2 - 0.5 x with the same symmetric residuals each: no offset, no
  // slope difference
  std::vector<double> x, y;
  std::vector<int> g;
  const double residual[4] = {0.1, -0.1, -0.1, 0.1};
  for (int group = 0; group < 3; ++group)
    for (int i = 0; i < 4; ++i) {
      x.push_back(i);
      y.push_back(2 - 0.5 * i + residual[i]);
      g.push_back(group);
    }
  x.push_back(NAN), y.push_back(1), g.push_back(1);
  const CollapseTest t = collapse_test(x, y, g);
  CHECK(t.n == 12);
  CHECK(t.offsets.statistic == Approx(0).margin(1e-9));
  CHECK(t.offsets.p == Approx(1).margin(1e-9));
  CHECK(t.lines.p == Approx(1).margin(1e-9));
  CHECK(t.slope == Approx(-0.5).epsilon(1e-12));
  CHECK(t.offset[0] == Approx(0).margin(1e-12));
}

TEST_CASE("collapse_test needs two groups and residual degrees of freedom") {
  CHECK(std::isnan(collapse_test({0, 1, 2}, {1, 2, 3}, {0, 0, 0}).offsets.p));
  // two groups of two points: a line per group leaves no residual df
  const CollapseTest t = collapse_test({0, 1, 0, 1}, {0, 1, 1, 2.5}, {0, 0, 1, 1});
  CHECK(std::isnan(t.lines.p));
}
