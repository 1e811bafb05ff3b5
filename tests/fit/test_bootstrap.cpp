// fit::bootstrap: resampling observation groups with replacement, re-fitted from the fit's
// basins; checked against the covariance of a unimodal least-squares problem with Gaussian
// noise (where the bootstrap's spread estimates the same sampling sd, Efron & Tibshirani 1993
// ch. 6) and the linearized method against the polish.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "synthetic.hpp"

using namespace tridem::fit;
using namespace tridem::fit::test;

namespace {

FitProblem noisy_problem(int beds, double dx, double noise, unsigned seed) {
  Truth t;
  t.ps = 1.5;
  t.apex_deg = 70;
  FitProblem fp;
  fp.mode = Mode::pairs;
  fp.pairs = synthetic_pairs(t, beds, dx);
  add_noise(fp.pairs.observed, noise, seed);
  fp.parameters = default_set(t);
  return fp;
}

FitOptions quiet_options() {
  FitOptions opt;
  opt.map_ps = opt.map_apex = 0;
  return opt;
}

}  // namespace

// One realization's percentile half-width is a noisy estimate of the sigma (measured on noise
// seed 7: tip_x 1.53 sigma under clang-14, 1.1 under gcc, the same code), so the law is checked
// over ten noise realizations: the coverage of the 95 % intervals and the median ratio of the
// 68 % half-width to the linearized sigma.
TEST_CASE("bootstrap: the 95 % interval covers the truth, the 68 % width matches the sigma",
          "[fit][bootstrap]") {
  const Truth t{1.5, 70};
  const FitOptions opt = quiet_options();
  BootstrapOptions b;
  b.resamples = 300;
  constexpr int realizations = 10;
  int covered = 0, intervals = 0;
  std::vector<std::vector<double>> ratio(kParamCount);
  for (unsigned seed = 1; seed <= realizations; ++seed) {
    const FitProblem fp = noisy_problem(6, 1.5, 0.05, seed);
    const FitResult r = fit(fp, opt);
    REQUIRE(r.covariance_ok);
    const BootstrapResult boot = bootstrap(fp, opt, r, b);
    CHECK(boot.groups == fp.observation_count());  // no groups given: one per pair
    CHECK(boot.samples.size() == 300);
    double fractions = 0;
    for (double f : boot.basin_fraction) fractions += f;
    CHECK(fractions == Approx(1.0));
    for (Param p : {kPs, kApex, kSlip, kTipX}) {
      const BootstrapInterval& i = boot.interval[p];
      const double half68 = 0.5 * (i.ci68[1] - i.ci68[0]);
      UNSCOPED_INFO("seed " << seed << " " << param_name(p) << ": median " << i.median << " ci95 ["
                            << i.ci95[0] << ", " << i.ci95[1] << "] half-width 68 " << half68
                            << " sigma " << r.sigma[p]);
      ++intervals;
      if (i.ci95[0] <= t.vector()[p] && t.vector()[p] <= i.ci95[1]) ++covered;
      ratio[p].push_back(half68 / r.sigma[p]);
    }
    if (seed == 1) {  // reproducible: the same seed gives the same resamples
      const BootstrapResult again = bootstrap(fp, opt, r, b);
      CHECK(again.samples == boot.samples);
    }
  }
  // 40 intervals at 95 %: 38 expected; 33 or fewer has binomial probability 0.34 % (the four
  // parameters of one realization are correlated, which widens the spread a little).
  CAPTURE(covered, intervals);
  CHECK(covered >= 34);
  for (Param p : {kPs, kApex, kSlip, kTipX}) {
    std::vector<double>& r = ratio[p];
    std::sort(r.begin(), r.end());
    const double median = 0.5 * (r[realizations / 2 - 1] + r[realizations / 2]);
    CAPTURE(param_name(p), median, r.front(), r.back());
    // 300 resamples estimate one percentile half-width to ~10 %; the median of ten is within
    // ~5 % of its expectation, so 1.2 is ~4 of that.
    CHECK(median > 1 / 1.2);
    CHECK(median < 1.2);
  }
}

TEST_CASE("bootstrap: linearized and polish agree on a small unimodal problem",
          "[fit][bootstrap]") {
  FitProblem fp = noisy_problem(4, 3.0, 0.05, 11);
  // Groups of two neighbouring points (a disc seen in two frames, say).
  for (Eigen::Index k = 0; k < fp.pairs.initial.cols(); ++k)
    fp.pairs.group.push_back(static_cast<int>(k / 2));
  const FitOptions opt = quiet_options();
  const FitResult r = fit(fp, opt);
  REQUIRE(r.covariance_ok);
  BootstrapOptions b;
  b.resamples = 40;
  b.method = BootstrapMethod::linearized;
  const BootstrapResult lin = bootstrap(fp, opt, r, b);
  b.method = BootstrapMethod::polish;
  const BootstrapResult pol = bootstrap(fp, opt, r, b);
  CHECK(lin.groups == (fp.observation_count() + 1) / 2);
  REQUIRE(lin.samples.size() == pol.samples.size());
  // Resample by resample (the same seed draws the same groups), p/s differs by far less than
  // its sampling sd: the misfit is close to quadratic over the bootstrap's spread.
  std::vector<double> gap;
  for (std::size_t s = 0; s < lin.samples.size(); ++s)
    gap.push_back(std::abs(lin.samples[s][kPs] - pol.samples[s][kPs]));
  std::sort(gap.begin(), gap.end());
  INFO("sigma ps " << r.sigma[kPs] << " median gap " << gap[gap.size() / 2] << " 90th "
                   << gap[gap.size() * 9 / 10] << " max " << gap.back());
  CHECK(gap[gap.size() / 2] < 0.1 * r.sigma[kPs]);
  CHECK(gap[gap.size() * 9 / 10] < 0.25 * r.sigma[kPs]);  // measured: max 0.72 sigma
}

TEST_CASE("bootstrap: bad options and a missing fit are refused", "[fit][bootstrap]") {
  const FitProblem fp = noisy_problem(3, 4.0, 0.05, 1);
  const FitOptions opt = quiet_options();
  BootstrapOptions b;
  b.resamples = 0;
  CHECK_THROWS_WITH(bootstrap(fp, opt, FitResult{}, b), Catch::Contains("bootstrap resamples = 0"));
  b.resamples = 10;
  CHECK_THROWS_WITH(bootstrap(fp, opt, FitResult{}, b), Catch::Contains("minima"));
  CHECK_THROWS_WITH(parse_bootstrap_method("newton", "--bootstrap-method"),
                    Catch::Contains("--bootstrap-method = newton"));
}
