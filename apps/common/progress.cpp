#include "common/progress.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace tridem::app {

namespace {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  return buf;
}

}  // namespace

void ProgressLine::update(const dem::Simulation& sim) {
  if (listener_) listener_(sim);
  if (!enabled_) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const long done = sim.step() - first_step_;
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  const double eta = rate > 0 ? (last_step_ - sim.step()) / rate : NAN;
  std::fprintf(stderr,
               "\r  step %ld/%ld (%.1f%%)  %.0f steps/s  slip %.3f  broken bonds %zu  ETA %s   ",
               sim.step(), last_step_, 100.0 * sim.step() / last_step_, rate, sim.slip(),
               sim.broken_bond_count(), format_duration(eta).c_str());
  std::fflush(stderr);
  shown_ = true;
}

void ProgressLine::finish() {
  if (shown_) std::fputc('\n', stderr);
  shown_ = false;
}

}  // namespace tridem::app
