#pragma once
// `tridem simulate` in-process: the CLI (commands/simulate.cpp) and the Python module
// (apps/python) run a simulation through this one function, so both resolve a config with the same
// keys, defaults and messages (config/simulate_config) and write the same run file.
#include <functional>

#include <CLI/CLI.hpp>

#include "config/simulate_config.hpp"
#include "dem/simulation.hpp"

namespace tridem::app {

// Called at every progress step (--progress-every) on the calling thread; an exception it throws
// stops the run (no run file; AtomicOutput removes the temporaries) and propagates.
using SimulateProgress = std::function<void(const dem::Simulation&)>;

// Resolves `o` (the options of `cmd`, parsed) and runs it: the run file and its XDMF sidecar, or
// with --print-config the resolved config on stdout.
void run_simulate(CLI::App& cmd, SimulateOptions& o, const SimulateProgress& progress = {});

}  // namespace tridem::app
