#pragma once
// Benchmark loop for `tridem bench`: times Simulation::advance on a prepared model.
#include "dem/simulation.hpp"

namespace tridem::dem {

struct BenchResult {
  int particles = 0;
  int threads = 0;
  long steps = 0;                      // steps per repeat
  int repeats = 0;
  double best_seconds = 0;             // fastest repeat (wall clock)
  double median_seconds = 0;
  double particle_steps_per_second = 0;   // particles * steps / best_seconds
};

// Copies `prototype`, sets its thread count, and times `steps` steps `repeats` times from the same
// starting state (each repeat restarts from the prototype).
BenchResult benchmark(const Simulation& prototype, int threads, long steps, int repeats);

}  // namespace tridem::dem
