// `tridem import lammps DIR -o run.h5`: the dumps of a LAMMPS run of an exported model
// (io/lammps_dumps) as a run file that fit, plot and sweep read.
#include <iostream>
#include <memory>

#include "commands/commands.hpp"
#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "io/lammps_dumps.hpp"
#include "io/run_file.hpp"

namespace tridem::app {

namespace {

struct ImportOptions {
  std::filesystem::path dir, output;
  bool quiet = false;
};

void run_import_lammps(const ImportOptions& o) {
  if (!std::filesystem::is_directory(o.dir))
    throw input_error("DIR", o.dir.string(), "no such directory");
  AtomicOutput out(o.output, "-o");
  const RunData run = import_lammps_run(o.dir);
  write_run_file(out.temp_path(), run);
  out.commit();
  if (!o.quiet) {
    const RunFrame& last = run.frames.rbegin()->second;
    std::cout << "wrote " << o.output.string() << ": " << run.particles << " discs, "
              << run.frames.size() << " frames, " << last.broken_bonds << " of "
              << run.bond_i.size() << " bonds broken at step " << last.step << "\n";
  }
}

}  // namespace

void add_import_command(CLI::App& root) {
  CLI::App* cmd =
      root.add_subcommand("import", "Read another code's run of an exported model into a run file");
  cmd->require_subcommand(1);
  auto options = std::make_shared<ImportOptions>();
  CLI::App* lammps = cmd->add_subcommand(
      "lammps", "Read the dumps of an exported LAMMPS model (DIR) into a run file");
  lammps
      ->add_option("DIR", options->dir,
                   "directory written by tridem export lammps, after the LAMMPS run")
      ->required();
  lammps->add_option("-o,--output", options->output, "run file (HDF5) to write")->required();
  lammps->add_flag("-q,--quiet", options->quiet, "no summary line");
  lammps->callback([options] { run_import_lammps(*options); });
}

}  // namespace tridem::app
