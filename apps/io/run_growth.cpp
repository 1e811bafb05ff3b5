// The run-file observations that figures, exports and fits share (io/fit_input.hpp): the free
// cover discs, and a growth run's growth discs and bed tops at a frame.
#include <cmath>

#include "common/errors.hpp"
#include "dem/measures.hpp"
#include "io/fit_input.hpp"
#include "trishear/angles.hpp"

namespace tridem::app {

namespace {

std::string frame_list(const RunData& run) {
  std::string s;
  for (const auto& [step, f] : run.frames) s += (s.empty() ? "" : ", ") + std::to_string(step);
  return s;
}

}  // namespace

std::vector<Eigen::Index> free_discs(const RunData& run) {
  std::vector<Eigen::Index> ids;
  for (Eigen::Index k = 0; k < run.initial_position.cols(); ++k)
    if (run.kind[static_cast<std::size_t>(k)] == 0 &&
        deposited_by(run, static_cast<std::size_t>(k), -1))
      ids.push_back(k);
  return ids;
}

GrowthObservations growth_observations(const RunData& run, long step, const std::string& field) {
  GrowthObservations out;
  if (!has_growth(run)) return out;
  const auto frame = run.frames.find(step);
  if (frame == run.frames.end())
    throw input_error(field, std::to_string(step),
                      "no such frame (frames: " + frame_list(run) + ")");
  const RunFrame& f = frame->second;
  const auto slip_of_bed = [&](int bed) {
    return run.bed_deposited_slip[static_cast<std::size_t>(bed)];
  };
  for (std::size_t k = 0; k < run.deposited_step.size(); ++k) {
    const long deposited = static_cast<long>(run.deposited_step[k]);
    if (deposited < 0 || run.kind[k] != 0 || deposited + run.growth_settle_steps > step) continue;
    const auto id = static_cast<Eigen::Index>(k);
    out.discs.push_back({id, run.bed[k], slip_of_bed(run.bed[k]), run.initial_position.col(id),
                         f.position.col(id)});
  }
  // Bed tops as dem::surface_profile of a simulation trims them: not within one disc diameter
  // of a side wall (the left one moved with the hanging wall). The run's dip goes through the
  // x * (pi / 180) of trishear/angles.hpp, this trim's form from the start, not through
  // dem::radians_from_degrees (x * pi / 180, which can differ in the last bit).
  const int beds = static_cast<int>(run.bed_deposited_step.size());
  const std::vector<dem::SurfaceProfile> tops =
      dem::bed_tops(f.position, run.radius, run.bed, beds, run.width);
  const double diameter = 2 * run.radius.maxCoeff();  // the largest disc's, at any resolution
  const double left =
      f.slip * std::cos(trishear::radians_from_degrees(run.fault_dip_deg)) + diameter;
  const double right = run.width - diameter;
  for (int bed = 0; bed < beds; ++bed) {
    const long deposited = static_cast<long>(run.bed_deposited_step[static_cast<std::size_t>(bed)]);
    if (deposited < 0 || deposited > step) continue;
    const dem::SurfaceProfile& top = tops[static_cast<std::size_t>(bed)];
    for (std::size_t q = 0; q < top.x.size(); ++q)
      if (top.x[q] >= left && top.x[q] <= right)
        out.traces.push_back({bed, slip_of_bed(bed), top.x[q], top.y[q]});
  }
  return out;
}

}  // namespace tridem::app
