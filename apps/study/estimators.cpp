#include "study/estimators.hpp"

#include <cmath>

#include "common/errors.hpp"

namespace tridem::app::study {

const std::vector<Estimator>& estimators() {
  // Every fit keeps the tip held at the basement corner and frees p/s, apex and slip (tridem
  // fit's run-file defaults). The p/s profile (11 nodes) is also the search for a second basin
  // (`minima`); the bootstrap re-fits each resample from the fit's basins. Only `ls` draws the
  // misfit map (the other fits skip it: the study's time budget, docs/sweep.md).
  const std::string resamples = std::to_string(kStudyBootstrapResamples);
  static const std::vector<Estimator> table = {
      {"ls",
       "fit-history.json",
       "pairs, least squares, frames before the breach",
       FrameRule::before_breach,
       {"--profile-ps", "11", "--bootstrap", resamples}},
      {"robust",
       "fit-robust.json",
       "pairs, Huber loss at the noise floor, frames before the breach",
       FrameRule::before_breach,
       {"--robust", "huber:noise-floor", "--profile-ps", "11", "--map", "0", "--bootstrap",
        resamples}},
      {"horizons",
       "fit-horizons.json",
       "bed tops of the last frame, known elevations",
       FrameRule::last,
       {"--observe", "horizons", "--profile-ps", "11", "--map", "0", "--bootstrap", resamples}},
      {"ls-every",
       "fit-history-every.json",
       "pairs, least squares, every frame",
       FrameRule::every,
       {"--profile-ps", "11", "--map", "0", "--bootstrap", resamples}},
      {"ls-early",
       "fit-history-early.json",
       "pairs, least squares, the frames with slip <= 1/3 of the final",
       FrameRule::early,
       {"--profile-ps", "11", "--map", "0", "--bootstrap", resamples}},
  };
  return table;
}

const Estimator& estimator(const std::string& name, const std::string& field) {
  for (const Estimator& e : estimators())
    if (e.name == name) return e;
  std::string known;
  for (const Estimator& e : estimators()) known += (known.empty() ? "" : ", ") + e.name;
  throw input_error(field, name, "not an estimator (" + known + ", or all)");
}

std::vector<Estimator> select_estimators(const std::string& list, const std::string& field) {
  if (list == "all") return estimators();
  // `ls` (the history fit) and the study's estimator: the statements rest on them, so they are
  // always fitted, first.
  std::vector<Estimator> out = {estimators().front(), estimator(kStudyEstimator, field)};
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = list.find(',', start);
    const std::string name =
        list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const Estimator& e = estimator(name, field);
    bool listed = false;
    for (const Estimator& o : out) listed = listed || o.name == e.name;
    if (!listed) out.push_back(e);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::vector<long> estimator_frames(FrameRule rule, const CaseMeasures& measured) {
  std::vector<long> out;
  switch (rule) {
    case FrameRule::last:
    case FrameRule::every:
      return out;
    case FrameRule::before_breach:
      return frames_before_breach(measured).value_or(std::vector<long>{});
    case FrameRule::early:
      for (const FrameMeasures& f : measured.frame_measures)
        if (std::abs(f.slip) <= kEarlySlipFraction * std::abs(measured.final_slip) * (1 + 1e-12))
          out.push_back(f.step);
      // At least the first frame: a run stored too coarsely for the range still gets a fit.
      if (out.empty() && !measured.frame_measures.empty())
        out.push_back(measured.frame_measures.front().step);
      return out;
  }
  return out;
}

std::string frame_argument(FrameRule rule, const CaseMeasures& measured) {
  if (rule == FrameRule::last) return "last";
  const std::vector<long> frames = estimator_frames(rule, measured);
  if (frames.empty()) return "all";
  std::string text;
  for (long step : frames) text += (text.empty() ? "" : ",") + std::to_string(step);
  return text;
}

}  // namespace tridem::app::study
