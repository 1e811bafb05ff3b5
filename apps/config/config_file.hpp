#pragma once
// Config files: TOML whose top-level keys are a command's long flag names without `--`.
#include <filesystem>

#include <CLI/CLI.hpp>

namespace tridem::app {

// Reads `config_file` (if not empty) into the options of `cmd` the command line left unset.
// Unknown keys, sections and wrong types are errors naming the key. Call after parsing.
void apply_config_file(CLI::App& cmd, const std::filesystem::path& config_file);

}  // namespace tridem::app
