// The fit's landscape (profile and map on all observations, restarts from them), its distinct
// minima, and the bootstrap over observation groups (fit/bootstrap.hpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "synthetic.hpp"

using namespace tridem::fit;
using namespace tridem::fit::test;

namespace {

FitProblem pairs_problem(const Truth& t, int bed_count, double dx) {
  FitProblem fp;
  fp.mode = Mode::pairs;
  fp.pairs = synthetic_pairs(t, bed_count, dx);
  fp.parameters = default_set(t);
  return fp;
}

double scaled_gap(const FitProblem& fp, const Vector& a, const Vector& b) {
  const Scaling s(fp.parameters);
  const Vector ua = s.to_scaled(a), ub = s.to_scaled(b);
  double d = 0;
  for (int i = 0; i < kParamCount; ++i)
    if (fp.parameters.spec[static_cast<std::size_t>(i)].free)
      d = std::max(d, std::abs(ua[static_cast<std::size_t>(i)] - ub[static_cast<std::size_t>(i)]));
  return d;
}

}  // namespace

TEST_CASE("landscape: profile and map use every observation by default", "[fit][landscape]") {
  Truth t;
  t.ps = 1.5;
  FitProblem fp = pairs_problem(t, 4, 2.0);
  add_noise(fp.pairs.observed, 0.05, 5);
  FitOptions opt;
  CHECK(opt.profile_points == 0);
  CHECK(opt.map_points == 0);
  opt.profile_ps = 6;
  opt.map_ps = opt.map_apex = 5;
  const FitResult r = fit(fp, opt);
  CHECK(r.profile.points == r.n_obs);
  CHECK(r.profile.stride == 1);
  CHECK(r.map.points == r.n_obs);
  CHECK(r.map.best_fit_rms == Approx(r.rms).epsilon(1e-12));
  // Never beaten by its own landscape: no converged node, no cell below the fit.
  for (std::size_t k = 0; k < r.profile.ps.size(); ++k)
    if (r.profile.converged[k]) CHECK(r.profile.rms[k] >= r.rms * (1 - 1e-6));
  CHECK(r.map.rms.minCoeff() >= r.rms * (1 - 1e-6));
}

// Two folds in one data set: of every 20 columns, `share_a` from fold A (p/s 3) and the rest
// from fold B (p/s 0.6, the same apex, tip and slip). (Interleaved like this the misfit has one
// compromise basin near p/s 1.8 rather than one at each fold, with a rough floor where a polish
// from p/s 0.6 stops short.)
FitProblem two_folds(int share_a) {
  Truth a, b;
  a.ps = 3.0;
  b.ps = 0.6;
  a.apex_deg = b.apex_deg = 50;
  FitProblem fp = pairs_problem(a, 4, 1.0);
  const Eigen::Matrix2Xd other = tridem::trishear::forward(b.params(), b.slip, fp.pairs.initial,
                                                           tridem::trishear::Integration{400});
  for (Eigen::Index k = 0; k < fp.pairs.initial.cols(); ++k)
    if (k % 20 >= share_a) fp.pairs.observed.col(k) = other.col(k);
  return fp;
}

TEST_CASE("landscape: a fit stuck in a wrong basin is restarted by its profile or map",
          "[fit][landscape]") {
  FitProblem fp = two_folds(13);  // A (p/s 3) holds 65 % of the points: the deeper basin
  // No global stage: the polish starts on fold B, the shallower basin.
  fp.parameters.spec[kPs].value = 0.6;
  FitOptions opt;
  opt.global_evaluations = 0;
  opt.profile_ps = 11;
  opt.map_ps = opt.map_apex = 11;
  FitOptions bare = opt;
  bare.profile_ps = 0;
  bare.map_ps = bare.map_apex = 0;
  const FitResult stuck = fit(fp, bare);
  const FitResult r = fit(fp, opt);
  INFO("stuck ps " << stuck.values[kPs] << " rms " << stuck.rms << "; with the landscape ps "
                   << r.values[kPs] << " rms " << r.rms << " profile_improved "
                   << r.profile_improved << " map_improved " << r.map_improved << " minima "
                   << r.minima.size());
  // Measured: the polish from p/s 0.6 stops at p/s 1.79 (rms 0.78546), where the map's lowest
  // cell has a lower full-data cost; restarted from it the fit reaches p/s 1.83 (rms 0.78371).
  CHECK((r.profile_improved || r.map_improved));
  CHECK(r.rms < stuck.rms * (1 - 1e-4));
  // The stuck point is still listed as a (worse) minimum unless the restart merged it.
  CHECK(r.minima.front().rms == Approx(r.rms).epsilon(1e-12));
}

TEST_CASE("minima: distinct, sorted by cost, the first is the fit", "[fit][minima]") {
  Truth t;
  t.ps = 2.0;
  FitProblem fp = pairs_problem(t, 4, 2.0);
  add_noise(fp.pairs.observed, 0.05, 3);
  FitOptions opt;
  opt.profile_ps = 11;
  opt.map_ps = opt.map_apex = 0;
  const FitResult r = fit(fp, opt);
  REQUIRE(!r.minima.empty());
  CHECK(r.minima.front().values == r.values);
  CHECK(r.minima.front().rms == Approx(r.rms).epsilon(1e-12));
  for (std::size_t a = 0; a < r.minima.size(); ++a) {
    if (a > 0) CHECK(r.minima[a - 1].cost <= r.minima[a].cost);
    for (std::size_t b = 0; b < a; ++b)
      CHECK(scaled_gap(fp, r.minima[a].values, r.minima[b].values) > opt.minimum_separation);
  }
  if (r.minima.size() > 1) {
    CHECK(r.second_minimum_rms_ratio ==
          Approx(std::sqrt(r.minima[1].cost / r.minima[0].cost)).epsilon(1e-12));
    CHECK(r.ambiguous == (r.second_minimum_rms_ratio < opt.ambiguous_rms_ratio));
  } else {
    CHECK(std::isnan(r.second_minimum_rms_ratio));
    CHECK(!r.ambiguous);
  }
}
