#pragma once
// The inputs of `tridem fit` as a fit::FitProblem (docs/fit.md "Modes"): correspondences or
// deformed traces from CSV, the free cover discs of a DEM run file (one frame, or several fitted
// together), or one of its displacement windows. Each mode brings its default parameter values
// and bounds (from the data: extent, the run's dip, tip and slip), which --free/--fix/--bounds
// edit. Angles are degrees in the flags, radians in the problem.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fit/fit.hpp"
#include "io/run_file.hpp"

namespace tridem::app {

// The flags that choose and shape the problem.
struct FitInputOptions {
  std::string run;                     // positional RUN.h5
  std::string frame = "last";          // last, all, a step or a comma list
  std::string pairs, traces, bed_elevations, velocity;
  std::string growth_traces;           // --growth-traces: bed,deposition_slip,x,y (docs/fit.md)
  std::optional<double> dip_deg;
  double s = 1.0;
  std::vector<std::string> free, fix, bounds;
  std::optional<double> ps_min;        // --ps-min: lower p/s bound (after --bounds)
};

struct FitInput {
  fit::FitProblem problem;             // parameters resolved and validated
  std::string description;             // for the summary and the record's `input`
  std::string store_name;              // run-file modes: /fit/<store_name>
  std::vector<int> bed;                // bed of each observation, for the figure (may be empty;
                                       // multi-frame: of each disc of one frame)
  std::vector<long> frames;            // run-file frame mode: the frames fitted (ascending)
};

// Reads the input `o` names: --pairs or --traces CSV, else the run file `run` (read from o.run
// by the caller). Throws InputError naming the flag for bad files, frames, windows and
// parameter flags, std::invalid_argument for a problem the library refuses.
FitInput read_fit_input(const FitInputOptions& o, const std::optional<RunData>& run);

// Indices of the free (not welded) cover discs of a run.
std::vector<Eigen::Index> free_discs(const RunData& run);

// A flag's text as a finite number; InputError naming `field` otherwise.
double parse_number(const std::string& text, const std::string& field);

}  // namespace tridem::app
