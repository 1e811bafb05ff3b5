#pragma once
// The p/s estimators every run of a study is fitted with (docs/sweep.md "Estimators"), declared
// once as data: which observations, which loss, which frames. The runner turns each into a
// `tridem fit` child writing <run>/<file>; the measures read the files back by the same table;
// the estimators table (estimators.csv/.md) has one row per case and estimator.
#include <optional>
#include <string>
#include <vector>

#include "study/measure.hpp"

namespace tridem::app::study {

// Which stored frames an estimator fits (docs/sweep.md "Estimators"):
enum class FrameRule {
  last,           // the final frame only (a geologist's one section)
  before_breach,  // the frames before the broken-bond front breaches the cover (every frame
                  // where it never does): trishear models a blind tip
  every,          // every stored frame with slip > 0
  early,          // the frames with slip <= kEarlySlipFraction x the final slip: one slip range
                  // common to every packing, whatever its breach
};
// The common slip range: a third of the final slip, the paper run's frames at 3.3 and 8.25 of
// 26.4 units (before the front breaches in 33 of the 35 runs of the 5-packing study).
inline constexpr double kEarlySlipFraction = 1.0 / 3.0;

struct Estimator {
  std::string name;   // table key and column prefix: `ls`, `robust`, `horizons`, ...
  std::string file;   // the fit file in the run's directory
  std::string title;  // one line for the tables' legends
  FrameRule frames = FrameRule::before_breach;
  std::vector<std::string> fit_args;  // `tridem fit` arguments beyond the frames
};

// Every estimator, in table order: `ls` (pairs, least squares, frames before the breach: the
// study's history fit, fit-history.json), `robust` (the same pairs, Huber loss at the DEM's noise
// floor), `horizons` (the last frame's bed tops, traces mode with known elevations), and the
// frame-choice variants of `ls`: `ls-every`, `ls-early`.
const std::vector<Estimator>& estimators();
// The estimator named `name`; InputError naming `field` for an unknown name.
const Estimator& estimator(const std::string& name, const std::string& field);
// "horizons,..." -> `ls` and the study's estimator (always: the statements rest on them) and
// then those, in that order, each once (InputError naming `field` for an unknown name); "all":
// every one.
std::vector<Estimator> select_estimators(const std::string& list, const std::string& field);

// The study's estimator: the one the p/s statements (S20, S24, S33, S34) rest on and
// estimators.md leads with. `robust` recovers the truth of the synthetic benchmark in every
// setting and has the narrowest bootstrap intervals (docs/fit.md "Choosing the study's
// estimator"); before issue 23 the statements used `ls`.
inline constexpr const char* kStudyEstimator = "robust";

// Bootstrap resamples per estimator fit (docs/fit.md "Bootstrap").
inline constexpr int kStudyBootstrapResamples = 200;

// The frames (steps, ascending) `rule` picks from a measured run's stored frames; empty means
// `--frame all` (every frame).
std::vector<long> estimator_frames(FrameRule rule, const CaseMeasures& measured);
// The `--frame` argument for those frames ("last", "all" or a comma list).
std::string frame_argument(FrameRule rule, const CaseMeasures& measured);

}  // namespace tridem::app::study
