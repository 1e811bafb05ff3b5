// The Python module tridem._core (docs/python.md): the trishear model, the fit, run files and
// simulate, each through the CLI's own code in apps/ (commands/, config/, io/), so the keywords,
// defaults, files and messages are the CLI's. The package tridem (apps/python/tridem/) wraps it.
#include <pybind11/pybind11.h>

#include "common/errors.hpp"
#include "version.hpp"

namespace py = pybind11;

namespace tridem::python {
void bind_trishear(py::module_& m);
void bind_fit(py::module_& m);
void bind_run(py::module_& m);
void bind_simulate(py::module_& m);
}  // namespace tridem::python

PYBIND11_MODULE(_core, m) {
  m.doc() = "tridem's C++ core: trishear, fit, run files, simulate (use the package tridem)";
  m.attr("__version__") = std::string(tridem::kVersion);
  // app::InputError and std::invalid_argument (the "<field> = <value>: <rule>" messages) are
  // ValueErrors by pybind11's own translation; the others get their Python meaning here.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const tridem::app::WriteFailed& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const tridem::app::Interrupted& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    } catch (const tridem::app::RunFailed& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
  tridem::python::bind_trishear(m);
  tridem::python::bind_fit(m);
  tridem::python::bind_run(m);
  tridem::python::bind_simulate(m);
}
