#pragma once
// `tridem fit`'s options and the fit they ask for, without the terminal: the CLI
// (commands/fit.cpp) prints the record, the Python module (apps/python) returns it; both check the
// same flags with the same messages and write the same files and figures.
#include <string>

#include "fit/fit.hpp"
#include "io/fit_input.hpp"
#include "io/fit_record.hpp"

namespace tridem::app {

struct FitCliOptions {
  FitInputOptions input;  // what to fit (io/fit_input.hpp)
  std::string robust = "none";
  bool json = false;
  std::string output;
  bool store = true;  // run-file modes: also write /fit/<name> into the run file
  int evaluations = fit::FitOptions{}.global_evaluations;
  int starts = fit::FitOptions{}.starts;
  int global_points = fit::FitOptions{}.global_points;
  int map_points = fit::FitOptions{}.map_points;
  int profile_points = fit::FitOptions{}.profile_points;
  int increments = fit::FitOptions{}.increments;
  int profile_ps = 0;
  long seed = 1;
  int bootstrap = 0;  // resamples; 0: none
  long bootstrap_seed = 1;
  std::string bootstrap_method = "linearized";
  std::string map = "21x21";
  std::string plot, plot_map;  // figures: data with the best-fit model; the misfit map
};

// Checks the flags, reads the input, fits, writes -o, --plot, --plot-map and the run file's
// /fit/<name> (unless --no-store) and returns the record. Throws InputError naming the flag.
FitRecord run_fit(const FitCliOptions& o);

}  // namespace tridem::app
