#include <iostream>

#include <CLI/CLI.hpp>

#include "commands/commands.hpp"
#include "common/errors.hpp"
#include "version.hpp"

int main(int argc, char** argv) {
  CLI::App root{"tridem: DEM fault-propagation folds, trishear kinematics and their inversion"};
  root.set_version_flag("--version", std::string(tridem::kVersion));
  root.require_subcommand(1);
  tridem::app::add_simulate_command(root);
  tridem::app::add_trishear_command(root);
  tridem::app::add_bench_command(root);
  tridem::app::add_plot_command(root);
  tridem::app::add_sweep_command(root);
  tridem::app::add_fit_command(root);

  try {
    root.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return root.exit(e);
  } catch (const CLI::ParseError& e) {
    root.exit(e);
    return tridem::app::kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "tridem: error: " << e.what() << '\n';
    return tridem::app::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "tridem: failed: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
