#pragma once
// The progress line of long runs: one self-overwriting line on a terminal's stderr (step, percent,
// steps/s, slip, broken bonds, ETA); silent when stderr is not a terminal.
#include <chrono>
#include <functional>

#include "dem/simulation.hpp"

namespace tridem::app {

class ProgressLine {
 public:
  ProgressLine(bool enabled, long first_step, long last_step)
      : enabled_(enabled),
        first_step_(first_step),
        last_step_(last_step),
        start_(std::chrono::steady_clock::now()) {}
  ~ProgressLine() { finish(); }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  void update(const dem::Simulation& sim);
  void finish();
  // Called by every update, shown or not (the Python module's progress callback).
  void set_listener(std::function<void(const dem::Simulation&)> listener) {
    listener_ = std::move(listener);
  }

 private:
  bool enabled_;
  long first_step_, last_step_;
  std::chrono::steady_clock::time_point start_;
  bool shown_ = false;
  std::function<void(const dem::Simulation&)> listener_;
};

}  // namespace tridem::app
