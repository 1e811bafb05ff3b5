#pragma once
// `tridem simulate`'s options: the DEM parameters (config/dem_params) plus files, checkpoints,
// progress and the terminal. Every flag is also a config key with the flag's long name
// (`--breaking-strain 0.05` <-> `breaking-strain = 0.05`); the command line wins over the config
// file. The resolved config (every key's final value) is TOML text that reads back to the same
// run (see docs/run-file.md).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>
#include <CLI/CLI.hpp>

#include "config/dem_params.hpp"

namespace tridem::app {

// One `[[layer]]` table of a config (docs/dem.md "Layered cover"); K defaults to the run's --K.
struct LayerSetting {
  double thickness = 0;
  double breaking_strain = 0;
  std::optional<double> K;
};

struct SimulateOptions {
  ParamInput input;  // physics and schedule
  std::vector<LayerSetting>
      layers;  // config [[layer]] tables, bottom to top (into input.params.layers)
  std::filesystem::path output;           // -o
  std::filesystem::path config_file;      // --config
  std::filesystem::path checkpoint_file;  // default: <output>.ckpt
  std::string assembly_cache;             // directory; "none" disables the cache
  long checkpoint_every = 0;              // [steps]; 0: no checkpoints
  long progress_every = 10000;            // [steps] between progress callbacks
  long stop_after = 0;                    // hidden: stop at the first checkpoint >= this step
  bool resume = false;
  bool quiet = false;
  bool keep_checkpoint = false;
  bool print_config = false;  // print the resolved config and exit
};

// Registers every `tridem simulate` flag, including --config.
void add_simulate_options(CLI::App& cmd, SimulateOptions& options);

// A config's keys into the options the command line left unset (config_file's apply_config),
// plus what only simulate takes: `[[layer]]` tables (layers), and `config = "<file>"`, a base
// config (relative to `dir`, the including file's folder) whose keys apply where this one's and
// the command line's do not. InputError at file:line:column for a bad layer or base.
void apply_simulate_config(CLI::App& cmd, SimulateOptions& options, const toml::table& config,
                           const std::filesystem::path& dir);

// A simulate config's model for a command that takes the model but not the run (`tridem bench
// --config`): its physics keys into `cmd`'s options the command line left unset, its `[[layer]]`
// tables into layers, its base configs likewise. The run's own keys (steps, threads, and those
// `cmd` does not take: frames, windows, output, checkpoints, progress) are checked as simulate
// settings and skipped. InputError at file:line:column.
void apply_model_config(CLI::App& cmd, std::vector<LayerSetting>& layers,
                        const std::filesystem::path& config_file);

// --interface-breaking-strain (simulate, bench), into input.params.interface_breaking_strain.
void add_interface_strain_option(CLI::App& cmd, ParamInput& input);

// Params::layers from the [[layer]] tables (K: the run's --K unless set), and the rules of
// --interface-breaking-strain (finite, > 0, only with layers). Throws InputError naming the flag.
void resolve_layers(CLI::App& cmd, ParamInput& input, const std::vector<LayerSetting>& layers);

// After parsing: the config file read into the options the command line left unset, then every
// value checked (finite, in range; dem::Params::validate), windows parsed, defaults clipped to
// the run length. Throws std::invalid_argument naming the flag.
void resolve_simulate_options(CLI::App& cmd, SimulateOptions& options);

// `tridem simulate --config <file>` resolved in-process for a config text (a sweep case);
// messages name `source` as the file. Throws std::invalid_argument.
SimulateOptions resolve_simulate_config(const std::string& toml_text, const std::string& source);

// Throws InputError at `value` (file, line, column) unless `key = value` is a setting `tridem
// simulate` takes: a known key, a value of its type that the option accepts (`layer`: an array of
// layer tables; `config`: a readable base config, relative to `dir`). Ranges are checked later,
// when a whole config is resolved.
void check_simulate_setting(const toml::key& key, const toml::node& value,
                            const std::filesystem::path& dir = {});

// TOML text of every physics and schedule key with its final value (doubles in shortest
// round-trip form, so it reads back bit for bit), the layers last as `[[layer]]` tables (none in a
// homogeneous run, whose text is as before layers existed). With `physics_only`, only the keys that
// change the run's numbers: that text is what a checkpoint's config hash covers (threads, quiet,
// paths and the like may differ between a run and its resume).
std::string resolved_config_toml(const SimulateOptions& options, bool physics_only = false);

}  // namespace tridem::app
