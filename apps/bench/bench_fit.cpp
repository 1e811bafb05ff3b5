// Benchmark of the fit library (brief targets: one fit, global + polish, on 6,000
// correspondences <= 5 s on one core; trace mode on 8 beds of 100 points <= 5 s).
// Usage: bench_fit [pairs|traces|model|all] [points]; run with OMP_NUM_THREADS=1 for one core
// (the fit's threads default to OpenMP's).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include <ceres/jet.h>
#include <fit/fit.hpp>
#include <trishear/angles.hpp>
#include <trishear/trishear.hpp>

namespace {

using namespace tridem;
using Clock = std::chrono::steady_clock;
using trishear::radians_from_degrees;  // of 10, 45, 60, 150 the same double as x * pi / 180
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

const trishear::Params<double> kTruth{
    radians_from_degrees(45), radians_from_degrees(60), 2.0, 1.0, 0.0, 0.0};
constexpr double kSlip = 20.0;

// A cover of `rows` flat beds, `per_row` points each, over x in [-40, 40].
trishear::PointSet cover(int rows, int per_row) {
  std::vector<double> elevations;
  for (int b = 0; b < rows; ++b) elevations.push_back(1.0 + 38.0 * b / std::max(1, rows - 1));
  return trishear::flat_beds(elevations, -40.0, 40.0, 80.0 / (per_row - 1));
}

fit::ParameterSet parameters(bool traces) {
  fit::ParameterSet set;
  const double v[fit::kParamCount] = {kTruth.ps, kTruth.apex_angle,  kTruth.tip_x, kTruth.tip_y,
                                      kSlip,     kTruth.fault_angle, kTruth.s};
  for (int i = 0; i < fit::kParamCount; ++i) set.spec[static_cast<std::size_t>(i)].value = v[i];
  auto free = [&](fit::Param p, double lo, double hi) {
    set.spec[p] = {0.5 * (lo + hi), lo, hi, true};
  };
  free(fit::kPs, 0.0, 5.0);
  free(fit::kApex, radians_from_degrees(10), radians_from_degrees(150));
  free(fit::kTipX, -20, 20);
  free(fit::kTipY, -10, 10);
  if (!traces) free(fit::kSlip, 0.0, 40.0);
  return set;
}

void report(const char* name, const fit::FitResult& r) {
  std::printf(
      "%s: n_obs %d  seconds %.3f (global %.3f, polish+covariance %.3f, map %.3f)  evaluations %ld "
      " rms %.2e  ps %.4f  apex %.3f deg  "
      "tip %.3f,%.3f  slip %.3f\n",
      name, r.n_obs, r.seconds, r.global_seconds, r.polish_seconds, r.map_seconds, r.evaluations,
      r.rms, r.values[fit::kPs], trishear::degrees_from_radians(r.values[fit::kApex]),
      r.values[fit::kTipX], r.values[fit::kTipY], r.values[fit::kSlip]);
  std::printf("  polished %d starts; final polish %s after %d iterations: %s\n", r.starts_polished,
              r.converged ? "converged" : "NOT converged", r.iterations, r.termination.c_str());
}

void bench_model(int n) {
  const trishear::PointSet ps = cover(20, n / 20);
  for (int inc : {24, 48, 1000}) {
    const auto t0 = Clock::now();
    const Eigen::Matrix2Xd out =
        trishear::forward(kTruth, kSlip, ps.xy, trishear::Integration{inc});
    std::printf("model: forward double, %ld points, %d increments: %.4f s\n", ps.xy.cols(), inc,
                since(t0));
  }
  using J = ceres::Jet<double, fit::kParamCount>;
  trishear::Params<J> pj{J(kTruth.fault_angle, 5),
                         J(kTruth.apex_angle, 1),
                         J(kTruth.ps, 0),
                         J(1.0, 6),
                         J(0.0, 2),
                         J(0.0, 3)};
  for (int inc : {24, 48}) {
    const auto t0 = Clock::now();
    double sink = 0;
    for (Eigen::Index k = 0; k < ps.xy.cols(); ++k) {
      const Eigen::Matrix<J, 2, 1> x(J(ps.xy(0, k)), J(ps.xy(1, k)));
      sink += trishear::forward(pj, J(kSlip, 4), x, trishear::Integration{inc})(0).v[0];
    }
    std::printf("model: forward Jet<7>, %ld points, %d increments: %.4f s (%g)\n", ps.xy.cols(),
                inc, since(t0), sink);
  }
}

void bench_pairs(int n) {
  const trishear::PointSet ps = cover(20, n / 20);
  fit::FitProblem fp;
  fp.mode = fit::Mode::pairs;
  fp.pairs.initial = ps.xy;
  fp.pairs.observed = trishear::forward(kTruth, kSlip, ps.xy, trishear::Integration{400});
  fp.parameters = parameters(false);
  fit::FitOptions opt;
  report("pairs", fit::fit(fp, opt));
}

void bench_traces() {
  const trishear::PointSet ps = cover(8, 100);
  fit::FitProblem fp;
  fp.mode = fit::Mode::traces;
  fp.traces.xy = trishear::forward(kTruth, kSlip, ps.xy, trishear::Integration{400});
  fp.traces.bed = ps.bed;
  fp.parameters = parameters(true);
  fit::FitOptions opt;
  report("traces (8 beds x 100 points)", fit::fit(fp, opt));
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "all";
  const int n = argc > 2 ? std::stoi(argv[2]) : 6000;
  if (what == "model" || what == "all") bench_model(n);
  if (what == "pairs" || what == "all") bench_pairs(n);
  if (what == "traces" || what == "all") bench_traces();
  return 0;
}
