#pragma once
// Every subcommand registers itself on the root CLI11 app; the callbacks throw
// std::invalid_argument (or app::InputError) for bad input, which main() maps to exit 2.
#include <CLI/CLI.hpp>

namespace tridem::app {

// void add_<name>_command(CLI::App& root); one line per subcommand, defined in commands/<name>.cpp
void add_simulate_command(CLI::App& root);
void add_trishear_command(CLI::App& root);
void add_bench_command(CLI::App& root);
void add_plot_command(CLI::App& root);
void add_sweep_command(CLI::App& root);
void add_fit_command(CLI::App& root);
void add_fit_benchmark_command(CLI::App& root);
void add_report_command(CLI::App& root);
void add_export_command(CLI::App& root);
void add_import_command(CLI::App& root);
void add_lab_command(CLI::App& root);

}  // namespace tridem::app
