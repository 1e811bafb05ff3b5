// The fit recovers known parameters from synthetic folds made by the trishear module.
#include <catch2/catch.hpp>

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

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

}  // namespace

TEST_CASE("pairs: exact data recover p/s and apex within 2%", "[fit][pairs]") {
  const auto [dip, ps, apex, s] = GENERATE(table<double, double, double, double>({
      {45, 2.0, 60, 1.0},
      {30, 0.5, 30, 1.0},
      {60, 3.0, 120, 1.0},
      {45, 1.5, 90, 2.0},
  }));
  Truth t;
  t.fault_deg = dip; t.ps = ps; t.apex_deg = apex; t.s = s;
  FitProblem fp = pairs_problem(t);
  FitOptions opt;
  opt.map_ps = opt.map_apex = 0;
  const FitResult r = fit(fp, opt);
  INFO("dip " << dip << " ps " << r.values[kPs] << " apex " << r.values[kApex] * 180 / std::numbers::pi
              << " tip " << r.values[kTipX] << "," << r.values[kTipY] << " slip " << r.values[kSlip]
              << " rms " << r.rms << " evals " << r.evaluations << " s " << r.seconds);
  CHECK(rel(r.values[kPs], ps) < 0.02);
  CHECK(rel(r.values[kApex], deg(apex)) < 0.02);
  CHECK(std::abs(r.values[kTipX] - t.tip_x) < 0.1);
  CHECK(std::abs(r.values[kTipY] - t.tip_y) < 0.1);
  CHECK(rel(r.values[kSlip], t.slip) < 0.01);
  CHECK(r.rms < 0.01);
  CHECK(r.n_obs == fp.observation_count());
}
