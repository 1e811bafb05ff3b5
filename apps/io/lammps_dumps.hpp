#pragma once
// `tridem import lammps DIR`: the dumps of an exported LAMMPS model (io/lammps_model) read back
// into a run file (docs/run-file.md, docs/lammps.md). Frames, displacement windows and surfaces
// come from the disc dumps; a bond counts as broken from the first dump that no longer lists it,
// so break steps are known to the dump cadence only (an upper bound); no fault-tip samples.
#include <filesystem>

#include "io/run_file.hpp"

namespace tridem::app {

// Throws InputError "<file>:<line> = <cell>: <rule>" for a missing dump, a wrong header or
// column set, a non-numeric cell, an id out of range or a bond the model does not have.
RunData import_lammps_run(const std::filesystem::path& dir);

}  // namespace tridem::app
