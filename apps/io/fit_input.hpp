#pragma once
// The inputs of `tridem fit` as a fit::FitProblem (docs/fit.md "Modes"): correspondences or
// deformed traces from CSV, the free cover discs of a DEM run file (one frame, or several fitted
// together), or one of its displacement windows. This file reads the files and the flags; the
// fit library builds the observations from the run's arrays (fit/observations.hpp) and gives
// each mode's default parameter values, bounds and free set (fit/defaults.hpp: from the data's
// extent, the run's dip, basement corner and slip), which --free/--fix/--bounds edit here.
// Angles are degrees in the flags, radians in the problem.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fit/fit.hpp"
#include "fit/observations.hpp"
#include "io/run_file.hpp"
#include "io/run_observe.hpp"

namespace tridem::app {

class RunReader;

// The flags that choose and shape the problem.
struct FitInputOptions {
  std::string run;             // positional RUN.h5
  std::string frame = "last";  // last, all, a step or a comma list
  std::string pairs, traces, bed_elevations, velocity;
  std::string growth_traces;  // --growth-traces: bed,deposition_slip,x,y (docs/fit.md), or
                              // "run": the run file's own growth-bed tops at the frame
  bool growth_discs = false;  // --growth-discs: a growth run's bonded growth discs join a
                              // run-file frame fit, from their bonding position and slip
  std::optional<double> dip_deg;
  double s = 1.0;
  std::vector<std::string> free, fix, bounds;
  std::optional<double> ps_min;   // --ps-min: lower p/s bound (after --bounds)
  std::string observe = "discs";  // --observe: discs (pairs) | horizons (bed tops, traces mode)
  bool noise_floor = false;       // --robust <kind>:noise-floor: measure the run's noise floor
};

struct FitInput {
  fit::FitProblem problem;   // parameters resolved and validated
  std::string description;   // for the summary and the record's `input`
  std::string store_name;    // run-file modes: /fit/<store_name>
  std::vector<int> bed;      // bed of each observation, for the figure (may be empty;
                             // multi-frame: of each disc of one frame)
  std::vector<long> frames;  // run-file frame mode: the frames fitted (ascending)
  std::string observe;       // run-file frame mode: discs | horizons (empty otherwise)
  Horizons horizons;         // --observe horizons: the fitted bed tops (traces: the problem's)
  std::optional<RunNoiseFloor> noise_floor;  // --robust <kind>:noise-floor
};

// Reads the input `o` names: --pairs or --traces CSV, else the run file `run` (o.run, opened by
// the caller), of which it reads the fitted frames' positions or the fitted window and its
// start positions. Throws InputError naming the flag for bad files, frames, windows and
// parameter flags, std::invalid_argument for a problem the library refuses.
FitInput read_fit_input(const FitInputOptions& o, const RunReader* run);

// The run-file frame fit of `steps` (ascending, held by `run` with their positions) as
// read_fit_input makes it from a run file (discs or horizons, the noise floor, --growth-traces
// run, the parameter flags): `tridem fit RUN.h5` and `tridem fit-benchmark`'s synthetic runs.
FitInput fit_input_from_run(const FitInputOptions& o, const RunData& run,
                            const std::vector<long>& steps);

// --observe and the noise floor of a run-file frame fit (io/run_observe.cpp): with horizons, the
// pairs of `in` become the last frame's bed tops in traces mode (the defaults, the tip held at
// the basement corner, stay); with o.noise_floor, in.noise_floor is measured at the last frame.
void observe_run(FitInput& in, const FitInputOptions& o, const RunData& run);

// The growth observations of a run's frame (docs/run-file.md "Growth strata"; none without growth).
struct GrowthDisc {
  Eigen::Index id;                      // disc id in the run file
  int bed;                              // its growth bed
  double deposition_slip;               // signed slip at its bed's deposition [length]
  Eigen::Vector2d deposition_position;  // where it was bonded (/particles/initial_position)
  Eigen::Vector2d position;             // at the frame
};
using GrowthTracePoint = fit::TracePoint;  // a point of a growth bed's top at the frame
struct GrowthObservations {
  std::vector<GrowthDisc> discs;         // free growth discs bonded by the frame, in id order
  std::vector<GrowthTracePoint> traces;  // bed-top traces of the beds deposited by the frame
};
// Throws InputError naming `field` if the run has no frame `step`.
GrowthObservations growth_observations(const RunData& run, long step,
                                       const std::string& field = "--frame");

// Indices of the free (not welded) pre-growth cover discs of a run (growth discs excluded).
std::vector<Eigen::Index> free_discs(const RunData& run);

// A flag's text as a finite number; InputError naming `field` otherwise.
double parse_number(const std::string& text, const std::string& field);

}  // namespace tridem::app
