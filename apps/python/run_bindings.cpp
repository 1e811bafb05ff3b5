// tridem._core.RunFile: a run file opened once (io/run_reader: the header and every frame's
// attributes read and checked at open, the frames' arrays only when asked for). Header arrays are
// views of the reader's memory (the array keeps the RunFile alive); frames and windows are read
// on each call into arrays that own them (no second copy).
#include <memory>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "arrays.hpp"
#include "io/run_observe.hpp"
#include "io/run_reader.hpp"

namespace tridem::python {

namespace {

struct RunFile {
  std::unique_ptr<app::RunReader> reader;
  const app::RunReader& get() const {
    if (!reader) throw py::value_error("run file = (closed): the file was closed");
    return *reader;
  }
};

// A view of `data` (n values) that keeps `owner` (the RunFile) alive.
template <class T>
py::array_t<T> view(const T* data, py::ssize_t n, const py::handle& owner) {
  py::array_t<T> a({n}, {py::ssize_t{sizeof(T)}}, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}
py::array_t<double> points_view(const Eigen::Matrix2Xd& m, const py::handle& owner) {
  py::array_t<double> a({static_cast<py::ssize_t>(m.cols()), py::ssize_t{2}},
                        {py::ssize_t{2 * sizeof(double)}, py::ssize_t{sizeof(double)}}, m.data(),
                        owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}
template <class T>
py::array_t<T> view(const std::vector<T>& v, const py::handle& owner) {
  return view(v.data(), static_cast<py::ssize_t>(v.size()), owner);
}

py::dict attributes(const RunFile& f) {
  const app::RunData& h = f.get().header();
  py::dict d;
  d["version"] = h.version;
  d["config"] = h.config;
  d["units"] = h.units;
  d["seed"] = h.seed;
  d["fault_dip_deg"] = h.fault_dip_deg;
  d["breaking_strain"] = h.breaking_strain;
  d["slip_per_step"] = h.slip_per_step;
  d["sense"] = h.sense == dem::Sense::normal ? "normal" : "reverse";
  d["tip_x"] = h.tip_x;
  d["tip_y"] = h.tip_y;
  d["basement_top_y"] = h.basement_top_y;
  d["width"] = h.width;
  d["particles"] = h.particles;
  d["steps"] = h.steps;
  d["mean_bonds_per_particle"] = h.mean_bonds_per_particle;
  d["gravity_number"] = h.gravity_number;
  d["complete"] = h.complete;
  d["stopped_at_step"] = h.stopped_at_step;
  d["stop_reason"] = h.stop_reason;
  d["growth_rate"] = h.growth_rate;
  d["incomplete_note"] = app::incomplete_note(h, f.get().path().string());
  return d;
}

py::dict particles(const py::object& self) {
  const RunFile& f = self.cast<const RunFile&>();
  const app::RunData& h = f.get().header();
  py::dict d;
  d["radius"] = view(h.radius.data(), h.radius.size(), self);
  d["mass"] = view(h.mass.data(), h.mass.size(), self);
  d["kind"] = view(h.kind, self);
  d["bed"] = view(h.bed, self);
  d["initial_position"] = points_view(h.initial_position, self);
  if (!h.layer.empty()) d["layer"] = view(h.layer, self);
  if (!h.deposited_step.empty()) d["deposited_step"] = view(h.deposited_step, self);
  return d;
}

py::dict bonds(const py::object& self) {
  const app::RunData& h = self.cast<const RunFile&>().get().header();
  py::dict d;
  d["i"] = view(h.bond_i, self);
  d["j"] = view(h.bond_j, self);
  d["rest_length"] = view(h.rest_length, self);
  d["break_step"] = view(h.break_step, self);
  if (!h.bond_breaking_strain.empty()) d["breaking_strain"] = view(h.bond_breaking_strain, self);
  if (!h.bond_K.empty()) d["K"] = view(h.bond_K, self);
  if (!h.bond_formed_step.empty()) d["formed_step"] = view(h.bond_formed_step, self);
  return d;
}

py::dict tip(const py::object& self) {
  const app::TipTrack& t = self.cast<const RunFile&>().get().header().tip;
  py::dict d;
  d["step"] = view(t.step, self);
  d["slip"] = view(t.slip, self);
  d["x"] = view(t.x, self);
  d["y"] = view(t.y, self);
  return d;
}

py::dict frame_info(const RunFile& f, long step) {
  const auto& frames = f.get().frames();
  const auto it = frames.find(step);
  if (it == frames.end())
    throw app::input_error("--frame", step, "no such frame; stored: " + f.get().frame_list());
  py::dict d;
  d["step"] = it->second.step;
  d["slip"] = it->second.slip;
  d["time"] = it->second.time;
  d["broken_bonds"] = it->second.broken_bonds;
  return d;
}

py::object frame_array(const RunFile& f, long step, const std::string& part) {
  app::FrameParts parts{false, false, false, false};
  if (part == "position")
    parts.position = true;
  else if (part == "velocity")
    parts.velocity = true;
  else if (part == "bond_intact")
    parts.bond_intact = true;
  else if (part == "hanging_wall_outline" || part == "footwall_outline")
    parts.outlines = true;
  else
    throw app::input_error("part", part,
                           "must be one of position, velocity, bond_intact, "
                           "hanging_wall_outline, footwall_outline");
  app::RunFrame fr = f.get().frame(step, parts);
  if (part == "position") return points_array(std::move(fr.position));
  if (part == "velocity") return points_array(std::move(fr.velocity));
  if (part == "bond_intact") return vector_array(std::move(fr.bond_intact));
  if (part == "hanging_wall_outline") return points_array(std::move(fr.hanging_wall_outline));
  return points_array(std::move(fr.footwall_outline));
}

// The frame's pre-growth bed tops as `tridem fit --observe horizons` fits them (run_horizons):
// columns bed, x, y and each bed's known (restored) elevation.
py::dict horizons(const RunFile& f, long step) {
  const app::RunData run = f.get().load({step}, app::kPositionsOnly);
  app::Horizons h = app::run_horizons(run, step, "--frame");
  Eigen::Matrix2Xd xy = std::move(h.traces.xy);
  py::dict d;
  d["bed"] = vector_array(std::move(h.traces.bed));
  py::array_t<double> both = points_array(std::move(xy));
  d["x"] = both[py::make_tuple(py::ellipsis(), 0)];
  d["y"] = both[py::make_tuple(py::ellipsis(), 1)];
  py::dict elevation;
  for (const auto& [bed, z] : h.traces.elevation) elevation[py::int_(bed)] = z;
  d["elevation"] = elevation;
  return d;
}

}  // namespace

void bind_run(py::module_& m) {
  py::class_<RunFile>(m, "RunFile")
      .def(py::init([](const std::string& path) {
             return RunFile{std::make_unique<app::RunReader>(path, "run file")};
           }),
           py::arg("path"))
      .def_property_readonly("path", [](const RunFile& f) { return f.get().path().string(); })
      .def_property_readonly("steps", [](const RunFile& f) { return f.get().frame_steps(); })
      .def_property_readonly("windows", [](const RunFile& f) { return f.get().windows(); })
      .def("attributes", &attributes)
      .def("particles", &particles)
      .def("bonds", &bonds)
      .def("tip", &tip)
      .def("resolve_frame",
           [](const RunFile& f, const std::string& frame) { return f.get().resolve_frame(frame); })
      .def("frame_info", &frame_info)
      .def("frame_array", &frame_array, py::arg("step"), py::arg("part"))
      .def("window",
           [](const RunFile& f, long a, long b) {
             return points_array(f.get().window({a, b}));
           })
      .def("horizons", &horizons, py::arg("step"))
      .def("close", [](RunFile& f) { f.reader.reset(); })
      .def_property_readonly("closed", [](const RunFile& f) { return !f.reader; });
}

}  // namespace tridem::python
