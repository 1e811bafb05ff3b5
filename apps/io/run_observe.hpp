#pragma once
// What a run-file frame fit observes beyond its discs (docs/fit.md "Horizons only", "Noise-floor
// robust scale"): the frame's pre-growth marker-bed tops with their initial elevations (the
// horizons estimator, `--observe horizons`), and the scatter of the hanging wall's rigid block
// that scales a robust loss (`--robust <kind>:noise-floor`).
#include <string>

#include <Eigen/Core>

#include "fit/noise_floor.hpp"
#include "fit/problem.hpp"
#include "io/run_file.hpp"

namespace tridem::app {

// The pre-growth marker-bed tops of a frame as traces mode takes them.
struct Horizons {
  fit::Traces traces;  // every bed's top points at the frame, with its known elevation
  int beds = 0;        // beds with a trace
  int points = 0;
};
// dem::bed_tops of the pre-growth beds at frame `step` (the upper, hanging-wall copy where the
// fault doubles a bed), trimmed as the growth tops are (io/run_growth.cpp: not within one disc
// diameter of a side wall, the left wall moved by the frame's slip). A bed's known elevation is
// the mean of its initial top profile (the same envelope of the run's initial positions,
// trimmed one disc diameter from each wall): the level it restores to, with the same disc-radius
// offset as the deformed top. Beds with fewer than 3 points at the frame are left out. Throws
// InputError naming `field` when the run has no frame `step` or no bed keeps a trace.
Horizons run_horizons(const RunData& run, long step, const std::string& field = "--observe");

// The noise floor of a run's frame: fit::noise_floor over the free pre-growth cover discs of the
// hanging wall's rigid block.
struct RunNoiseFloor {
  fit::NoiseFloor floor;
  double x_min = 0, x_max = 0;  // the block: discs with initial x in [x_min, x_max]
  std::string region;           // that rule in words, for the record
};
// The block: initial x at least one cover thickness H (fit::cover_thickness) from the left side
// wall (which the run drives with the hanging wall, dragging the discs next to it) and at least
// 2 H behind the basement corner (tip_x - 2 H). A trishear zone rooted at the corner with
// dip + apex / 2 <= 135 degrees stays clear of tip_x - H already, but the DEM's hanging wall
// still deforms between 1 and 2 H behind the corner (docs/fit.md: its scatter halves there), and
// the block should only translate with the slip.
// Throws InputError naming `field` when the run has no frame `step`, the block is empty (a model
// narrower than 2 H left of the corner) or fit::noise_floor refuses it.
RunNoiseFloor run_noise_floor(const RunData& run, long step, const std::string& field = "--robust");

struct FitInput;
struct FitRecord;
// The record's `observe`, `horizons` and `noise_floor` from the fit's input.
void record_observation(FitRecord& record, const FitInput& input);
// The noise-floor loss scale: kNoiseFloorScaleFactor x input.noise_floor's sigma (no change
// without a measured noise floor). Throws InputError naming --robust when sigma is 0 (a noise-free
// block: no scale to take).
void apply_noise_floor(fit::RobustLoss& loss, const FitInput& input);

// `--robust <kind>:noise-floor`: whether the loss takes its scale from the run's noise floor,
// and the same text with a placeholder scale for fit::parse_robust_loss.
bool robust_wants_noise_floor(const std::string& robust);
std::string robust_with_placeholder_scale(const std::string& robust);

}  // namespace tridem::app
