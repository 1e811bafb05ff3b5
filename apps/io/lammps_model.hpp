#pragma once
// The tridem bonded-disc model as a LAMMPS system (docs/lammps.md): `tridem export lammps` writes
// it, `tridem import lammps` reads its dumps back into a run file. LAMMPS 29 Sep 2021 (Debian)
// has per-type bond coefficients and one breaking distance per `fix bond/break`, so the bonds go
// into rest-length classes (bond types): every rest length shared by many bonds (R = r_i + r_j,
// most bonds of `equilibrium = contact`) is a class of its own, exact; the others (R = settled
// distance) are grouped so that no bond's rest length is off by more than a stated fraction.
#include <filesystem>
#include <string>
#include <vector>

#include "dem/simulation.hpp"
#include "io/run_file.hpp"

namespace tridem::app {

struct LammpsExportOptions {
  double rest_length_tolerance = 0.0025;  // largest |R_class - R| / R of a grouped bond [-]
  long grouped_check_every = 20;          // steps between fix bond/break checks of grouped classes
};

// Bond types by rest length: bond b has type type_of_bond[b] (1-based) with rest length
// rest_length[type - 1]; anchored[type - 1] if that R is a contact sum r_i + r_j that bonds have
// exactly (these types hold most bonds and are checked for breaking every step).
struct RestLengthClasses {
  std::vector<double> rest_length;
  std::vector<bool> anchored;
  std::vector<int> type_of_bond;
  long exact_bonds = 0;           // bonds whose type has their own R exactly
  double max_relative_error = 0;  // over every bond, |R_type - R| / R
  double rms_relative_error = 0;
};

// Exact classes: the values r_i + r_j that bonds have exactly (contact sums). A bond within
// `tolerance` above such a value joins it; the rest, sorted, are grouped greedily into spans of
// relative width 2 tolerance and take the span's mid value.
RestLengthClasses rest_length_classes(const std::vector<double>& rest_length,
                                      const std::vector<double>& contact_sum, double tolerance);

// What the exported model is: counts and the rest-length error, for the command's summary and
// the tests.
struct LammpsExportSummary {
  long atoms = 0, bonds = 0, atom_types = 0, bond_types = 0, anchored_bond_types = 0,
       exact_bonds = 0;
  long free = 0, welded_footwall = 0, welded_hanging_wall = 0;
  double max_rest_length_error = 0, rms_rest_length_error = 0;
  std::vector<long> dump_steps;  // frames and window ends (not 0)
};

// Writes DIR/in.tridem, DIR/discs.data, DIR/contact.table, DIR/model.h5 (the run file's static
// part: particles, bonds, config, no frames) and DIR/README for `sim` (as constructed: step 0)
// and `static_data` (fill_static of it). The input dumps to DIR/dumps/ at every step of
// dump_steps.
LammpsExportSummary write_lammps_model(const std::filesystem::path& dir, const dem::Simulation& sim,
                                       const RunData& static_data,
                                       const LammpsExportOptions& options);

// The steps the exported input dumps: the frames and both ends of every displacement window
// (step 0, the exported model itself, excluded).
std::vector<long> lammps_dump_steps(const dem::Params& params);

// File names inside the export directory (the importer reads the same).
inline constexpr const char* kLammpsInput = "in.tridem";
inline constexpr const char* kLammpsModel = "model.h5";
std::filesystem::path lammps_disc_dump(const std::filesystem::path& dir,
                                       long step);  // DIR/dumps/discs.<step>.txt
std::filesystem::path lammps_bond_dump(const std::filesystem::path& dir,
                                       long step);  // DIR/dumps/bonds.<step>.txt

}  // namespace tridem::app
