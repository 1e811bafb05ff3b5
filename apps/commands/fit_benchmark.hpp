#pragma once
// `tridem fit-benchmark` (docs/fit.md "Synthetic benchmark"): synthetic runs with a known
// trishear truth (io/synthetic_run.hpp), each fitted by the study's estimators through `tridem
// fit`'s own run-file path (io/fit_input.hpp fit_input_from_run), and the p/s errors tabulated.
#include <cmath>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "io/synthetic_run.hpp"

namespace tridem::app {

struct FitBenchmarkOptions {
  std::vector<double> truths = {1.0, 2.5};  // p/s of the synthetic folds
  double apex_deg = 60.0;
  int realisations = 20;
  double noise = 0.035;     // per-component sd [length]: the median rigid-block noise floor of
                            // the 7 study cases (packing 1, last frame; docs/fit.md)
  double fold_noise = 0.0;  // further sd on the discs the fold deformed (SyntheticRunOptions)
  double carried = 0.03;    // fraction of the free discs carried across the fault
  int stride = 1;           // every stride-th assembly disc (tests: small runs)
  std::uint64_t seed = 1;   // realisation r of truth t draws with seed + 1000 t + r
  std::string robust_kind = "huber";  // the noise-floor estimator's loss
  int evaluations = 800;              // each fit's global stage (tridem fit's default)
  int bootstrap = 200;  // resamples of each fit's bootstrap (fit/bootstrap.hpp, linearized, from
                        // the fit's minima); 0: none (no interval columns)
  std::vector<std::string> estimators;  // names to run (empty: all of kBenchmarkEstimators)
};

// The estimators: pairs least squares on every frame and on the first two (the frame choice),
// pairs with the noise-floor robust loss on every frame, and the last frame's bed tops.
inline const std::vector<std::string> kBenchmarkEstimators = {"ls-all-frames", "ls-first-two",
                                                              "robust-noise-floor", "horizons"};

struct BenchmarkFit {
  double truth = 0;
  int realisation = 0;
  std::string estimator;
  double ps = 0, apex_deg = 0, slip = 0, rms = 0;
  double loss_scale = 0;  // the robust estimator's: 2.146 x the measured noise floor; 0 none
  bool converged = false;
  long n_obs = 0, carried = 0;
  double seconds = 0;
  // The bootstrap's percentile intervals of p/s (NaN without a bootstrap) and whether a second
  // minimum lies within 5 % of the best rms (fit::FitResult::ambiguous).
  double ci68_lo = NAN, ci68_hi = NAN, ci95_lo = NAN, ci95_hi = NAN;
  bool ambiguous = false;
  [[nodiscard]] double error() const { return ps - truth; }
};

struct BenchmarkSummary {
  double truth = 0;
  std::string estimator;
  int n = 0;
  double mean_error = 0, sd_error = 0, rms_error = 0, max_abs_error = 0;
  double within = 0;  // fraction with |error| <= 0.25
  double mean_seconds = 0;
  // Fractions of the realisations whose bootstrap interval holds the truth (NaN without one),
  // the median 95 % width, and the fraction of ambiguous fits.
  double coverage68 = NAN, coverage95 = NAN, width95 = NAN, ambiguous = 0;
};

// Every fit of the benchmark; `progress` (may be null) gets one line per fit.
std::vector<BenchmarkFit> run_fit_benchmark(const FitBenchmarkOptions& options,
                                            std::ostream* progress = nullptr);
// Per truth and estimator, in the order of their first fit.
std::vector<BenchmarkSummary> summarise(const std::vector<BenchmarkFit>& fits);

}  // namespace tridem::app
