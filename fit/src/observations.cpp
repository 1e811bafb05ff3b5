#include "fit/observations.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tridem::fit {
namespace {

[[noreturn]] void fail(const std::string& field, const std::string& value,
                       const std::string& rule) {
  throw std::invalid_argument(field + " = " + value + ": " + rule);
}

// Frames must be given, each with its positions, and hold every disc asked for.
void check_frames(const Eigen::Matrix2Xd& initial, const std::vector<FrameView>& frames) {
  if (frames.empty()) fail("frames", "none", "at least one frame is needed");
  for (const FrameView& f : frames) {
    if (f.position == nullptr)
      fail("frame " + std::to_string(f.step) + " position", "none", "every frame needs positions");
    if (f.position->cols() != initial.cols())
      fail("frame " + std::to_string(f.step) + " position", std::to_string(f.position->cols()),
           "needs one column per disc (" + std::to_string(initial.cols()) + ")");
  }
}

void check_disc(Eigen::Index id, const Eigen::Matrix2Xd& initial) {
  if (id < 0 || id >= initial.cols())
    fail("disc", std::to_string(id),
         "must be a column of the positions [0, " + std::to_string(initial.cols()) + ")");
}

}  // namespace

Pairs frame_pairs(const Eigen::Matrix2Xd& initial, const std::vector<FrameView>& frames,
                  const std::vector<Eigen::Index>& discs) {
  check_frames(initial, frames);
  for (Eigen::Index id : discs) check_disc(id, initial);
  const double last_slip = frames.back().slip;
  const bool several = frames.size() > 1;
  if (several && last_slip == 0)
    fail("last frame slip", "0", "frames fitted together need slip at the last");
  Pairs pairs;
  const auto per_frame = static_cast<Eigen::Index>(discs.size());
  const auto n = per_frame * static_cast<Eigen::Index>(frames.size());
  pairs.initial.resize(2, n);
  pairs.observed.resize(2, n);
  if (several) pairs.slip_fraction.resize(n);
  pairs.group.reserve(static_cast<std::size_t>(n));  // a disc is one bootstrap group
  Eigen::Index col = 0;
  for (const FrameView& frame : frames) {
    for (Eigen::Index id : discs) {
      pairs.initial.col(col) = initial.col(id);
      pairs.observed.col(col) = frame.position->col(id);
      if (several) pairs.slip_fraction(col) = frame.slip / last_slip;
      pairs.group.push_back(static_cast<int>(id));
      ++col;
    }
  }
  return pairs;
}

Eigen::Index add_growth_pairs(Pairs& pairs, const Eigen::Matrix2Xd& initial,
                              const std::vector<FrameView>& frames,
                              const std::vector<BondedDisc>& growth) {
  check_frames(initial, frames);
  for (const BondedDisc& d : growth) check_disc(d.id, initial);
  const double last_slip = frames.back().slip;
  if (last_slip == 0) fail("last frame slip", "0", "growth discs need slip at the last frame");
  Eigen::Index added = 0;
  for (const FrameView& frame : frames)
    for (const BondedDisc& d : growth) added += d.bonded_step <= frame.step ? 1 : 0;
  if (added == 0) return 0;
  const Eigen::Index n0 = pairs.initial.cols();
  const Eigen::Index n = n0 + added;
  pairs.initial.conservativeResize(2, n);
  pairs.observed.conservativeResize(2, n);
  if (pairs.slip_fraction.size() == 0) pairs.slip_fraction = Eigen::VectorXd::Ones(n0);
  pairs.slip_fraction.conservativeResize(n);
  pairs.slip_start_fraction = Eigen::VectorXd::Zero(n);
  Eigen::Index col = n0;
  for (const FrameView& frame : frames) {
    const double frame_fraction = frame.slip / last_slip;
    for (const BondedDisc& d : growth) {
      if (d.bonded_step > frame.step) continue;
      pairs.initial.col(col) = initial.col(d.id);
      pairs.observed.col(col) = frame.position->col(d.id);
      pairs.slip_fraction(col) = frame_fraction;
      pairs.slip_start_fraction(col) = d.bonded_slip / last_slip;
      if (!pairs.group.empty()) pairs.group.push_back(static_cast<int>(d.id));
      ++col;
    }
  }
  return added;
}

Eigen::Matrix2Xd window_start_positions(long a, long b, const Eigen::Matrix2Xd& displacement,
                                        const std::vector<long>& frame_steps,
                                        const StatePositions& positions) {
  const auto stored = [&](long step) {
    return std::binary_search(frame_steps.begin(), frame_steps.end(), step);
  };
  if (stored(a)) return positions(a);
  if (stored(b)) return positions(b) - displacement;
  long lo = 0;  // the initial positions
  for (long step : frame_steps) {
    if (step >= a) {
      const double w = static_cast<double>(a - lo) / static_cast<double>(step - lo);
      return (1 - w) * positions(lo) + w * positions(step);
    }
    lo = step;
  }
  return positions(lo);  // after the last frame: the closest state there is
}

VelocityField window_observations(long a, long b, const Eigen::Matrix2Xd& displacement,
                                  const std::vector<long>& frame_steps,
                                  const StatePositions& positions,
                                  const std::vector<Eigen::Index>& discs) {
  const Eigen::Matrix2Xd start = window_start_positions(a, b, displacement, frame_steps, positions);
  if (start.cols() != displacement.cols())
    fail("displacement", std::to_string(displacement.cols()) + " columns",
         "needs one column per disc (" + std::to_string(start.cols()) + ")");
  VelocityField field;
  field.position.resize(2, static_cast<Eigen::Index>(discs.size()));
  field.displacement.resize(2, static_cast<Eigen::Index>(discs.size()));
  for (std::size_t k = 0; k < discs.size(); ++k) {
    check_disc(discs[k], start);
    field.position.col(static_cast<Eigen::Index>(k)) = start.col(discs[k]);
    field.displacement.col(static_cast<Eigen::Index>(k)) = displacement.col(discs[k]);
  }
  return field;
}

Traces traces_of(const std::vector<TracePoint>& points) {
  Traces t;
  t.xy.resize(2, static_cast<Eigen::Index>(points.size()));
  for (std::size_t k = 0; k < points.size(); ++k) {
    t.xy.col(static_cast<Eigen::Index>(k)) = Eigen::Vector2d(points[k].x, points[k].y);
    t.bed.push_back(points[k].bed);
    if (!std::isnan(points[k].deposition_slip))
      t.deposition_slip[points[k].bed] = points[k].deposition_slip;
  }
  return t;
}

void append_traces(Traces& traces, const Traces& more) {
  for (int bed : more.bed)
    if (std::find(traces.bed.begin(), traces.bed.end(), bed) != traces.bed.end())
      fail("bed", std::to_string(bed), "is already a bed of the traces (beds need their own ids)");
  const Eigen::Index n0 = traces.xy.cols();
  traces.xy.conservativeResize(2, n0 + more.xy.cols());
  traces.xy.rightCols(more.xy.cols()) = more.xy;
  traces.bed.insert(traces.bed.end(), more.bed.begin(), more.bed.end());
  traces.deposition_slip.insert(more.deposition_slip.begin(), more.deposition_slip.end());
}

}  // namespace tridem::fit
