#pragma once
// The default parameters of each mode (docs/fit.md "Parameters", "Modes and inputs"): every
// parameter's reference value and bounds, and which are free. They come from the data (the points'
// extent, a run's basement corner, dip and slip); apps/io/fit_input edits them with --free, --fix
// and --bounds. Values are physical (angles in radians); the dip comes in degrees, the unit the
// run file and --dip give it in, because the fault angle's bounds are whole degrees around it.
#include <vector>

#include <Eigen/Core>

#include "fit/parameters.hpp"
#include "fit/problem.hpp"

namespace tridem::fit {

// Every mode: p/s 1 within [0, 5]; apex 60 within [10, 150] deg; the fault angle at the dip
// within dip -/+ 30 deg clipped to [5, 90]; s at `s` within [min(0.3, s), max(5, s)]. Nothing
// free; the tip and slip are the mode's.
[[nodiscard]] ParameterSet common_defaults(double dip_deg, double s);

// Correspondences (--pairs): the tip within the initial points' x range and from half their
// height (at least 1) below their base to their top, at their middle x and base; the slip up to
// 1.5 x the largest displacement (at least 1e-6), signed by the mean horizontal motion (negative:
// normal), starting at a third of it. Free: ps, apex, tip_x, tip_y, slip.
[[nodiscard]] ParameterSet pairs_defaults(const Pairs& pairs, double dip_deg, double s);

// Deformed traces (--traces): the tip as for pairs over the traces' points; the slip from 0 to
// their height range h (at least 1), at h / 2; then growth_slip_defaults. Free as for pairs.
[[nodiscard]] ParameterSet traces_defaults(const Traces& traces, double dip_deg, double s);

// Growth beds must be deposited within the slip: with growth beds, the slip search starts at the
// largest deposition slip d (by magnitude, its sign: a normal fault's are negative) and spans
// w = max(the current bounds' width, |d| / 2) beyond it, from d (reference d + w / 2). Unchanged
// without growth beds.
void growth_slip_defaults(ParameterSet& set, const Traces& traces);

// What a DEM run says about its frames' fit.
struct RunReference {
  double dip_deg = 45;          // fault dip [deg]: the run's, or --dip
  double tip_x = 0, tip_y = 0;  // basement corner at the cover base [length]
  double cover_thickness = 1;   // [length], cover_thickness()
  double slip = 0;              // signed slip of the last fitted frame [length]
};
// A run's frames (docs/fit.md, mode 1): the initial tip held at the basement corner at the cover
// base, as in the paper (Finch et al. 2003, section 2: freed, a DEM fold's best fit can put it
// deep in the rigid basement, where p/s trades against it; the free tip is the sensitivity
// test), within tip_x -/+ one cover thickness and from one cover thickness below (the effective
// trishear tip of a DEM fold can lie well below the cover base, a zone already wide there) to
// half of one above; the slip at the run's, within 0.5-1.5 x it. Free: ps, apex, slip.
[[nodiscard]] ParameterSet frames_defaults(const RunReference& run, double s);

// Top of the discs `discs` of `initial` above the basement top, at least 1 [length].
[[nodiscard]] double cover_thickness(const Eigen::Matrix2Xd& initial,
                                     const std::vector<Eigen::Index>& discs, double basement_top_y);

// A sample of a run's tracked tip (the run file's /tip).
struct TipSample {
  long step = 0;
  double x = 0, y = 0;
};
// What a DEM run says about one of its displacement windows a_b.
struct WindowReference {
  double dip_deg = 45;               // fault dip [deg]: the run's, or --dip
  long start = 0, end = 0;           // the window's steps a, b
  double tip_x = 0, tip_y = 0;       // basement corner: the tip without a tracked one
  std::vector<TipSample> tip_track;  // the run's tracked tips (may be empty)
  double basement_top_y = 0;         // [length]
  double slip_increment = 0;         // signed slip over the window [length]
};
// A displacement window (docs/fit.md, mode 4): the reference tip is the tracked tip nearest the
// window's middle (the first of equals; the basement corner without any), clamped into the
// search box: x over the window's positions, y from the basement top to their top. The slip at
// the window's increment within 0.5-1.5 x it (0 within [0, 1] without slip). Free: tip_x, tip_y,
// apex.
[[nodiscard]] ParameterSet window_defaults(const VelocityField& field,
                                           const WindowReference& window, double s);

}  // namespace tridem::fit
