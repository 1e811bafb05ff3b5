#pragma once
// The fit's observations built from a DEM run's frames given as plain arrays (docs/fit.md "Modes
// and inputs", "Growth strata"): pairs of one or several frames with their slip fractions, a
// growth run's growth discs, a displacement window's start positions, and traces from bed-top
// points. apps/io/fit_input reads the run file and says which discs and frames; the choices of
// how they become observations are here.
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "fit/problem.hpp"

namespace tridem::fit {

// One fitted frame of a run: its step, its signed slip [length] and every disc's position at it
// (2 x N, the columns of the run's initial positions; not owned: it must outlive the call).
struct FrameView {
  long step = 0;
  double slip = 0;
  const Eigen::Matrix2Xd* position = nullptr;
};

// The pairs of a run's frames fitted together: every disc in `discs`, from its column of
// `initial` to its position at each frame, frame after frame (column f * discs.size() + k is
// disc k at frame f). With several frames the observations of frame f carry slip_fraction =
// slip_f / the last frame's slip: one p/s, apex and initial tip for the whole history, the
// fitted slip the last frame's (a single frame's p/s trades off against the tip along the fault
// almost exactly; the history separates them). One frame: no fractions (the full slip).
// Throws std::invalid_argument for no frames, a missing position, a disc outside the columns,
// or several frames whose last has no slip.
[[nodiscard]] Pairs frame_pairs(const Eigen::Matrix2Xd& initial,
                                const std::vector<FrameView>& frames,
                                const std::vector<Eigen::Index>& discs);

// A growth disc of a run (docs/fit.md "Growth strata"): its column, and the step and signed slip
// [length] at which it was bonded (deposition + settling), where its column of the run's initial
// positions holds it.
struct BondedDisc {
  Eigen::Index id = 0;
  long bonded_step = 0;
  double bonded_slip = 0;
};
// Appends to `pairs` every disc of `growth` bonded by a frame (bonded_step <= the frame's step),
// frame after frame and in the order of `growth`: from its initial position at
// slip_start_fraction = bonded_slip / the last frame's slip to its position at the frame at
// slip_fraction = the frame's slip / the last frame's slip (trishear::forward_from). The pairs
// already there get fraction 1 unless they have fractions, and start fraction 0. Returns the
// number appended; with none, `pairs` is left as it was. Throws std::invalid_argument as
// frame_pairs, and when the last frame has no slip.
Eigen::Index add_growth_pairs(Pairs& pairs, const Eigen::Matrix2Xd& initial,
                              const std::vector<FrameView>& frames,
                              const std::vector<BondedDisc>& growth);

// Every disc's position at a stored state of a run: the frame stored at `step`, else (step 0) the
// initial positions; read when asked, the reference valid until the caller returns.
using StatePositions = std::function<const Eigen::Matrix2Xd&(long step)>;

// The positions at the start a of a displacement window a_b of a run that stores frames at
// `frame_steps` (ascending): the frame at a when stored, else the frame at b minus the window's
// `displacement`, else a linear interpolation in step between the stored states around a (step 0
// = the initial positions; after the last frame, the last one). An approximation where it
// interpolates (docs/fit.md, mode 4). Reads the states it uses only.
[[nodiscard]] Eigen::Matrix2Xd window_start_positions(long a, long b,
                                                      const Eigen::Matrix2Xd& displacement,
                                                      const std::vector<long>& frame_steps,
                                                      const StatePositions& positions);

// The velocity mode's observations of window a_b: the discs `discs` at the window's start
// (window_start_positions) and their displacement over it.
[[nodiscard]] VelocityField window_observations(long a, long b,
                                                const Eigen::Matrix2Xd& displacement,
                                                const std::vector<long>& frame_steps,
                                                const StatePositions& positions,
                                                const std::vector<Eigen::Index>& discs);

// A point of a bed's trace, with the signed slip at the bed's deposition [length] (NaN: a
// pre-growth bed).
struct TracePoint {
  int bed = 0;
  double deposition_slip = 0, x = 0, y = 0;
};
// The traces of these points, in their order (deposition_slip of every bed that has one).
[[nodiscard]] Traces traces_of(const std::vector<TracePoint>& points);

// Appends `more` to `traces` (points, beds, deposition slips; known elevations stay). Throws
// std::invalid_argument when a bed of `more` is already a bed of `traces`: beds are identified
// by id, and two traces of one id would be fitted as one bed.
void append_traces(Traces& traces, const Traces& more);

}  // namespace tridem::fit
