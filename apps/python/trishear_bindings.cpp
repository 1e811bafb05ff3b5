// tridem._core.trishear_model: `tridem trishear` (commands/trishear_model.hpp) with points from
// NumPy or flat beds, every keyword of the CLI, results as NumPy arrays (no copies).
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "arrays.hpp"
#include "commands/trishear_model.hpp"
#include "trishear/kinematics.hpp"

namespace tridem::python {

namespace {

std::optional<dem::Sense> sense_of(const std::optional<std::string>& sense) {
  if (!sense) return std::nullopt;
  if (*sense == "reverse") return dem::Sense::reverse;
  if (*sense == "normal") return dem::Sense::normal;
  throw app::input_error("--sense", *sense, "must be one of reverse, normal");
}

py::dict trishear_model(
    std::optional<py::array_t<double, py::array::c_style | py::array::forcecast>> points,
    std::optional<std::vector<int>> bed, std::vector<double> beds, double dip, double ps,
    double apex, double slip, double s, std::vector<double> tip, std::optional<std::string> sense,
    int increments, bool backward, std::vector<double> x_range, double dx, std::string growth_beds,
    std::optional<double> growth_rate, std::optional<double> growth_every) {
  app::TrishearOptions o;
  o.dip_deg = dip;
  o.ps = ps;
  o.apex_deg = apex;
  o.slip = slip;
  o.s = s;
  o.tip = std::move(tip);
  o.sense = sense_of(sense);
  o.increments = increments;
  o.backward = backward;
  o.beds = std::move(beds);
  o.x_range = std::move(x_range);
  o.dx = dx;
  o.growth_beds = std::move(growth_beds);
  o.growth_rate = growth_rate;
  o.growth_every = growth_every;
  if (points && !o.beds.empty())
    throw app::input_error("points/beds", "both", "give points or beds, not both");
  std::optional<trishear::PointSet> given;
  if (points) {
    given.emplace();
    given->xy = points_matrix(*points, "points");
    given->bed = bed ? *bed : std::vector<int>(static_cast<std::size_t>(given->xy.cols()), 0);
  } else if (bed) {
    throw app::input_error("bed", "(given)", "applies to points only");
  }
  const trishear::Params<double> params = app::trishear_params(o);
  app::TrishearModel model;
  {
    const py::gil_scoped_release release;  // the integration holds no Python object
    model = app::trishear_model(o, params, given ? &*given : nullptr);
  }
  const Eigen::Vector2d tip1 = trishear::tip_position(params, o.slip);
  py::dict out;
  out["initial"] = points_array(std::move(model.in.xy));
  out["final"] = points_array(std::move(model.out));
  out["bed"] = vector_array(std::move(model.in.bed));
  out["slip"] = o.slip;  // signed (with sense: its sign applied)
  out["final_tip"] = py::make_tuple(tip1.x(), tip1.y());
  if (o.growth()) {
    out["growth_deposited"] = points_array(std::move(model.growth.deposited));
    out["growth_deformed"] = points_array(std::move(model.growth.deformed));
    out["growth_bed"] = vector_array(std::move(model.growth.bed));
    out["deposition_slip"] = vector_array(std::move(model.growth.deposition_slip));
  }
  return out;
}

}  // namespace

void bind_trishear(py::module_& m) {
  const app::TrishearOptions d;
  m.def("trishear_model", &trishear_model, py::arg("points") = py::none(),
        py::arg("bed") = py::none(), py::arg("beds") = std::vector<double>{}, py::kw_only(),
        py::arg("dip"), py::arg("ps"), py::arg("apex"), py::arg("slip"), py::arg("s") = d.s,
        py::arg("tip") = d.tip, py::arg("sense") = py::none(), py::arg("increments") = d.increments,
        py::arg("backward") = false, py::arg("x_range") = d.x_range, py::arg("dx") = d.dx,
        py::arg("growth_beds") = "", py::arg("growth_rate") = py::none(),
        py::arg("growth_every") = py::none(),
        "`tridem trishear`: points (N, 2) or flat beds moved forward or backward; a dict of "
        "arrays");
}

}  // namespace tridem::python
