// The readers of user input as the CLI calls them (fuzz_readers.hpp says which call where).
#include "fuzz_readers.hpp"

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include "common/errors.hpp"
#include "config/dem_params.hpp"
#include "config/simulate_config.hpp"
#include "dem/params.hpp"
#include "io/fit_input.hpp"
#include "io/fit_record.hpp"
#include "io/run_file.hpp"
#include "io/run_reader.hpp"
#include "study/cases.hpp"

namespace tridem::fuzz {

// `tridem simulate --config FILE -o run.h5` up to the start of the run
// (apps/commands/simulate.cpp run_simulate): the options registered, the command line parsed,
// the config read and resolved (resolve_simulate_options: the TOML, [[layer]] tables, base
// configs, every range), the gravity load checked and the resolved config made. The resolved
// text must read back to the same run (docs/run-file.md): the same physics text (what the
// checkpoint's hash covers); a difference aborts (a finding). The output is the command line's.
void read_simulate_toml(const fs::path& path) {
  CLI::App cmd;
  app::SimulateOptions o;
  app::add_simulate_options(cmd, o);
  cmd.parse("--config " + path.string() + " -o run.h5", false);
  app::resolve_simulate_options(cmd, o);
  app::as_flag_error([&] { dem::check_gravity_load(o.input.params); });
  const std::string resolved = app::resolved_config_toml(o);
  const std::string physics = app::resolved_config_toml(o, true);
  (void)app::fnv1a64(physics);
  const std::string again =
      app::resolved_config_toml(app::resolve_simulate_config(resolved, "resolved.toml"), true);
  if (again != physics) {
    std::cerr << "the resolved config does not read back:\n" << physics << "---\n" << again;
    std::abort();
  }
}

// `tridem sweep --study FILE --list` (apps/commands/sweep.cpp run_sweep): the study file read
// (build_study, read_study_file), its products expanded, every case resolved as `tridem
// simulate` resolves it (distinct_cases) and its config text made.
void read_study_toml(const fs::path& path) {
  app::study::StudyRequest request;
  request.study_file = path;
  const app::study::StudySpec spec = app::study::build_study(request);
  for (const app::study::Case& c : app::study::distinct_cases(app::study::expand(spec)))
    (void)app::study::case_config_toml(c);
}

// A valid traces file (two pre-growth beds, three points each) next to `beside`, for the flags
// that need --traces.
fs::path valid_traces_file(const fs::path& beside) {
  const fs::path file = beside.string() + ".traces.csv";
  std::ofstream(file) << "bed,x,y\n0,-40,10\n0,0,10\n0,40,12\n1,-40,20\n1,0,20\n1,40,23\n";
  return file;
}

// `tridem fit` without a run file (apps/commands/fit.cpp run_fit: read_fit_input(o, nullptr)):
// the problem is built and validated; no fit runs.
static void read_fit_csv(const app::FitInputOptions& o) {
  (void)app::read_fit_input(o, nullptr);
}
void read_pairs_csv(const fs::path& path) {  // --pairs FILE (x0,y0,x,y)
  app::FitInputOptions o;
  o.pairs = path.string();
  read_fit_csv(o);
}
void read_traces_csv(const fs::path& path) {  // --traces FILE (bed,x,y[,deposition_slip])
  app::FitInputOptions o;
  o.traces = path.string();
  read_fit_csv(o);
}
void read_bed_elevations_csv(const fs::path& path) {  // --traces T --bed-elevations FILE
  app::FitInputOptions o;
  o.traces = valid_traces_file(path).string();
  o.bed_elevations = path.string();
  read_fit_csv(o);
}
void read_growth_traces_csv(const fs::path& path) {  // --traces T --growth-traces FILE
  app::FitInputOptions o;
  o.traces = valid_traces_file(path).string();
  o.growth_traces = path.string();
  read_fit_csv(o);
}

// `tridem plot RUN.h5 --figure fit --fit FILE.json` (apps/commands/plot.cpp find_fit:
// read_fit_json); the figure takes the model's values and map, the summary prints the record.
void read_fit_json(const fs::path& path) {
  const app::FitRecord record = app::read_fit_json(path, "--fit");
  (void)app::model_values(record);
  (void)app::model_map(record);
  std::ostringstream summary;
  app::print_fit_summary(summary, record);
  (void)app::fit_json(record);
}

// A run file as `tridem fit RUN.h5` reads it (apps/commands/fit.cpp run_fit): the RunReader
// (header, every frame's attributes and shapes), the incomplete-run note, the fit's input (the
// last frame's free cover discs; a refusal there still reads on); then every frame and window
// as `tridem plot` and the sweep read them (load_all) and each frame's stored fit.
void read_run_file(const fs::path& path) {
  const app::RunReader reader(path, "RUN");
  (void)app::incomplete_note(reader.header(), path.string());
  app::FitInputOptions o;
  o.run = path.string();
  try {
    (void)app::read_fit_input(o, &reader);
  } catch (const std::invalid_argument&) {
  }
  const app::RunData all = reader.load_all();
  for (const auto& frame : all.frames) (void)app::read_frame_fit(reader.file(), frame.first, "RUN");
}

// A cached assembly as the cache reads it (apps/io/assembly_cache.cpp try_load:
// read_assembly_file, whose InputError makes the cache rebuild the assembly).
void read_assembly_file(const fs::path& path) {
  (void)app::read_assembly_file(path, "--assembly-cache");
}

const std::vector<Reader>& readers() {
  static const std::vector<Reader> all{
      {"simulate_toml", read_simulate_toml, ".toml"},
      {"study_toml", read_study_toml, ".toml"},
      {"pairs_csv", read_pairs_csv, ".csv"},
      {"traces_csv", read_traces_csv, ".csv"},
      {"bed_elevations_csv", read_bed_elevations_csv, ".csv"},
      {"growth_traces_csv", read_growth_traces_csv, ".csv"},
      {"fit_json", read_fit_json, ".json"},
      {"run_file", read_run_file, ".h5"},
      {"assembly_file", read_assembly_file, ".h5"},
  };
  return all;
}

bool read_or_refuse(const Reader& reader, const fs::path& path) {
  try {
    reader.read(path);
  } catch (const std::invalid_argument&) {
    return false;
  } catch (const CLI::ParseError&) {
    return false;
  }
  return true;
}

}  // namespace tridem::fuzz
