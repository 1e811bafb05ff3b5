// The fit recovers known parameters from synthetic folds made by the trishear module.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

#include "synthetic.hpp"

using namespace tridem::fit;
using namespace tridem::fit::test;

namespace {

FitProblem pairs_problem(const Truth& t, int bed_count = 6, double dx = 2.0) {
  FitProblem fp;
  fp.mode = Mode::pairs;
  fp.pairs = synthetic_pairs(t, bed_count, dx);
  fp.parameters = default_set(t);
  return fp;
}

double rel(double a, double b) {
  return std::abs(a - b) / std::abs(b);
}

}  // namespace

TEST_CASE("pairs: exact data recover p/s and apex within 2%", "[fit][pairs]") {
  const auto [dip, ps, apex, s] = GENERATE(table<double, double, double, double>({
      {45, 2.0, 60, 1.0},
      {30, 0.5, 30, 1.0},
      {60, 3.0, 120, 1.0},
      {45, 1.5, 90, 2.0},
  }));
  Truth t;
  t.fault_deg = dip;
  t.ps = ps;
  t.apex_deg = apex;
  t.s = s;
  FitProblem fp = pairs_problem(t);
  FitOptions opt;
  opt.map_ps = opt.map_apex = 0;
  const FitResult r = fit(fp, opt);
  INFO("dip " << dip << " ps " << r.values[kPs] << " apex "
              << r.values[kApex] * 180 / std::numbers::pi << " tip " << r.values[kTipX] << ","
              << r.values[kTipY] << " slip " << r.values[kSlip] << " rms " << r.rms << " evals "
              << r.evaluations << " s " << r.seconds);
  CHECK(rel(r.values[kPs], ps) < 0.02);
  CHECK(rel(r.values[kApex], deg(apex)) < 0.02);
  CHECK(std::abs(r.values[kTipX] - t.tip_x) < 0.1);
  CHECK(std::abs(r.values[kTipY] - t.tip_y) < 0.1);
  CHECK(rel(r.values[kSlip], t.slip) < 0.01);
  CHECK(r.rms < 0.01);
  CHECK(r.n_obs == fp.observation_count());
}

TEST_CASE("pairs: noisy data recover p/s and apex within 5%, truth within 4 sigma",
          "[fit][pairs]") {
  Truth t;
  t.ps = 1.5;
  t.apex_deg = 70;
  FitProblem fp = pairs_problem(t, 6, 1.5);
  add_noise(fp.pairs.observed, 0.05, 7);
  FitOptions opt;
  opt.map_ps = opt.map_apex = 0;
  const FitResult r = fit(fp, opt);
  INFO("ps " << r.values[kPs] << " +- " << r.sigma[kPs] << " apex " << r.values[kApex] / deg(1)
             << " +- " << r.sigma[kApex] / deg(1) << " rms " << r.rms);
  CHECK(rel(r.values[kPs], t.ps) < 0.05);
  CHECK(rel(r.values[kApex], deg(t.apex_deg)) < 0.05);
  REQUIRE(r.covariance_ok);
  // The residual rms estimates the noise (sqrt(2) * sigma per point for 2-D noise).
  CHECK(r.rms == Approx(0.05 * std::sqrt(2.0)).epsilon(0.15));
  for (Param p : {kPs, kApex, kTipX, kTipY, kSlip}) {
    INFO(param_name(p));
    CHECK(r.sigma[p] > 0);
    CHECK(std::abs(r.values[p] - t.vector()[p]) < 4 * r.sigma[p]);
  }
}

TEST_CASE("pairs: 10% outliers are resisted by the robust loss", "[fit][pairs][robust]") {
  Truth t;
  t.ps = 2.5;
  t.apex_deg = 50;
  t.fault_deg = 35;
  FitProblem fp = pairs_problem(t, 6, 1.5);
  add_noise(fp.pairs.observed, 0.02, 3);
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> jump(-4.0, 4.0);
  const Eigen::Index n = fp.pairs.observed.cols();
  for (Eigen::Index k = 0; k < n; k += 10)
    fp.pairs.observed.col(k) += Eigen::Vector2d(jump(gen), jump(gen)) + Eigen::Vector2d(2, 2);
  FitOptions opt;
  opt.map_ps = opt.map_apex = 0;
  opt.loss = parse_robust_loss("cauchy:0.1", "test");
  const FitResult robust = fit(fp, opt);
  opt.loss = RobustLoss{};
  const FitResult plain = fit(fp, opt);
  INFO("robust ps " << robust.values[kPs] << " apex " << robust.values[kApex] / deg(1)
                    << "; plain ps " << plain.values[kPs] << " apex "
                    << plain.values[kApex] / deg(1));
  CHECK(rel(robust.values[kPs], t.ps) < 0.03);
  CHECK(rel(robust.values[kApex], deg(t.apex_deg)) < 0.03);
  // Without the loss the outliers pull the fit further from the truth.
  const double err_robust =
      std::abs(robust.values[kPs] - t.ps) + std::abs(robust.values[kApex] - deg(t.apex_deg));
  const double err_plain =
      std::abs(plain.values[kPs] - t.ps) + std::abs(plain.values[kApex] - deg(t.apex_deg));
  CHECK(err_robust < err_plain);
}

TEST_CASE("pairs: the global stage finds the true basin from a far start", "[fit][pairs][global]") {
  Truth t;
  t.ps = 3.0;
  t.apex_deg = 100;
  t.fault_deg = 60;
  FitProblem fp = pairs_problem(t);
  // Reference values at a far corner of the box: p/s 0.2, apex 140 deg, tip (15, 8), slip 35.
  fp.parameters.spec[kPs].value = 0.2;
  fp.parameters.spec[kApex].value = deg(140);
  fp.parameters.spec[kTipX].value = 15;
  fp.parameters.spec[kTipY].value = 8;
  fp.parameters.spec[kSlip].value = 35;
  FitOptions opt;
  opt.map_ps = opt.map_apex = 0;
  const FitResult r = fit(fp, opt);
  INFO("ps " << r.values[kPs] << " apex " << r.values[kApex] / deg(1) << " rms " << r.rms);
  CHECK(rel(r.values[kPs], t.ps) < 0.02);
  CHECK(rel(r.values[kApex], deg(t.apex_deg)) < 0.02);
  CHECK(r.rms < 0.01);
  // The global stage's own best point (before any polish) already lies in the true basin.
  INFO("global best: ps " << r.global_best[kPs] << " apex " << r.global_best[kApex] / deg(1));
  CHECK(std::abs(r.global_best[kPs] - t.ps) < 0.5);
  CHECK(std::abs(r.global_best[kApex] - deg(t.apex_deg)) < deg(15));
}

TEST_CASE("traces: p/s and apex recovered from deformed beds alone", "[fit][traces]") {
  const auto [ps, apex, s] =
      GENERATE(table<double, double, double>({{2.0, 60, 1.0}, {1.0, 80, 2.0}}));
  Truth t;
  t.ps = ps;
  t.apex_deg = apex;
  t.s = s;
  const tridem::trishear::PointSet beds0 = beds(6, 2.0);
  FitProblem fp;
  fp.mode = Mode::traces;
  fp.traces.xy =
      tridem::trishear::forward(t.params(), t.slip, beds0.xy, tridem::trishear::Integration{400});
  fp.traces.bed = beds0.bed;
  fp.parameters = default_set(t);
  FitOptions opt;
  opt.map_ps = opt.map_apex = 0;
  SECTION("straight restored beds (Allmendinger 1998)") {
    const FitResult r = fit(fp, opt);
    INFO("ps " << r.values[kPs] << " apex " << r.values[kApex] / deg(1) << " slip "
               << r.values[kSlip] << " rms " << r.rms);
    CHECK(rel(r.values[kPs], ps) < 0.02);
    CHECK(rel(r.values[kApex], deg(apex)) < 0.02);
    CHECK(r.rms < 0.01);
  }
  SECTION("known bed elevations") {
    for (int b = 0; b < 6; ++b) fp.traces.elevation[b] = 2.0 + 4.0 * b;
    const FitResult r = fit(fp, opt);
    INFO("ps " << r.values[kPs] << " apex " << r.values[kApex] / deg(1) << " rms " << r.rms);
    CHECK(rel(r.values[kPs], ps) < 0.02);
    CHECK(rel(r.values[kApex], deg(apex)) < 0.02);
  }
}

TEST_CASE("velocity: tip and apex recovered from a synthetic incremental field",
          "[fit][velocity]") {
  // Instantaneous field of a tip at (4, 9), apex 70 deg, dip 45, slip increment 0.8.
  const double tip_x = 4, tip_y = 9, apex = 70, increment = 0.8;
  const tridem::trishear::Params<double> p{deg(45), deg(apex), 0.0, 1.0, tip_x, tip_y};
  const tridem::trishear::PointSet grid = beds(10, 1.5);
  FitProblem fp;
  fp.mode = Mode::velocity;
  fp.velocity.position = grid.xy;
  fp.velocity.displacement.resize(2, grid.xy.cols());
  for (Eigen::Index k = 0; k < grid.xy.cols(); ++k) {
    const Eigen::Vector2d x = grid.xy.col(k);
    fp.velocity.displacement.col(k) = increment * tridem::trishear::velocity(p, 0.0, x, 1.0);
  }
  add_noise(fp.velocity.displacement, 0.005, 5);
  Truth t;
  t.ps = 0;
  t.apex_deg = apex;
  t.tip_x = tip_x;
  t.tip_y = tip_y;
  t.slip = increment;
  ParameterSet set = default_set(t);
  set.spec[kPs] = {0.0, 0.0, 0.0, false};
  set.spec[kSlip] = {increment, 0.0, 0.0, false};
  set.spec[kTipY] = {10, 0, 30, true};
  fp.parameters = set;
  FitOptions opt;
  const FitResult r = fit(fp, opt);
  INFO("tip " << r.values[kTipX] << "," << r.values[kTipY] << " apex " << r.values[kApex] / deg(1)
              << " rms " << r.rms);
  CHECK(std::abs(r.values[kTipX] - tip_x) < 0.1);
  CHECK(std::abs(r.values[kTipY] - tip_y) < 0.1);
  CHECK(rel(r.values[kApex], deg(apex)) < 0.02);
  CHECK(r.map.ps.empty());  // no (ps, apex) map: ps plays no part in the instantaneous field
}

TEST_CASE("misfit map: its minimum lies at the grid node nearest the best fit", "[fit][map]") {
  Truth t;
  t.ps = 2.0;
  t.apex_deg = 70;
  FitProblem fp = pairs_problem(t, 4, 2.0);
  FitOptions opt;
  opt.map_ps = 11;    // ps step 0.5: 2.0 is a node
  opt.map_apex = 15;  // apex step 10 deg: 70 is a node
  const FitResult r = fit(fp, opt);
  REQUIRE(r.map.rms.rows() == 11);
  REQUIRE(r.map.rms.cols() == 15);
  Eigen::Index i = 0, j = 0;
  r.map.rms.minCoeff(&i, &j);
  CHECK(r.map.ps[static_cast<std::size_t>(i)] == Approx(2.0));
  CHECK(r.map.apex[static_cast<std::size_t>(j)] / deg(1) == Approx(70.0));
  CHECK(r.map.rms(i, j) == Approx(r.rms).margin(1e-6));
  CHECK(r.map.rms.maxCoeff() > 100 * r.map.rms(i, j));
}

namespace {

// Frames of one synthetic history: the same beds after each slip in `slips`, stacked, with the
// slip fraction of each column (slip / last slip).
FitProblem history_problem(const Truth& t, const std::vector<double>& slips, double noise,
                           unsigned seed) {
  FitProblem fp;
  fp.mode = Mode::pairs;
  const Eigen::Matrix2Xd initial = beds(6, 2.0).xy;
  const Eigen::Index n = initial.cols();
  const auto frames = static_cast<Eigen::Index>(slips.size());
  fp.pairs.initial.resize(2, n * frames);
  fp.pairs.observed.resize(2, n * frames);
  fp.pairs.slip_fraction.resize(n * frames);
  for (Eigen::Index f = 0; f < frames; ++f) {
    const double slip = slips[static_cast<std::size_t>(f)];
    fp.pairs.initial.middleCols(f * n, n) = initial;
    fp.pairs.observed.middleCols(f * n, n) =
        tridem::trishear::forward(t.params(), slip, initial, tridem::trishear::Integration{400});
    fp.pairs.slip_fraction.segment(f * n, n).setConstant(slip / slips.back());
  }
  add_noise(fp.pairs.observed, noise, seed);
  fp.parameters = default_set(t);
  return fp;
}

}  // namespace

TEST_CASE(
    "pairs: several frames of one history are fitted together, the p/s profile bottoms at the "
    "truth",
    "[fit][pairs][frames]") {
  Truth t;
  t.ps = 2.0;
  t.apex_deg = 50;
  t.slip = 20;
  FitOptions opt;
  opt.map_ps = opt.map_apex = 0;
  opt.profile_ps = 6;  // p/s 0, 1, ..., 5
  const FitProblem history = history_problem(t, {5, 10, 20}, 0.1, 5);
  const FitResult r = fit(history, opt);
  INFO("ps " << r.values[kPs] << " apex " << r.values[kApex] / deg(1) << " tip " << r.values[kTipX]
             << "," << r.values[kTipY] << " slip " << r.values[kSlip] << " rms " << r.rms);
  CHECK(rel(r.values[kPs], t.ps) < 0.03);
  CHECK(rel(r.values[kApex], deg(t.apex_deg)) < 0.03);
  CHECK(rel(r.values[kSlip], t.slip) < 0.01);
  CHECK(r.n_obs == history.observation_count());
  REQUIRE(r.profile.ps.size() == 6);
  const auto lowest = static_cast<std::size_t>(
      std::min_element(r.profile.rms.begin(), r.profile.rms.end()) - r.profile.rms.begin());
  CHECK(r.profile.ps[lowest] == Approx(2.0));
  // At the true p/s the re-fitted parameters are the truth; the noise (0.1 per component) sets
  // the rms there, and every other node fits worse.
  CHECK(std::abs(r.profile.values[lowest][kTipX] - t.tip_x) < 0.2);
  CHECK(std::abs(r.profile.values[lowest][kTipY] - t.tip_y) < 0.2);
  CHECK(r.profile.rms[lowest] == Approx(0.1 * std::sqrt(2.0)).epsilon(0.15));
  for (std::size_t k = 0; k < r.profile.rms.size(); ++k)
    if (k != lowest) CHECK(r.profile.rms[k] > 1.1 * r.profile.rms[lowest]);
}

TEST_CASE("pairs: slip fractions are validated", "[fit][pairs][frames]") {
  Truth t;
  FitProblem fp = pairs_problem(t);
  fp.pairs.slip_fraction = Eigen::VectorXd::Ones(3);
  CHECK_THROWS_WITH(fp.validate(), Catch::Contains("pairs slip_fraction") &&
                                       Catch::Contains("must be empty or match"));
  fp.pairs.slip_fraction = Eigen::VectorXd::Ones(fp.pairs.initial.cols());
  fp.pairs.slip_fraction(4) = 0;
  CHECK_THROWS_WITH(fp.validate(), Catch::Contains("pairs slip_fraction[4] = 0"));
  FitOptions opt;
  opt.profile_ps = 1;
  CHECK_THROWS_WITH(opt.validate(), Catch::Contains("profile_ps"));
}

TEST_CASE("pairs: a normal-fault fold (slip < 0) recovers p/s, apex, tip and slip",
          "[fit][pairs][normal]") {
  // The hanging wall moves down the fault (slip < 0, the trishear convention); the slip bounds
  // are the mirror of the reverse ones, as a normal run's fit takes them from its sense.
  const auto [dip, ps, apex] =
      GENERATE(table<double, double, double>({{60, 1.5, 60}, {45, 2.5, 90}}));
  Truth t;
  t.fault_deg = dip;
  t.ps = ps;
  t.apex_deg = apex;
  t.slip = -20.0;
  FitProblem fp = pairs_problem(t);
  fp.parameters.spec[kSlip].lower = -40.0;
  fp.parameters.spec[kSlip].upper = 0.0;
  fp.parameters.spec[kSlip].value = -20.0;
  FitOptions opt;
  opt.map_ps = opt.map_apex = 0;
  const FitResult r = fit(fp, opt);
  INFO("dip " << dip << " ps " << r.values[kPs] << " apex "
              << r.values[kApex] * 180 / std::numbers::pi << " tip " << r.values[kTipX] << ","
              << r.values[kTipY] << " slip " << r.values[kSlip] << " rms " << r.rms);
  for (const auto& [p, truth, tolerance] :
       {std::tuple{kPs, ps, 0.02}, {kApex, deg(apex), 0.02}, {kSlip, t.slip, 0.01}}) {
    INFO(param_name(p));
    CHECK(rel(r.values[p], truth) < tolerance);
  }
  CHECK(r.values[kSlip] < 0);
  CHECK(std::hypot(r.values[kTipX] - t.tip_x, r.values[kTipY] - t.tip_y) < 0.1);
  CHECK(r.rms < 0.01);
}
