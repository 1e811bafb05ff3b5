#include "dem/run.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace tridem::dem {
namespace {

long next_multiple_after(long step, long every) {
  return every > 0 ? (step / every + 1) * every : -1;
}

// Window-start positions of all n discs now: NaN for the growth discs deposited since.
Eigen::Matrix2Xd with_new_discs(const Eigen::Matrix2Xd& start, int n) {
  Eigen::Matrix2Xd out = Eigen::Matrix2Xd::Constant(2, n, std::numeric_limits<double>::quiet_NaN());
  out.leftCols(start.cols()) = start;
  return out;
}

}  // namespace

void run(Simulation& sim, const RunSchedule& sched, RunSink& sink) {
  const Params& p = sim.params();
  if (sched.checkpoint_every < 0)
    throw std::invalid_argument("checkpoint_every = " + std::to_string(sched.checkpoint_every) +
                                ": must be >= 0");
  if (sched.progress_every < 0)
    throw std::invalid_argument("progress_every = " + std::to_string(sched.progress_every) +
                                ": must be >= 0");
  FaultTipTracker tracker(sim);
  const long end = p.steps;

  auto handle = [&](long st, bool checkpoints) {
    for (const auto& [a, b] : p.displacement_windows)
      if (a == st && !sim.window_start(a)) sim.record_window_start(a);
    for (const auto& [a, b] : p.displacement_windows)
      if (b == st) {
        const Eigen::Matrix2Xd* start = sim.window_start(a);
        if (!start)
          throw std::invalid_argument("displacement_windows = " + std::to_string(a) + "_" +
                                      std::to_string(b) +
                                      ": start positions missing (resumed past the window start "
                                      "from a checkpoint that does not hold them)");
        sink.on_displacement(
            a, b, displacement(with_new_discs(*start, sim.particle_count()), sim.positions()));
      }
    // drop window starts no longer needed
    // (a named pair, not a structured binding: clang 14, the fuzz build's compiler, cannot
    // capture a binding in a lambda)
    for (const auto& window : p.displacement_windows) {
      const long a = window.first;
      const bool still_needed =
          std::any_of(p.displacement_windows.begin(), p.displacement_windows.end(),
                      [&](const auto& w) { return w.first == a && w.second > st; });
      if (!still_needed && sim.window_start(a)) sim.forget_window_start(a);
    }
    if (std::find(p.frame_steps.begin(), p.frame_steps.end(), st) != p.frame_steps.end())
      sink.on_frame(sim);
    if (st % p.tip_every == 0) sink.on_tip(tracker.sample(sim));
    if (sched.progress_every > 0 && (st % sched.progress_every == 0 || st == end))
      sink.on_progress(sim);
    if (checkpoints && sched.checkpoint_every > 0 && st % sched.checkpoint_every == 0 && st > 0)
      sink.on_checkpoint(sim);
  };

  // Every event step's observers see a finite state (a frame is never a blown-up one): the
  // integrator's own test catches a position that is not finite at its step, this one also a
  // velocity at an event step.
  sim.check_finite();
  if (sim.step() == 0) handle(0, false);
  while (sim.step() < end) {
    const long st = sim.step();
    long next = end;
    auto consider = [&](long s) {
      if (s > st && s < next) next = s;
    };
    for (long f : p.frame_steps) consider(f);
    for (const auto& [a, b] : p.displacement_windows) {
      consider(a);
      consider(b);
    }
    consider(next_multiple_after(st, p.tip_every));
    consider(next_multiple_after(st, sched.progress_every));
    consider(next_multiple_after(st, sched.checkpoint_every));
    if (sched.stop_requested) {
      const long chunk = std::max(1L, sched.stop_check_every);
      while (next - sim.step() > chunk) {
        sim.advance(chunk);
        if (sched.stop_requested()) {
          sim.check_finite();  // the caller saves this state
          return;
        }
      }
    }
    sim.advance(next - sim.step());
    sim.check_finite();
    handle(next, true);
    if (sched.stop_requested && sched.stop_requested()) return;
  }
}

}  // namespace tridem::dem
