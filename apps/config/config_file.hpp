#pragma once
// Config files: TOML whose top-level keys are a command's long flag names without `--`.
#include <filesystem>

#include <toml++/toml.h>
#include <CLI/CLI.hpp>

namespace tridem::app {

// Sets the options of `cmd` the command line left unset from `config`'s keys (the command line
// wins). Unknown keys, [sections] and values of the wrong type are InputErrors naming file, line
// and column (config/toml_file). Call after parsing.
void apply_config(CLI::App& cmd, const toml::table& config);

// One `key = value` of a config (the same rules).
void apply_config_entry(CLI::App& cmd, const toml::key& key, const toml::node& value);

// apply_config of the file (nothing if `config_file` is empty); syntax errors and duplicate keys
// name file, line and column too.
void apply_config_file(CLI::App& cmd, const std::filesystem::path& config_file);

}  // namespace tridem::app
