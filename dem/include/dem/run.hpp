#pragma once
// Drives a Simulation from its current step to Params::steps, calling the sink at frame steps,
// displacement-window ends, tip samples, progress and checkpoint intervals.
#include <functional>

#include <Eigen/Core>

#include "dem/observers.hpp"
#include "dem/simulation.hpp"

namespace tridem::dem {

struct RunSink {  // implemented in apps (HDF5, progress line, checkpoints)
  virtual ~RunSink() = default;
  virtual void on_frame(const Simulation&) {}                           // at each frame step
  virtual void on_displacement(long, long, const Eigen::Matrix2Xd&) {}  // window a_b done (b - a)
  virtual void on_tip(const TipSample&) {}
  virtual void on_progress(const Simulation&) {}    // every progress_every
  virtual void on_checkpoint(const Simulation&) {}  // every checkpoint_every
};

struct RunSchedule {
  long checkpoint_every = 0;
  long progress_every = 10000;
  // If set, polled after every event step and at most stop_check_every steps apart between them:
  // when it returns true, run() returns at once, at that step (its events all emitted), with
  // sim.step() < Params::steps. Chunked steps agree bitwise with straight ones (integrator.cpp),
  // so a run checkpointed there and resumed is the uninterrupted run (apps: SIGINT/SIGTERM).
  std::function<bool()> stop_requested;
  long stop_check_every = 100;
};

// Resumable: the state at entry may be a loaded checkpoint. Window-start positions live in the
// Simulation (and its checkpoint), so windows spanning a resume point come out right. Events at
// the entry step are emitted only when the simulation is at step 0 (a resumed run has emitted
// them already). on_checkpoint is called after all other events of that step. A blow-up throws
// NonFiniteState (dem/errors.hpp; Simulation::advance, check_finite): the sink has then had every
// event of the steps before the one it names, and none of that step. Returns at Params::steps, or
// earlier when RunSchedule::stop_requested says so.
void run(Simulation&, const RunSchedule&, RunSink&);

}  // namespace tridem::dem
