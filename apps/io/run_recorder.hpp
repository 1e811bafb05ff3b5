#pragma once
// What `tridem simulate` records while dem::run goes: a dem::RunSink that gathers every observer
// (frames, surfaces, displacement windows, tip samples) into the RunData image of the run file
// (docs/run-file.md), drives the progress line and writes checkpoints (a checkpoint carries that
// RunData, so a resumed run writes the same file).
#include <cstdint>
#include <filesystem>
#include <string>

#include "common/progress.hpp"
#include "dem/errors.hpp"
#include "dem/run.hpp"
#include "io/run_file.hpp"

namespace tridem::app {

// Thrown by the sink after the checkpoint at or past --stop-after (tests of resume).
struct StopRequested {};

// What the run file says about the run in the user's terms: the resolved config and the dip as
// given [deg] (dem::Params holds it in radians).
struct RunLabel {
  std::string config;
  double fault_dip_deg;
};

// Everything the file holds that is not an observer: root attributes, particles, bonds.
void fill_static(RunData& d, const dem::Simulation& sim, const RunLabel& label);

// The run file of a run that stopped on a blow-up (docs/run-file.md "A run that blows up"), at
// `path` (an AtomicOutput's temporary): what `data` gathered, every frame before the step
// `stop` names (complete = 0), and the root attributes stopped_at_step and stop_reason
// (stop.what()). `sim` is the simulation at that step: its static arrays are the run's.
void write_stopped_run_file(const std::filesystem::path& path, RunData& data,
                            const dem::Simulation& sim, const RunLabel& label,
                            const dem::NonFiniteState& stop);

// Gathers every observer into `data` (which a checkpoint carries, so a resumed run writes the
// same file) and writes checkpoints.
class RunRecorder final : public dem::RunSink {
 public:
  RunRecorder(RunData& data, ProgressLine& progress, std::filesystem::path checkpoint_path,
              RunLabel label, std::uint64_t config_hash, long stop_after)
      : data_(data),
        progress_(progress),
        checkpoint_path_(std::move(checkpoint_path)),
        label_(std::move(label)),
        config_hash_(config_hash),
        stop_after_(stop_after) {}

  void on_frame(const dem::Simulation& sim) override;
  void on_displacement(long a, long b, const Eigen::Matrix2Xd& d) override {
    data_.displacement[{a, b}] = d;
  }
  void on_tip(const dem::TipSample& t) override;
  void on_progress(const dem::Simulation& sim) override { progress_.update(sim); }
  void on_checkpoint(const dem::Simulation& sim) override;
  // The checkpoint of `sim` now, whatever its step (a signal's stop); WriteFailed, exit 2, if it
  // cannot be written (the previous one stays).
  void write_checkpoint(const dem::Simulation& sim);

 private:
  RunData& data_;
  ProgressLine& progress_;
  std::filesystem::path checkpoint_path_;
  RunLabel label_;
  std::uint64_t config_hash_;
  long stop_after_;
};

}  // namespace tridem::app
