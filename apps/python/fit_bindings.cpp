// tridem._core.fit: `tridem fit` (commands/fit_command.hpp, io/fit_input, io/fit_record) with
// the CLI's options by their long flag names ('-' as '_'); the record comes back as the JSON text
// `tridem fit --json` prints (every field of io/fit_schema.cpp's kFitFields).
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "commands/fit_command.hpp"
#include "common/errors.hpp"
#include "io/fit_record.hpp"

namespace tridem::python {

namespace py = pybind11;

namespace {

template <class T>
std::function<void(app::FitCliOptions&, const py::handle&)> setter(T app::FitCliOptions::*field) {
  return [field](app::FitCliOptions& o, const py::handle& v) { o.*field = v.cast<T>(); };
}
template <class T>
std::function<void(app::FitCliOptions&, const py::handle&)> input_setter(
    T app::FitInputOptions::*field) {
  return [field](app::FitCliOptions& o, const py::handle& v) { o.input.*field = v.cast<T>(); };
}

// Every option of `tridem fit`, by its flag's long name with '_' for '-' (dip: --dip, ...).
const std::map<std::string, std::function<void(app::FitCliOptions&, const py::handle&)>>&
fit_options() {
  using I = app::FitInputOptions;
  using O = app::FitCliOptions;
  static const std::map<std::string, std::function<void(O&, const py::handle&)>> options = {
      {"run", input_setter(&I::run)},
      {"frame", input_setter(&I::frame)},
      {"observe", input_setter(&I::observe)},
      {"pairs", input_setter(&I::pairs)},
      {"traces", input_setter(&I::traces)},
      {"growth_traces", input_setter(&I::growth_traces)},
      {"growth_discs", input_setter(&I::growth_discs)},
      {"bed_elevations", input_setter(&I::bed_elevations)},
      {"velocity", input_setter(&I::velocity)},
      {"dip", input_setter(&I::dip_deg)},
      {"s", input_setter(&I::s)},
      {"free", input_setter(&I::free)},
      {"fix", input_setter(&I::fix)},
      {"bounds", input_setter(&I::bounds)},
      {"ps_min", input_setter(&I::ps_min)},
      {"robust", setter(&O::robust)},
      {"output", setter(&O::output)},
      {"store", setter(&O::store)},
      {"evaluations", setter(&O::evaluations)},
      {"starts", setter(&O::starts)},
      {"global_points", setter(&O::global_points)},
      {"map_points", setter(&O::map_points)},
      {"profile_points", setter(&O::profile_points)},
      {"increments", setter(&O::increments)},
      {"seed", setter(&O::seed)},
      {"profile_ps", setter(&O::profile_ps)},
      {"bootstrap", setter(&O::bootstrap)},
      {"bootstrap_seed", setter(&O::bootstrap_seed)},
      {"bootstrap_method", setter(&O::bootstrap_method)},
      {"map", setter(&O::map)},
      {"plot", setter(&O::plot)},
      {"plot_map", setter(&O::plot_map)},
  };
  return options;
}

std::string fit(const py::dict& kwargs) {
  app::FitCliOptions o;
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::str(key);
    const auto it = fit_options().find(name);
    if (it == fit_options().end())
      throw py::type_error("fit() got an unexpected keyword argument '" + name + "'");
    try {
      it->second(o, value);
    } catch (const py::cast_error&) {
      throw py::type_error("fit(): " + name + " = " + std::string(py::repr(value)) +
                           ": not of the option's type");
    }
  }
  const py::gil_scoped_release release;  // the fit holds no Python object
  return app::fit_json(app::run_fit(o));
}

std::vector<std::string> option_names() {
  std::vector<std::string> names;
  for (const auto& [name, set] : fit_options()) names.push_back(name);
  return names;
}

// A stored record: the run file's fit of frame `step` (read_frame_fit), or group `group` of an
// HDF5 file, or a fit JSON file; as JSON text, "" when there is none.
std::string read_fit(const std::string& file, std::optional<long> step,
                     std::optional<std::string> group) {
  std::optional<app::FitRecord> r;
  if (step)
    r = app::read_frame_fit(file, *step, "file");
  else if (group)
    r = app::read_fit_group(file, *group, "file");
  else
    r = app::read_fit_json(file, "file");
  return r ? app::fit_json(*r) : std::string();
}

}  // namespace

void bind_fit(py::module_& m) {
  m.def("fit", &fit, py::arg("options"),
        "`tridem fit` with the options given (names: fit_option_names()); the record as JSON");
  m.def("fit_option_names", &option_names);
  m.def("read_fit", &read_fit, py::arg("file"), py::arg("step") = py::none(),
        py::arg("group") = py::none());
}

}  // namespace tridem::python
