#pragma once
// Synthetic "runs" with a known trishear truth (docs/fit.md "Synthetic benchmark"): the shipped
// assembly's discs, marker beds and welding as a DEM run sets them up (dem::Simulation), moved by
// trishear::forward to the study's frame slips, with DEM-like noise and a few discs carried
// across the fault. The result is a RunData, so `tridem fit`'s own run-file path
// (io/fit_input.hpp fit_input_from_run) fits it.
#include <cstdint>
#include <vector>

#include "dem/assembly.hpp"
#include "dem/params.hpp"
#include "io/run_file.hpp"

namespace tridem::app {

struct SyntheticRunOptions {
  double ps = 1.0;           // truth: propagation-to-slip ratio [-]
  double apex_deg = 60.0;    // truth: full apical angle [deg]
  double final_slip = 26.4;  // [length], the paper run's final slip
  // The paper run's frames as fractions of the final slip (steps 132000 ... 1056000 at
  // 2.5e-5 slip per step).
  std::vector<double> fractions = {0.125, 0.3125, 0.625, 0.8125, 1.0};
  double noise = 0.0;  // per-component Gaussian sd added to every free disc at every frame
  // Further per-component Gaussian sd on the free discs the fold has deformed by the frame (its
  // model displacement neither 0 nor the rigid slip vector, beyond 1e-6): the DEM fold's own
  // departure from trishear, far above the rigid block's noise (docs/fit.md).
  double fold_noise = 0.0;
  // Fraction of the free discs carried across the fault (the DEM's failure mode), drawn from
  // the free discs whose initial centre lies within carry_band of the fault segment between the
  // corner and the cover top (capped at that many): a footwall disc moves up-dip with the
  // hanging wall by U(0.75, 1.25) x the frame's slip, a hanging-wall disc stays behind by as much.
  double carried = 0.0;
  double carry_band = 2.0 * dem::kMaxRadius;  // [length]: one disc diameter
  int stride = 1;          // keep every stride-th disc of the assembly (small test runs)
  int increments = 200;    // trishear::forward's increments for the truth
  std::uint64_t seed = 1;  // noise and carried-disc draws
};

struct SyntheticRun {
  RunData run;
  long carried = 0;     // discs carried across the fault
  long candidates = 0;  // discs within carry_band of the fault
};

// The synthetic run of `assembly` (set up with `params`: fault dip, beds, welding; its
// dem::Simulation geometry puts the basement corner, the trishear tip, mid-width at y = 0).
// Frames at steps fraction x final_slip / slip_per_step (slip_per_step 2.5e-5, the paper's).
// Throws std::invalid_argument for fractions outside (0, 1] or not ascending, noise or
// fold_noise < 0,
// carried outside [0, 1], stride < 1.
SyntheticRun synthetic_run(const dem::Params& params, const dem::Assembly& assembly,
                           const SyntheticRunOptions& options);

}  // namespace tridem::app
