#include "dem/bench.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

namespace tridem::dem {

BenchResult benchmark(const Simulation& prototype, int threads, long steps, int repeats) {
  if (steps <= 0) throw std::invalid_argument("steps = " + std::to_string(steps) + ": must be > 0");
  if (repeats <= 0) throw std::invalid_argument("repeats = " + std::to_string(repeats) + ": must be > 0");
  std::vector<double> seconds;
  for (int r = 0; r < repeats; ++r) {
    Simulation sim(prototype);
    sim.set_threads(threads);
    const auto t0 = std::chrono::steady_clock::now();
    sim.advance(steps);
    const auto t1 = std::chrono::steady_clock::now();
    seconds.push_back(std::chrono::duration<double>(t1 - t0).count());
  }
  std::sort(seconds.begin(), seconds.end());
  BenchResult out;
  out.particles = prototype.particle_count();
  out.threads = threads;
  out.steps = steps;
  out.repeats = repeats;
  out.best_seconds = seconds.front();
  out.median_seconds = seconds[seconds.size() / 2];
  out.particle_steps_per_second = double(out.particles) * steps / out.best_seconds;
  return out;
}

}  // namespace tridem::dem
