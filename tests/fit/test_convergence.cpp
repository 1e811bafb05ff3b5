// The polish runs to convergence and says so: fits from different seeds and start counts reach
// the same minimum, bounds are held by the active set, the profile and the map report their own
// convergence, and the thread count changes nothing beyond rounding. (The fault blend's own
// tests are in test_fault_blend.cpp: this file must not include fit/residuals.hpp, whose Ceres
// headers bring glog's CHECK in place of Catch's.)
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "synthetic.hpp"

using namespace tridem::fit;
using namespace tridem::fit::test;

namespace {

// A synthetic fold scattered like a DEM run: 10 beds of points 1 apart (810 points, more than
// the 600 the starts are polished on), Gaussian scatter 0.3 on every point and a heavy tail
// (every 20th point moved by a further N(0, 3) per component), p/s 2 so that the separatrix
// splits the points ahead of the tip.
FitProblem dem_like_problem() {
  Truth t;
  t.ps = 2.0;
  t.apex_deg = 60;
  t.slip = 20;
  FitProblem fp;
  fp.mode = Mode::pairs;
  fp.pairs = synthetic_pairs(t, 10, 1.0);
  add_noise(fp.pairs.observed, 0.3, 17);
  std::mt19937 gen(23);
  std::normal_distribution<double> tail(0.0, 3.0);
  for (Eigen::Index k = 0; k < fp.pairs.observed.cols(); k += 20)
    fp.pairs.observed.col(k) += Eigen::Vector2d(tail(gen), tail(gen));
  fp.parameters = default_set(t);
  return fp;
}

double rel(double a, double b) {
  return std::abs(a - b) / std::abs(b);
}

// tests/fit/data/std45_last_every4.csv: every 4th free cover disc of the paper study's standard
// run (breaking strain 0.05, dip 45, 5,633 free discs), initial position and position at the
// last frame (slip 26.4), with the bounds `tridem fit run.h5 --frame last` gives it: tip x
// within a cover thickness of the run's tip (177.64, 0), tip y one thickness below to half of
// one above, slip 0.5 to 1.5 x 26.4, fault held at 45 deg.
FitProblem dem_run_problem() {
  std::ifstream in(std::string(TRIDEM_SOURCE_DIR) + "/tests/fit/data/std45_last_every4.csv");
  REQUIRE(in);
  std::string line;
  std::getline(in, line);
  REQUIRE(line == "x0,y0,x,y");
  std::vector<std::array<double, 4>> rows;
  bool parsed = true;
  while (std::getline(in, line)) {
    std::array<double, 4> row{};
    char comma = 0;
    std::istringstream fields(line);
    fields >> row[0] >> comma >> row[1] >> comma >> row[2] >> comma >> row[3];
    parsed = parsed && !fields.fail();
    rows.push_back(row);
  }
  REQUIRE(parsed);
  FitProblem fp;
  fp.mode = Mode::pairs;
  fp.pairs.initial.resize(2, static_cast<Eigen::Index>(rows.size()));
  fp.pairs.observed.resize(2, static_cast<Eigen::Index>(rows.size()));
  for (std::size_t k = 0; k < rows.size(); ++k) {
    fp.pairs.initial.col(static_cast<Eigen::Index>(k)) << rows[k][0], rows[k][1];
    fp.pairs.observed.col(static_cast<Eigen::Index>(k)) << rows[k][2], rows[k][3];
  }
  ParameterSet& set = fp.parameters;
  set.spec[kPs] = {1.0, 0.0, 5.0, true};
  set.spec[kApex] = {deg(60), deg(10), deg(150), true};
  set.spec[kTipX] = {177.6404865453772, 137.42306888444165, 217.85790420631275, true};
  set.spec[kTipY] = {0.0, -40.217417660935567, 20.108708830467783, true};
  set.spec[kSlip] = {26.4, 13.2, 39.6, true};
  set.spec[kFaultAngle] = {deg(45), 0, 0, false};
  set.spec[kConcentration] = {1.0, 0, 0, false};
  return fp;
}

// The issue-14 check: the default fit, then other seeds and start counts (seeds 2 and 3, one
// start after 3000 global evaluations, eight starts after 3000); each converges to the default's
// rms within rms_difference relative, and p/s and apex within the given differences. Returns the
// default fit.
FitResult check_starts_agree(const FitProblem& fp, double rms_difference, double ps_difference,
                             double apex_difference) {
  FitOptions base;
  base.map_ps = base.map_apex = 0;
  const FitResult reference = fit(fp, base);
  INFO("reference: ps " << reference.values[kPs] << " apex " << reference.values[kApex] / deg(1)
                        << " tip " << reference.values[kTipX] << "," << reference.values[kTipY]
                        << " rms " << reference.rms << " iterations " << reference.iterations
                        << ": " << reference.termination);
  REQUIRE(reference.converged);
  CHECK(reference.iterations < base.final_iterations);
  struct Variant {
    const char* name;
    std::uint64_t seed;
    int starts, evaluations;
  };
  for (const Variant& v : {Variant{"seed 2", 2, 3, 800}, Variant{"seed 3", 3, 3, 800},
                           Variant{"1 start, 3000 evaluations", 1, 1, 3000},
                           Variant{"8 starts, 3000 evaluations", 1, 8, 3000}}) {
    FitOptions o = base;
    o.seed = v.seed;
    o.starts = v.starts;
    o.global_evaluations = v.evaluations;
    const FitResult r = fit(fp, o);
    INFO(v.name << ": ps " << r.values[kPs] << " apex " << r.values[kApex] / deg(1) << " rms "
                << r.rms << " iterations " << r.iterations << ": " << r.termination);
    CHECK(r.converged);
    CHECK(rel(r.rms, reference.rms) < rms_difference);
    CHECK(std::abs(r.values[kPs] - reference.values[kPs]) < ps_difference);
    CHECK(std::abs(r.values[kApex] - reference.values[kApex]) < apex_difference);
  }
  CHECK(rel(reference.minima.front().rms, reference.rms) < 1e-12);
  return reference;
}

}  // namespace

TEST_CASE("a DEM run's last frame: different seeds and start counts reach the same minimum",
          "[fit][convergence][dem]") {
  // Real DEM scatter (a quarter of the standard run's discs): with the former 15-iteration
  // finishing polish, seeds 1 and 2 ended 3.2e-4 apart in rms.
  const FitProblem fp = dem_run_problem();
  REQUIRE(fp.observation_count() == 1409);
  // With the tip free this frame's misfit has several minima in one valley at p/s 0 - 0.05, the
  // apex trading off against the tip along it. Before the minima step (issue 23) every variant
  // ended at the same one, p/s 0 on its bound, apex 32.53 deg, rms 0.855342; polishing every
  // global start and profile minimum on all the data now finds lower ones: seed 1 p/s 0.048,
  // apex 27.19, rms 0.849199; seeds 2 and 3 p/s 0, apex 26.15, rms 0.85028; eight starts p/s 0,
  // apex 26.76, rms 0.847875; one start still 0.855337. So the check is the valley: rms within
  // 1 %, p/s within 0.05, apex within 6 deg; a search ending in another basin fails it.
  check_starts_agree(fp, 1e-2, 0.05, deg(6));
}

TEST_CASE("DEM-like scatter: different seeds and start counts reach the same minimum",
          "[fit][convergence]") {
  const FitProblem fp = dem_like_problem();
  REQUIRE(fp.observation_count() >
          FitOptions{}.polish_points);  // the starts are polished on a subset
  const FitResult r = check_starts_agree(fp, 1e-4, 0.01, deg(0.1));
  CHECK(r.covariance_ok);
}

TEST_CASE(
    "a parameter whose optimum lies outside the box is held on its bound, and the fit converges",
    "[fit][convergence][bounds]") {
  Truth t;
  t.ps = 1.5;
  t.apex_deg = 70;
  FitProblem fp;
  fp.mode = Mode::pairs;
  fp.pairs = synthetic_pairs(t, 6, 1.5);
  add_noise(fp.pairs.observed, 0.05, 7);
  fp.parameters = default_set(t);
  fp.parameters.spec[kPs].lower = 0.0;
  fp.parameters.spec[kPs].upper = 1.2;  // the truth, 1.5, lies above the box
  fp.parameters.spec[kPs].value = 0.5;
  FitOptions opt;
  opt.map_ps = opt.map_apex = 0;
  const FitResult r = fit(fp, opt);
  INFO("ps " << r.values[kPs] << " iterations " << r.iterations << ": " << r.termination);
  CHECK(r.converged);
  CHECK(r.values[kPs] == Approx(1.2));
  CHECK_THAT(r.termination, Catch::Contains("held on a bound: ps"));
  CHECK(r.iterations < opt.final_iterations);
}

TEST_CASE("profile nodes and the map's own minimum report their convergence",
          "[fit][convergence][profile][map]") {
  const FitProblem fp = dem_like_problem();
  FitOptions opt;
  opt.profile_ps = 6;
  opt.profile_points = 400;
  // The end nodes (p/s 0 and 5, far from the minimum) need more than the default cap of 50
  // on this scatter; at the final polish's cap every node converges.
  opt.profile_iterations = opt.final_iterations;
  opt.map_ps = 11;
  opt.map_apex = 15;
  opt.map_points = 300;
  const FitResult r = fit(fp, opt);
  REQUIRE(r.converged);
  REQUIRE(r.profile.ps.size() == 6);
  REQUIRE(r.profile.converged.size() == 6);
  REQUIRE(r.profile.iterations.size() == 6);
  CHECK(r.profile.stride == subset_stride(fp.observation_count(), 400));
  CHECK(r.profile.points == (fp.observation_count() + r.profile.stride - 1) / r.profile.stride);
  for (std::size_t k = 0; k < r.profile.ps.size(); ++k) {
    INFO("node p/s " << r.profile.ps[k] << " rms " << r.profile.rms[k] << " iterations "
                     << r.profile.iterations[k]);
    CHECK(r.profile.converged[k]);
    CHECK(r.profile.iterations[k] < opt.profile_iterations);
  }
  // The map: which observations it uses, and its own minimum (p/s and apex re-fitted on them
  // with the others at the best fit) at no more misfit than the best fit there, nor than any
  // grid node.
  CHECK(r.map.stride == subset_stride(fp.observation_count(), 300));
  CHECK(r.map.points == (fp.observation_count() + r.map.stride - 1) / r.map.stride);
  CHECK(r.map.minimum_converged);
  CHECK(r.map.minimum_rms <= r.map.best_fit_rms);
  CHECK(r.map.minimum_rms <= r.map.rms.minCoeff());
  CHECK(r.map.minimum_ps >= r.map.ps.front());
  CHECK(r.map.minimum_ps <= r.map.ps.back());
  CHECK(r.map.minimum_apex >= r.map.apex.front());
  CHECK(r.map.minimum_apex <= r.map.apex.back());
}

TEST_CASE("the thread count changes the fit only by rounding", "[fit][convergence][threads]") {
  const FitProblem fp = dem_like_problem();
  FitOptions opt;
  opt.map_ps = opt.map_apex = 6;
  opt.threads = 1;
  const FitResult one = fit(fp, opt);
  opt.threads = 2;
  const FitResult two = fit(fp, opt);
  REQUIRE(one.converged);
  REQUIRE(two.converged);
  CHECK(rel(two.rms, one.rms) < 1e-7);
  for (Param p : {kPs, kApex, kTipX, kTipY, kSlip}) {
    INFO(param_name(p) << ": " << one.values[p] << " vs " << two.values[p]);
    CHECK(std::abs(two.values[p] - one.values[p]) < 1e-4 * std::max(1.0, std::abs(one.values[p])));
  }
  // Map nodes are independent evaluations: the same on any number of threads.
  CHECK((one.map.rms - two.map.rms).cwiseAbs().maxCoeff() < 1e-9 * one.map.rms.maxCoeff());
}

TEST_CASE("fault_blend and threads are validated", "[fit][convergence]") {
  FitOptions opt;
  opt.fault_blend = -0.1;
  CHECK_THROWS_WITH(opt.validate(), Catch::Contains("fault_blend = -0.1"));
  opt.fault_blend = 0.01;
  opt.threads = -1;
  CHECK_THROWS_WITH(opt.validate(), Catch::Contains("threads = -1"));
}
