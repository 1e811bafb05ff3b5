// Growth strata in the fit (docs/fit.md "Growth strata"): growth traces restored by the slip after
// their deposition only, flat; pairs that start at a fraction of the slip; growth traces added to
// a pairs fit. On the synthetic fold of the docs (dip 45, p/s 2, apex 60, slip 26.4, 4 pre-growth
// beds, growth beds every 3 of slip at rate 0.5).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "synthetic.hpp"

using namespace tridem::fit;
using namespace tridem::fit::test;

namespace {

double rel(double a, double b) {
  return std::abs(a - b) / std::abs(b);
}

Truth growth_truth() {
  Truth t;
  t.ps = 2.0;
  t.apex_deg = 60;
  t.slip = 26.4;
  return t;
}

// Pre-growth beds at 2, 6, 10, 14 and the growth beds above them, "exact" (400 increments).
struct Fold {
  tridem::trishear::PointSet pre;
  Eigen::Matrix2Xd pre_deformed;
  tridem::trishear::GrowthStrata growth;
};
Fold growth_fold(const Truth& t, double dx) {
  Fold f;
  f.pre = tridem::trishear::flat_beds({2, 6, 10, 14}, -40, 60, dx);
  const tridem::trishear::Integration exact{400};
  f.pre_deformed = tridem::trishear::forward(t.params(), t.slip, f.pre.xy, exact);
  f.growth = tridem::trishear::growth_strata(
      t.params(), t.slip, f.pre, tridem::trishear::growth_schedule(t.slip, 14.0, 0.5, 3.0), -40, 60,
      dx, exact, 4);
  return f;
}

FitProblem traces_problem(const Truth& t, const Fold& f, bool with_growth) {
  FitProblem fp;
  fp.mode = Mode::traces;
  fp.traces.xy = f.pre_deformed;
  fp.traces.bed = f.pre.bed;
  if (with_growth) {
    const Eigen::Index n0 = fp.traces.xy.cols();
    fp.traces.xy.conservativeResize(2, n0 + f.growth.deformed.cols());
    fp.traces.xy.rightCols(f.growth.deformed.cols()) = f.growth.deformed;
    fp.traces.bed.insert(fp.traces.bed.end(), f.growth.bed.begin(), f.growth.bed.end());
    for (std::size_t k = 0; k < f.growth.bed.size(); ++k)
      fp.traces.deposition_slip[f.growth.bed[k]] = f.growth.deposition_slip[k];
  }
  fp.parameters = default_set(t);
  fp.parameters.spec[kTipX].lower = -10;
  fp.parameters.spec[kTipX].upper = 10;
  fp.parameters.spec[kTipY].lower = -5;
  fp.parameters.spec[kTipY].upper = 5;
  fp.parameters.spec[kSlip].lower = 20;
  fp.parameters.spec[kSlip].upper = 32;
  return fp;
}

// The p/s range of the profile nodes whose rms is within 1 % of the lowest (the study's
// tolerance, apps/study: ps_profile_range).
double profile_width(const PsProfile& p) {
  const double best = *std::min_element(p.rms.begin(), p.rms.end());
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t k = 0; k < p.ps.size(); ++k)
    if (p.rms[k] <= 1.01 * best) lo = std::min(lo, p.ps[k]), hi = std::max(hi, p.ps[k]);
  return hi - lo;
}

}  // namespace

TEST_CASE(
    "growth traces: exact data recover p/s to 1e-3, and growth beds do not widen the p/s profile",
    "[fit][traces][growth]") {
  const Truth t = growth_truth();
  const Fold f = growth_fold(t, 2.0);
  REQUIRE(f.growth.deformed.cols() > 50);
  FitOptions opt;
  opt.map_ps = opt.map_apex = 0;
  opt.profile_ps = 11;  // p/s 0, 0.5, ..., 5
  const FitResult pre = fit(traces_problem(t, f, false), opt);
  const FitResult both = fit(traces_problem(t, f, true), opt);
  INFO("pre-growth: ps " << pre.values[kPs] << " rms " << pre.rms << "; with growth: ps "
                         << both.values[kPs] << " apex " << both.values[kApex] / deg(1) << " slip "
                         << both.values[kSlip] << " rms " << both.rms);
  CHECK(both.n_obs == pre.n_obs + f.growth.deformed.cols());
  CHECK(both.converged);
  CHECK(std::abs(both.values[kPs] - t.ps) < 1e-3);
  CHECK(rel(both.values[kApex], deg(t.apex_deg)) < 1e-3);
  CHECK(std::abs(both.values[kSlip] - t.slip) < 1e-2);
  REQUIRE(pre.profile.ps.size() == 11);
  REQUIRE(both.profile.ps.size() == 11);
  CHECK(profile_width(both.profile) <= profile_width(pre.profile));
  // Away from the truth, the growth beds' misfit rises at least as fast (relative to the minimum).
  for (std::size_t k = 0; k < 11; ++k)
    INFO("profile ps " << pre.profile.ps[k] << ": " << pre.profile.rms[k] << " / "
                       << both.profile.rms[k]);
}

TEST_CASE("growth traces: a known depositional level, and a growth bed needs 2 points",
          "[fit][traces][growth]") {
  const Truth t = growth_truth();
  const Fold f = growth_fold(t, 2.0);
  FitProblem fp = traces_problem(t, f, true);
  for (std::size_t k = 0; k < f.growth.bed.size(); ++k)
    fp.traces.elevation[f.growth.bed[k]] = f.growth.deposited(1, static_cast<Eigen::Index>(k));
  FitOptions opt;
  opt.map_ps = opt.map_apex = 0;
  const FitResult r = fit(fp, opt);
  INFO("ps " << r.values[kPs] << " rms " << r.rms);
  CHECK(std::abs(r.values[kPs] - t.ps) < 1e-3);
  // At the truth the restored growth beds are flat at their levels: rms at the model's accuracy.
  CHECK(rms_misfit(fp, t.vector(), 400) < 1e-5);

  FitProblem few;
  few.mode = Mode::traces;
  few.traces.xy = Eigen::Matrix2Xd::Zero(2, 1);
  few.traces.bed = {7};
  few.traces.deposition_slip[7] = 3.0;
  few.parameters = default_set(t);
  CHECK_THROWS_WITH(
      few.validate(),
      Catch::Contains(
          "traces bed 7 = 1 points: a growth bed of unknown level needs at least 2 points"));
  few.traces.xy = Eigen::Matrix2Xd::Zero(2, 2);
  few.traces.bed = {7, 7};
  few.traces.deposition_slip[7] = NAN;
  CHECK_THROWS_WITH(few.validate(),
                    Catch::Contains("deposition_slip of bed 7 = nan: must be finite"));
}

TEST_CASE(
    "pairs: observations that start at a fraction of the slip (growth discs), and traces added to "
    "pairs",
    "[fit][pairs][growth]") {
  const Truth t = growth_truth();
  // Pre-growth pairs from slip 0, and growth points laid at 0.25 and 0.5 of the slip observed
  // at the end (forward_from), all in one problem.
  const tridem::trishear::Integration exact{400};
  const tridem::trishear::PointSet pre = tridem::trishear::flat_beds({2, 8, 14}, -40, 60, 2.0);
  const tridem::trishear::PointSet late = tridem::trishear::flat_beds({17.3, 20.6}, 30, 60, 2.0);
  FitProblem fp;
  fp.mode = Mode::pairs;
  const Eigen::Index n0 = pre.xy.cols(), n1 = late.xy.cols();
  fp.pairs.initial.resize(2, n0 + n1);
  fp.pairs.initial << pre.xy, late.xy;
  fp.pairs.observed.resize(2, n0 + n1);
  fp.pairs.observed.leftCols(n0) = tridem::trishear::forward(t.params(), t.slip, pre.xy, exact);
  fp.pairs.slip_start_fraction = Eigen::VectorXd::Zero(n0 + n1);
  for (Eigen::Index k = 0; k < n1; ++k) {
    const double start = late.bed[static_cast<std::size_t>(k)] == 0 ? 0.25 : 0.5;
    fp.pairs.slip_start_fraction(n0 + k) = start;
    fp.pairs.observed.col(n0 + k) = tridem::trishear::forward_from(
        t.params(), start * t.slip, t.slip, Eigen::Vector2d(late.xy.col(k)), exact);
  }
  fp.parameters = default_set(t);
  FitOptions opt;
  opt.map_ps = opt.map_apex = 0;
  const FitResult r = fit(fp, opt);
  INFO("ps " << r.values[kPs] << " apex " << r.values[kApex] / deg(1) << " slip " << r.values[kSlip]
             << " rms " << r.rms);
  CHECK(rel(r.values[kPs], t.ps) < 0.01);
  CHECK(rel(r.values[kSlip], t.slip) < 0.01);
  CHECK(r.rms < 0.01);
  // From slip 0 the late points are another fold: the truth misfits them.
  FitProblem from_zero = fp;
  from_zero.pairs.slip_start_fraction.resize(0);
  CHECK(rms_misfit(from_zero, t.vector(), 100) > 10 * rms_misfit(fp, t.vector(), 100));

  SECTION("growth traces fitted together with the pairs") {
    const Fold f = growth_fold(t, 2.0);
    FitProblem mixed = fp;
    mixed.traces.xy = f.growth.deformed;
    mixed.traces.bed = f.growth.bed;
    for (std::size_t k = 0; k < f.growth.bed.size(); ++k)
      mixed.traces.deposition_slip[f.growth.bed[k]] = f.growth.deposition_slip[k];
    CHECK(mixed.observation_count() == fp.observation_count() + f.growth.deformed.cols());
    CHECK(rms_misfit(mixed, t.vector(), 400) < 1e-5);
    const FitResult m = fit(mixed, opt);
    INFO("mixed: ps " << m.values[kPs] << " rms " << m.rms);
    CHECK(m.n_obs == mixed.observation_count());
    CHECK(rel(m.values[kPs], t.ps) < 0.01);
  }
  SECTION("start fractions are validated") {
    fp.pairs.slip_start_fraction(3) = 1.5;
    CHECK_THROWS_WITH(
        fp.validate(),
        Catch::Contains("pairs slip_start_fraction[3] = 1.5: must be a finite number in [0"));
    fp.pairs.slip_start_fraction = Eigen::VectorXd::Zero(2);
    CHECK_THROWS_WITH(
        fp.validate(),
        Catch::Contains("pairs slip_start_fraction = 2 values: must be empty or match"));
  }
}
