// `tridem export lammps CONFIG -o DIR`: the model `tridem simulate` would run (same options, same
// cached assembly, bonds, rest lengths and welding) written as a LAMMPS system (io/lammps_model,
// docs/lammps.md). `tridem export growth-traces RUN -o CSV`: a growth run's bed-top traces at a
// frame (bed,deposition_slip,x,y), the input of `tridem fit --growth-traces`.
#include <fstream>
#include <iostream>
#include <memory>

#include "commands/commands.hpp"
#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "common/format.hpp"
#include "common/progress.hpp"
#include "config/simulate_config.hpp"
#include "dem/simulation.hpp"
#include "io/assembly_cache.hpp"
#include "io/fit_input.hpp"
#include "io/lammps_model.hpp"
#include "io/run_reader.hpp"
#include "io/run_recorder.hpp"

namespace tridem::app {

namespace {

struct ExportOptions {
  SimulateOptions simulate;
  LammpsExportOptions lammps;
};

void run_export_lammps(CLI::App& cmd, ExportOptions& o) {
  resolve_simulate_options(cmd, o.simulate);
  const dem::Params& p = o.simulate.input.params;
  // The LAMMPS model has one bond style and one pair table for the whole cover.
  if (!p.layers.empty())
    throw input_error("layer", std::to_string(p.layers.size()) + " layers",
                      "tridem export lammps writes a homogeneous cover only");
  as_flag_error([&] { dem::check_gravity_load(p); });
  const dem::Simulation sim(
      p, load_or_build_assembly(p, {o.simulate.assembly_cache, o.simulate.quiet}));
  const RunLabel label{resolved_config_toml(o.simulate), o.simulate.input.degrees.at("dip")};
  RunData data;
  fill_static(data, sim, label);
  ProgressLine silent(false, 0, p.steps);
  RunRecorder(data, silent, {}, label, 0, 0).on_frame(sim);  // step 0: the importer's reference
  const LammpsExportSummary s = write_lammps_model(o.simulate.output, sim, data, o.lammps);
  if (!o.simulate.quiet)
    std::cout << "wrote " << o.simulate.output.string() << ": " << s.atoms << " discs (" << s.free
              << " free, " << s.welded_footwall << " welded footwall, " << s.welded_hanging_wall
              << " welded hanging wall), " << s.bonds << " bonds (" << s.exact_bonds
              << " with their exact rest length) in " << s.bond_types
              << " bond types, rest-length error max " << s.max_rest_length_error << " rms "
              << s.rms_rest_length_error << " of R, " << s.dump_steps.size() << " dumps; run: cd "
              << o.simulate.output.string() << " && mpirun -n 2 lmp -in " << kLammpsInput << "\n";
}

struct GrowthTraceOptions {
  std::string run, frame = "last";
  std::filesystem::path output;
  bool quiet = false;
};

void run_export_growth_traces(const GrowthTraceOptions& o) {
  AtomicOutput out(o.output, "-o");
  const RunReader reader(o.run, "RUN");
  if (!has_growth(reader.header()))
    throw input_error("RUN", o.run, "the run has no growth strata (no /particles/deposited_step)");
  const long step = reader.resolve_frame(o.frame);
  const GrowthObservations g = growth_observations(reader.load({step}, kPositionsOnly), step);
  {
    std::ofstream csv(out.temp_path());
    csv << "bed,deposition_slip,x,y\n";
    for (const GrowthTracePoint& t : g.traces)  // %.17g, as the stream's precision 17 wrote them
      csv << t.bed << ',' << fmt::general(t.deposition_slip, 17) << ',' << fmt::general(t.x, 17)
          << ',' << fmt::general(t.y, 17) << '\n';
    if (!csv) throw input_error("-o", o.output.string(), "write failed");
  }
  out.commit();
  if (!o.quiet)
    std::cout << "wrote " << o.output.string() << ": " << g.traces.size()
              << " bed-top points of the growth beds at frame " << step << "\n";
}

}  // namespace

void add_export_command(CLI::App& root) {
  CLI::App* cmd = root.add_subcommand("export", "Write the DEM model for another code");
  cmd->require_subcommand(1);
  auto options = std::make_shared<ExportOptions>();
  CLI::App* lammps = cmd->add_subcommand(
      "lammps", "Write the model as a LAMMPS input and data file (directory -o)");
  add_simulate_options(*lammps, options->simulate);
  lammps
      ->add_option("config_toml", options->simulate.config_file,
                   "simulate config TOML (as --config)")
      ->check(CLI::ExistingFile);
  lammps
      ->add_option("--rest-length-tolerance", options->lammps.rest_length_tolerance,
                   "largest relative rest-length error of a bond grouped into a shared bond type")
      ->capture_default_str();
  lammps
      ->add_option(
          "--grouped-check-every", options->lammps.grouped_check_every,
          "steps between the breaking checks of grouped bond types (exact types: every step)")
      ->capture_default_str();
  lammps->callback([lammps, options] { run_export_lammps(*lammps, *options); });

  auto traces = std::make_shared<GrowthTraceOptions>();
  CLI::App* growth = cmd->add_subcommand(
      "growth-traces", "Write a growth run's bed-top traces (CSV bed,deposition_slip,x,y)");
  growth->add_option("run", traces->run, "run file (tridem simulate --growth-rate)")
      ->required()
      ->check(CLI::ExistingFile);
  growth->add_option("--frame", traces->frame, "frame step or last")->capture_default_str();
  growth->add_option("-o,--output", traces->output, "CSV file to write")->required();
  growth->add_flag("-q,--quiet", traces->quiet, "no summary line");
  growth->callback([traces] { run_export_growth_traces(*traces); });
}

}  // namespace tridem::app
