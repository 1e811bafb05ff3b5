#pragma once
// Command-line flags and TOML config keys -> dem::Params. Every flag of `tridem simulate` is also a
// config key with the flag's long name (`--breaking-strain 0.05` <-> `breaking-strain = 0.05`);
// the command line wins over the config file. The resolved config (every key's final value) is
// emitted as TOML text that reads back to the same Params (see docs/run-file.md).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "dem/params.hpp"

namespace tridem::app {

// What `tridem simulate` needs beyond the physics: files, threads, schedule, terminal.
struct SimulateOptions {
  dem::Params params;
  std::vector<std::string> windows;       // displacement windows as "a_b" step pairs
  bool frames_given = false;              // false: paper frames clipped to --steps
  bool windows_given = false;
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
  bool print_config = false;              // print the resolved config and exit
};

// Registers the physics flags shared by `simulate` and `bench` (bound into `params`).
void add_dem_param_options(CLI::App& cmd, dem::Params& params);

// Registers every `tridem simulate` flag, including --config.
void add_simulate_options(CLI::App& cmd, SimulateOptions& options);

// Reads `--config` (if given) into the options the command line left unset. Unknown keys, sections
// and wrong types are errors naming the key. Call from the subcommand's callback.
void apply_config_file(CLI::App& cmd, const std::filesystem::path& config_file);

// Finishes the options after parsing: windows parsed, defaults clipped to the run length, every
// value checked (finite, in range; dem::Params::validate). Throws std::invalid_argument.
void resolve_simulate_options(SimulateOptions& options);

// TOML text of every physics and schedule key with its final value (doubles to 17 digits, so it
// reads back bit for bit). With `physics_only`, only the keys that change the run's numbers: that
// text is what a checkpoint's config hash covers (threads, quiet, paths and the like may differ
// between a run and its resume).
std::string resolved_config_toml(const SimulateOptions& options, bool physics_only = false);

// The assembly depends only on these Params; they key the on-disk assembly cache.
std::string assembly_key_text(const dem::Params& params);

// 64-bit FNV-1a of a text (config hashes, cache keys): stable across runs and machines.
std::uint64_t fnv1a64(const std::string& text);

// A TOML basic string: text in double quotes, with " and backslash escaped.
std::string toml_quoted(const std::string& text);

}  // namespace tridem::app
