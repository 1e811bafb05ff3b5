#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "fit/fit.hpp"

namespace tridem::fit {
namespace {

[[noreturn]] void fail(const std::string& field, const std::string& value,
                       const std::string& rule) {
  throw std::invalid_argument(field + " = " + value + ": " + rule);
}

std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void check_finite(const Eigen::Matrix2Xd& m, const std::string& field) {
  for (Eigen::Index k = 0; k < m.cols(); ++k)
    if (!m.col(k).allFinite())
      fail(field + " column " + std::to_string(k), str(m(0, k)) + "," + str(m(1, k)),
           "coordinates must be finite");
}

// The traces' checks (trace mode, and a pairs fit's further traces).
void validate_traces(const Traces& traces) {
  if (static_cast<Eigen::Index>(traces.bed.size()) != traces.xy.cols())
    fail("traces bed", std::to_string(traces.bed.size()) + " ids",
         "must match the " + std::to_string(traces.xy.cols()) + " points");
  check_finite(traces.xy, "traces");
  std::map<int, int> count;
  for (int b : traces.bed) ++count[b];
  for (const auto& [bed, n] : count) {
    const bool known = traces.elevation.count(bed) > 0;
    const bool growth = traces.deposition_slip.count(bed) > 0;
    const int need = known ? 1 : (growth ? 2 : 3);
    if (n < need)
      fail("traces bed " + std::to_string(bed), std::to_string(n) + " points",
           known    ? "a bed needs at least 1 point"
           : growth ? "a growth bed of unknown level needs at least 2 points"
                    : "a bed of unknown elevation needs at least 3 points");
  }
  for (const auto& [bed, e] : traces.elevation)
    if (!std::isfinite(e)) fail("bed elevation " + std::to_string(bed), str(e), "must be finite");
  for (const auto& [bed, s] : traces.deposition_slip)
    if (!std::isfinite(s))
      fail("deposition_slip of bed " + std::to_string(bed), str(s), "must be finite");
}

}  // namespace

std::string_view mode_name(Mode m) {
  switch (m) {
    case Mode::pairs:
      return "pairs";
    case Mode::traces:
      return "traces";
    case Mode::velocity:
      return "velocity";
  }
  return "?";
}

int FitProblem::observation_count() const {
  switch (mode) {
    case Mode::pairs:
      return static_cast<int>(pairs.initial.cols() + traces.xy.cols());
    case Mode::traces:
      return static_cast<int>(traces.xy.cols());
    case Mode::velocity:
      return static_cast<int>(velocity.position.cols());
  }
  return 0;
}

void FitProblem::validate() const {
  switch (mode) {
    case Mode::pairs:
      if (pairs.initial.cols() == 0) fail("pairs", "0 points", "need at least one correspondence");
      if (pairs.observed.cols() != pairs.initial.cols())
        fail("pairs observed", std::to_string(pairs.observed.cols()) + " points",
             "must match the " + std::to_string(pairs.initial.cols()) + " initial points");
      check_finite(pairs.initial, "pairs initial");
      check_finite(pairs.observed, "pairs observed");
      if (pairs.slip_fraction.size() != 0) {
        if (pairs.slip_fraction.size() != pairs.initial.cols())
          fail("pairs slip_fraction", std::to_string(pairs.slip_fraction.size()) + " values",
               "must be empty or match the " + std::to_string(pairs.initial.cols()) + " points");
        for (Eigen::Index k = 0; k < pairs.slip_fraction.size(); ++k)
          if (!(pairs.slip_fraction(k) > 0) || !std::isfinite(pairs.slip_fraction(k)))
            fail("pairs slip_fraction[" + std::to_string(k) + "]", str(pairs.slip_fraction(k)),
                 "must be a finite number > 0");
      }
      if (pairs.slip_start_fraction.size() != 0) {
        if (pairs.slip_start_fraction.size() != pairs.initial.cols())
          fail("pairs slip_start_fraction",
               std::to_string(pairs.slip_start_fraction.size()) + " values",
               "must be empty or match the " + std::to_string(pairs.initial.cols()) + " points");
        for (Eigen::Index k = 0; k < pairs.slip_start_fraction.size(); ++k) {
          const double start = pairs.slip_start_fraction(k);
          const double end = pairs.slip_fraction.size() != 0 ? pairs.slip_fraction(k) : 1.0;
          if (!(start >= 0 && start <= end) || !std::isfinite(start))
            fail(
                "pairs slip_start_fraction[" + std::to_string(k) + "]", str(start),
                "must be a finite number in [0, the observation's slip_fraction " + str(end) + "]");
        }
      }
      if (!pairs.group.empty() &&
          static_cast<Eigen::Index>(pairs.group.size()) != pairs.initial.cols())
        fail("pairs group", std::to_string(pairs.group.size()) + " ids",
             "must be empty or match the " + std::to_string(pairs.initial.cols()) + " points");
      if (traces.xy.cols() != 0 || !traces.bed.empty()) validate_traces(traces);
      break;
    case Mode::velocity:
      if (velocity.position.cols() == 0)
        fail("velocity", "0 points", "need at least one displacement vector");
      if (velocity.displacement.cols() != velocity.position.cols())
        fail("velocity displacement", std::to_string(velocity.displacement.cols()) + " vectors",
             "must match the " + std::to_string(velocity.position.cols()) + " positions");
      check_finite(velocity.position, "velocity position");
      check_finite(velocity.displacement, "velocity displacement");
      break;
    case Mode::traces: {
      if (traces.xy.cols() == 0) fail("traces", "0 points", "need at least one bed trace");
      validate_traces(traces);
      break;
    }
  }
  parameters.validate();
}

RobustLoss parse_robust_loss(const std::string& text, const std::string& field) {
  RobustLoss loss;
  if (text.empty() || text == "none") return loss;
  const auto colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  if (kind == "huber")
    loss.kind = RobustLoss::Kind::huber;
  else if (kind == "soft_l1")
    loss.kind = RobustLoss::Kind::soft_l1;
  else if (kind == "cauchy")
    loss.kind = RobustLoss::Kind::cauchy;
  else if (kind == "arctan")
    loss.kind = RobustLoss::Kind::arctan;
  else if (kind == "tukey")
    loss.kind = RobustLoss::Kind::tukey;
  else
    fail(field, text, "expected none or <huber|soft_l1|cauchy|arctan|tukey>:<scale>");
  if (colon == std::string::npos) fail(field, text, "a robust loss needs a scale, e.g. cauchy:0.5");
  const std::string scale = text.substr(colon + 1);
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(scale, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != scale.size()) fail(field, text, "the scale after ':' must be a number");
  if (!(value > 0) || !std::isfinite(value))
    fail(field, text, "the scale must be a finite number > 0");
  loss.scale = value;
  return loss;
}

std::string to_string(const RobustLoss& loss) {
  std::string kind;
  switch (loss.kind) {
    case RobustLoss::Kind::none:
      return "none";
    case RobustLoss::Kind::huber:
      kind = "huber";
      break;
    case RobustLoss::Kind::soft_l1:
      kind = "soft_l1";
      break;
    case RobustLoss::Kind::cauchy:
      kind = "cauchy";
      break;
    case RobustLoss::Kind::arctan:
      kind = "arctan";
      break;
    case RobustLoss::Kind::tukey:
      kind = "tukey";
      break;
  }
  return kind + ":" + str(loss.scale);
}

void FitOptions::validate() const {
  auto positive = [](const char* field, long v) {
    if (v < 1) fail(field, std::to_string(v), "must be >= 1");
  };
  auto non_negative = [](const char* field, long v) {
    if (v < 0) fail(field, std::to_string(v), "must be >= 0");
  };
  non_negative("global_evaluations", global_evaluations);
  positive("global_points", global_points);
  positive("global_increments", global_increments);
  positive("starts", starts);
  positive("increments", increments);
  positive("polish_iterations", polish_iterations);
  positive("polish_points", polish_points);
  positive("final_iterations", final_iterations);
  non_negative("threads", threads);
  non_negative("map_ps", map_ps);
  non_negative("map_apex", map_apex);
  non_negative("map_points", map_points);
  non_negative("profile_ps", profile_ps);
  non_negative("profile_points", profile_points);
  positive("profile_iterations", profile_iterations);
  if (profile_ps == 1) fail("profile_ps", "1", "a profile needs at least 2 nodes (or 0 for none)");
  if (!(fault_blend >= 0) || !std::isfinite(fault_blend))
    fail("fault_blend", str(fault_blend), "must be a finite number >= 0");
  if (!(minimum_separation > 0) || !std::isfinite(minimum_separation))
    fail("minimum_separation", str(minimum_separation), "must be a finite number > 0");
  if (!(ambiguous_rms_ratio >= 1) || !std::isfinite(ambiguous_rms_ratio))
    fail("ambiguous_rms_ratio", str(ambiguous_rms_ratio), "must be a finite number >= 1");
  if (!(loss.scale > 0) || !std::isfinite(loss.scale))
    fail("robust loss scale", str(loss.scale), "must be a finite number > 0");
}

}  // namespace tridem::fit
