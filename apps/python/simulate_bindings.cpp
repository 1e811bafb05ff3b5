// tridem._core.simulate: `tridem simulate` in-process (commands/simulate_command.hpp) on a config
// text that config/ parses as it parses a --config file (the same keys, defaults and messages),
// with progress through a Python callable. The GIL is released while the DEM runs and taken
// back for each callback; an exception the callback raises stops the run (no run file written)
// and reaches the caller.
#include <filesystem>
#include <string>

#include <pybind11/functional.h>
#include <pybind11/pybind11.h>

#include "commands/simulate_command.hpp"
#include "config/simulate_config.hpp"
#include "config/toml_file.hpp"

namespace tridem::python {

namespace py = pybind11;

namespace {

void simulate(const std::string& toml_text, const std::string& source, const std::string& output,
              const py::object& progress) {
  CLI::App cmd;
  app::SimulateOptions o;
  app::add_simulate_options(cmd, o);
  cmd.parse("-q", false);  // no progress line: the callback reports
  o.output = output;
  app::apply_simulate_config(cmd, o, app::parse_toml_text(toml_text, source),
                             std::filesystem::current_path());
  app::SimulateProgress on_progress;
  if (!progress.is_none())
    on_progress = [&progress, steps = &o.input.params.steps](const dem::Simulation& sim) {
      const py::gil_scoped_acquire acquire;
      progress(sim.step(), *steps, sim.slip(), sim.broken_bond_count());
    };
  const py::gil_scoped_release release;
  app::run_simulate(cmd, o, on_progress);
}

}  // namespace

void bind_simulate(py::module_& m) {
  m.def("simulate", &simulate, py::arg("toml_text"), py::arg("source"), py::arg("output"),
        py::arg("progress") = py::none());
}

}  // namespace tridem::python
