#include "io/run_file.hpp"

#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "common/errors.hpp"
#include "common/limits.hpp"
#include "common/steps.hpp"
#include "io/hdf5.hpp"

namespace tridem::app {

namespace {

// ---- reading --------------------------------------------------------------------------------
// A file that does not hold the layout is the input's fault (truncated, foreign, incomplete):
// the checks below phrase what is wrong ("dataset /frames/1000/position is missing"), the reader
// turns the ReadFailure into an InputError with the file's path. A damaged file (an HDF5
// checksum fails, the file is truncated) surfaces as an h5::Error whose damaged() is true, which
// the reader reports with the damaged object's path.

struct ReadFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The in-file path of `name` below `g` ("/frames/1000/position").
std::string path_of(const h5::Group& g, const std::string& name) {
  return g.path() == "/" ? "/" + name : g.path() + "/" + name;
}

h5::Group group(const h5::Group& parent, const std::string& name) {
  if (!parent.exists(name)) throw ReadFailure("group " + path_of(parent, name) + " is missing");
  return parent.open_group(name);
}

// Runs `read`; an HDF5 error other than damage becomes the ReadFailure `problem` (damage
// propagates as it is, to be reported as such).
template <class Read>
auto or_fail(Read read, const std::string& problem) {
  try {
    return read();
  } catch (const h5::Error& e) {
    if (e.damaged()) throw;
    throw ReadFailure(problem);
  }
}

std::vector<std::string> member_names(const h5::Group& g) {
  return or_fail([&] { return g.children(); }, "group " + g.path() + " cannot be listed");
}

// A scalar attribute of `g` (or of its child `object`).
template <class T>
T attribute(const h5::Group& g, const std::string& name, const std::string& object = "") {
  const std::string where =
      "attribute " + name + " of " + (object.empty() ? g.path() : path_of(g, object));
  const h5::AttrInfo a = g.attr_info(name, object);
  if (!a.exists) throw ReadFailure(where + " is missing");
  if constexpr (std::is_same_v<T, std::string>) {
    if (!a.is_string) throw ReadFailure(where + " is not a string");
  }
  if (a.elements != 1) throw ReadFailure(where + " is not a scalar");
  return or_fail(
      [&] {
        if constexpr (std::is_same_v<T, std::string>)
          return g.attr_string(name, object);
        else if constexpr (std::is_same_v<T, double>)
          return g.attr_double(name, object);
        else if constexpr (std::is_same_v<T, std::int64_t>)
          return g.attr_int64(name, object);
        else if constexpr (std::is_same_v<T, std::int32_t>)
          return g.attr_int32(name, object);
        else
          return g.attr_uint64(name, object);
      },
      where +
          (std::is_same_v<T, std::string> ? " is unreadable" : " is unreadable or not a number"));
}

// A floating-point attribute that must satisfy `rule_ok`; `rule` says what it must be.
double checked_attribute(const h5::Group& g, const std::string& name, bool (*rule_ok)(double),
                         const char* rule, const std::string& object = "") {
  const double v = attribute<double>(g, name, object);
  if (!rule_ok(v)) {
    std::ostringstream msg;
    msg << "attribute " << name << " of " << (object.empty() ? g.path() : path_of(g, object))
        << " = " << v << ": " << rule;
    throw ReadFailure(msg.str());
  }
  return v;
}
bool finite_coordinate(double v) {
  return std::isfinite(v) && std::abs(v) <= kMaxCoordinate;
}
bool finite_number(double v) {
  return std::isfinite(v);
}

// Checks that dataset `name` has rank 1 (cols == 0) or is rows x cols (`rows` < 0: any row
// count); returns its row count.
long check_dataset(const h5::Group& g, const std::string& name, long rows, std::size_t cols) {
  const std::string where = "dataset " + path_of(g, name);
  const std::vector<std::size_t> dims =
      or_fail([&] { return g.shape(name); }, where + " is missing");
  const std::size_t want_rank = cols == 0 ? 1 : 2;
  if (dims.size() != want_rank)
    throw ReadFailure(where + " has rank " + std::to_string(dims.size()) + ", expected " +
                      std::to_string(want_rank));
  if (cols != 0 && dims[1] != cols)
    throw ReadFailure(where + " has " + std::to_string(dims[1]) + " columns, expected " +
                      std::to_string(cols));
  if (rows >= 0 && dims[0] != static_cast<std::size_t>(rows))
    throw ReadFailure(where + " has " + std::to_string(dims[0]) + " rows, expected " +
                      std::to_string(rows));
  return static_cast<long>(dims[0]);
}

// Dataset `name` checked by check_dataset, then read by `read` (a Group reader).
template <class Read>
auto dataset(const h5::Group& g, const std::string& name, long rows, std::size_t cols, Read read) {
  check_dataset(g, name, rows, cols);
  return or_fail([&] { return (g.*read)(name); }, "dataset " + path_of(g, name) + " is unreadable");
}

// Every value of a floating-point dataset must pass `ok` (finite coordinates, positive lengths).
template <class Values>
void check_values(const Values& values, const h5::Group& g, const std::string& name,
                  bool (*ok)(double), const char* rule) {
  const double* v = values.data();
  for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(values.size()); ++k)
    if (!ok(v[k])) {
      std::ostringstream msg;
      msg << "dataset " << path_of(g, name) << " holds " << v[k] << " (element " << k
          << "): " << rule;
      throw ReadFailure(msg.str());
    }
}

constexpr const char* kFiniteRule = "must be finite";
// Coordinates, lengths, masses and velocities: finite and far from overflow (common/limits.hpp).
std::string bounded_rule() {
  std::ostringstream s;
  s << "must be finite and within +-" << kMaxCoordinate;
  return s.str();
}
const std::string kBoundedRule = bounded_rule();

Eigen::VectorXd eigen_vector(const h5::Group& g, const std::string& name, long rows) {
  std::vector<double> v = dataset(g, name, rows, 0, &h5::Group::read_doubles);
  return Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// An N x 2 dataset of coordinates (positions, displacements, outlines, profiles).
Eigen::Matrix2Xd points(const h5::Group& g, const std::string& name, long rows) {
  Eigen::Matrix2Xd p = dataset(g, name, rows, 2, &h5::Group::read_points);
  check_values(p, g, name, finite_coordinate, kBoundedRule.c_str());
  return p;
}

// An N x 2 dataset over the discs at `step`: NaN rows (both coordinates) allowed for the growth
// discs deposited after it, every other row finite coordinates.
Eigen::Matrix2Xd deposited_points(const h5::Group& g, const std::string& name, const RunData& d,
                                  long step) {
  if (!has_growth(d)) return points(g, name, static_cast<long>(d.particles));
  Eigen::Matrix2Xd p = dataset(g, name, static_cast<long>(d.particles), 2, &h5::Group::read_points);
  for (Eigen::Index i = 0; i < p.cols(); ++i) {
    const bool absent = !deposited_by(d, static_cast<std::size_t>(i), step) &&
                        std::isnan(p(0, i)) && std::isnan(p(1, i));
    if (!absent) check_values(p.col(i), g, name, finite_coordinate, kBoundedRule.c_str());
  }
  return p;
}

// Lengths or masses (radius, mass).
Eigen::VectorXd bounded_vector(const h5::Group& g, const std::string& name, long rows) {
  Eigen::VectorXd v = eigen_vector(g, name, rows);
  check_values(v, g, name, finite_coordinate, kBoundedRule.c_str());
  return v;
}

// Integer codes that index or classify: every value in [lo, hi].
template <class Int>
void check_range(const std::vector<Int>& values, const h5::Group& g, const std::string& name,
                 long long lo, long long hi) {
  for (std::size_t k = 0; k < values.size(); ++k)
    if (values[k] < lo || values[k] > hi)
      throw ReadFailure("dataset " + path_of(g, name) + " holds " + std::to_string(values[k]) +
                        " (element " + std::to_string(k) + "): values must lie in [" +
                        std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

long parse_step(const std::string& text, const std::string& where) {
  if (const std::optional<long> step = step_number(text)) return *step;
  throw ReadFailure(where + "/" + text + " is not named by a step number");
}

h5::File open_file_for_reading(const std::filesystem::path& path, const std::string& field) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw input_error(field, path.string(), "file does not exist");
  try {
    return h5::File(path.string(), h5::File::Mode::read);
  } catch (const h5::Error& e) {
    if (e.damaged()) throw input_error(field, path.string(), h5::damage_text(e, path.string()));
    throw input_error(field, path.string(),
                      "not a readable HDF5 file (truncated or another format)");
  }
}

// Runs `read` on the open file; a ReadFailure or an HDF5 error becomes an InputError naming
// `field` and the path, prefixed by `what` ("not a tridem run file"), or by "damaged file" with
// the damaged object's path when a checksum failed or the file is truncated.
template <class Read>
auto read_or_explain(const std::filesystem::path& path, const std::string& field,
                     const std::string& what, Read read) {
  const h5::File file = open_file_for_reading(path, field);
  try {
    return read(file);
  } catch (const ReadFailure& e) {
    throw input_error(field, path.string(), what + ": " + e.what());
  } catch (const h5::Error& e) {
    if (e.damaged()) throw input_error(field, path.string(), h5::damage_text(e, path.string()));
    throw input_error(field, path.string(), what + ": " + e.what());
  }
}

// Run files, checkpoints and assembly files are written without modification times: the same
// run gives the same bytes.
h5::File create_file(const std::filesystem::path& path) {
  return h5::File(path.string(), h5::File::Mode::truncate, h5::Times::omitted);
}

// ---- the layout -----------------------------------------------------------------------------

void write_layout(h5::Group& file, const RunData& d) {
  file.set_attr("version", d.version);
  file.set_attr("config", d.config);
  file.set_attr("units", d.units);
  file.set_attr("seed", static_cast<std::int64_t>(d.seed));
  file.set_attr("fault_dip_deg", d.fault_dip_deg);
  file.set_attr("breaking_strain", d.breaking_strain);
  file.set_attr("slip_per_step", d.slip_per_step);
  if (d.sense == dem::Sense::normal) file.set_attr("sense", std::string("normal"));
  file.set_attr("tip_x", d.tip_x);
  file.set_attr("tip_y", d.tip_y);
  file.set_attr("basement_top_y", d.basement_top_y);
  file.set_attr("width", d.width);
  file.set_attr("particles", d.particles);
  file.set_attr("steps", d.steps);
  file.set_attr("mean_bonds_per_particle", d.mean_bonds_per_particle);
  file.set_attr("gravity_number", d.gravity_number);
  file.set_attr("complete", std::int32_t{d.complete ? 1 : 0});
  if (has_growth(d)) {
    file.set_attr("growth_rate", d.growth_rate);
    file.set_attr("growth_settle_steps", d.growth_settle_steps);
  }

  {
    h5::Group g = file.create_group("particles");
    g.write("radius", d.radius);
    g.write("mass", d.mass);
    g.write("kind", d.kind);
    g.write("bed", d.bed);
    g.write("initial_position", d.initial_position);
    if (!d.layers.empty()) g.write("layer", d.layer);
    if (has_growth(d)) g.write("deposited_step", d.deposited_step);
    // 0..N-1: the XDMF sidecar's Polyvertex connectivity (one point cell per disc).
    std::vector<std::int32_t> id(static_cast<std::size_t>(d.particles));
    for (std::size_t k = 0; k < id.size(); ++k) id[k] = static_cast<std::int32_t>(k);
    g.write("id", id);
  }
  {
    h5::Group g = file.create_group("bonds");
    Eigen::Matrix2Xi pairs(2, static_cast<Eigen::Index>(d.bond_i.size()));
    for (std::size_t k = 0; k < d.bond_i.size(); ++k)
      pairs.col(static_cast<Eigen::Index>(k)) << d.bond_i[k], d.bond_j[k];
    g.write("pairs", pairs);
    g.write("rest_length", d.rest_length);
    g.write("break_step", d.break_step);
    if (!d.layers.empty()) {
      g.write("breaking_strain", d.bond_breaking_strain);
      g.write("K", d.bond_K);
    }
    if (has_growth(d)) g.write("formed_step", d.bond_formed_step);
  }
  if (has_growth(d)) {
    h5::Group g = file.create_group("beds");
    g.write("deposited_step", d.bed_deposited_step);
    g.write("deposited_slip", d.bed_deposited_slip);
  }
  if (!d.layers.empty()) {
    h5::Group g = file.create_group("layers");
    const auto column = [&](double RunLayer::*field) {
      std::vector<double> values;
      for (const RunLayer& l : d.layers) values.push_back(l.*field);
      return values;
    };
    g.write("thickness", column(&RunLayer::thickness));
    g.write("breaking_strain", column(&RunLayer::breaking_strain));
    g.write("K", column(&RunLayer::K));
    g.write("base", column(&RunLayer::base));
    g.write("top", column(&RunLayer::top));
    g.set_attr("interface_breaking_strain", d.interface_breaking_strain);
  }
  {
    h5::Group g = file.create_group("frames");
    for (const auto& [step, f] : d.frames) {
      h5::Group fg = g.create_group(std::to_string(step));
      fg.set_attr("step", static_cast<std::int64_t>(f.step));
      fg.set_attr("slip", f.slip);
      fg.set_attr("time", f.time);
      fg.set_attr("broken_bonds", static_cast<std::int64_t>(f.broken_bonds));
      fg.write("position", f.position);
      fg.write("velocity", f.velocity);
      fg.write("hanging_wall_outline", f.hanging_wall_outline);
      fg.write("footwall_outline", f.footwall_outline);
      fg.write("bond_intact", f.bond_intact);
    }
  }
  {
    h5::Group g = file.create_group("displacement");
    for (const auto& [window, disp] : d.displacement)
      g.write(std::to_string(window.first) + "_" + std::to_string(window.second), disp);
  }
  {
    h5::Group g = file.create_group("tip");
    g.write("step", d.tip.step);
    g.write("slip", d.tip.slip);
    g.write("x", d.tip.x);
    g.write("y", d.tip.y);
  }
  {
    h5::Group g = file.create_group("surface");
    for (const auto& [step, s] : d.surface) {
      Eigen::Matrix2Xd xy(2, static_cast<Eigen::Index>(s.x.size()));
      for (std::size_t k = 0; k < s.x.size(); ++k)
        xy.col(static_cast<Eigen::Index>(k)) << s.x[k], s.y[k];
      const std::string name = std::to_string(step);
      g.write(name, xy);
      g.set_attr("forelimb_dip_deg", s.forelimb_dip_deg, name);
    }
  }
}

bool positive_number(double v) {
  return std::isfinite(v) && v > 0;
}

// /layers, /particles/layer, /bonds/breaking_strain and /bonds/K of a layered run (m bonds).
void read_layers(const h5::Group& file, RunData& d, long m) {
  const h5::Group g = group(file, "layers");
  const long count = check_dataset(g, "thickness", -1, 0);
  if (count < 1)
    throw ReadFailure("/layers/thickness is empty: a layered run has at least one layer");
  const auto column = [&](const std::string& name, bool (*ok)(double), const char* rule) {
    std::vector<double> values = dataset(g, name, count, 0, &h5::Group::read_doubles);
    check_values(values, g, name, ok, rule);
    return values;
  };
  const std::vector<double> thickness =
      column("thickness", positive_number, "must be a finite number > 0");
  const std::vector<double> strain =
      column("breaking_strain", positive_number, "must be a finite number > 0");
  const std::vector<double> K = column("K", positive_number, "must be a finite number > 0");
  const std::vector<double> base = column("base", finite_coordinate, kBoundedRule.c_str());
  const std::vector<double> top = column("top", finite_coordinate, kBoundedRule.c_str());
  for (long k = 0; k < count; ++k)
    d.layers.push_back({thickness[k], strain[k], K[k], base[k], top[k]});
  d.interface_breaking_strain =
      checked_attribute(g, "interface_breaking_strain", finite_number, kFiniteRule);
  const h5::Group particles = group(file, "particles");
  d.layer = dataset(particles, "layer", static_cast<long>(d.particles), 0, &h5::Group::read_int32);
  check_range(d.layer, particles, "layer", 0, count - 1);
  const h5::Group bonds = group(file, "bonds");
  d.bond_breaking_strain = dataset(bonds, "breaking_strain", m, 0, &h5::Group::read_doubles);
  check_values(d.bond_breaking_strain, bonds, "breaking_strain", positive_number,
               "must be a finite number > 0");
  d.bond_K = dataset(bonds, "K", m, 0, &h5::Group::read_doubles);
  check_values(d.bond_K, bonds, "K", positive_number, "must be a finite number > 0");
}

RunData read_layout(const h5::Group& file) {
  RunData d;
  d.version = attribute<std::string>(file, "version");
  if (d.version.rfind("tridem-run ", 0) != 0)
    throw ReadFailure("root attribute version = \"" + d.version + "\" is not a tridem run file");
  d.config = attribute<std::string>(file, "config");
  d.units = attribute<std::string>(file, "units");
  d.seed = static_cast<std::uint64_t>(attribute<std::int64_t>(file, "seed"));
  d.fault_dip_deg = attribute<double>(file, "fault_dip_deg");
  d.breaking_strain = attribute<double>(file, "breaking_strain");
  d.slip_per_step = checked_attribute(file, "slip_per_step", finite_number, kFiniteRule);
  if (file.has_attr("sense")) {
    const std::string sense = attribute<std::string>(file, "sense");
    if (sense != "reverse" && sense != "normal")
      throw ReadFailure("attribute sense of / = \"" + sense + "\": must be reverse or normal");
    d.sense = sense == "normal" ? dem::Sense::normal : dem::Sense::reverse;
  }
  d.tip_x = checked_attribute(file, "tip_x", finite_coordinate, kBoundedRule.c_str());
  d.tip_y = checked_attribute(file, "tip_y", finite_coordinate, kBoundedRule.c_str());
  d.basement_top_y =
      checked_attribute(file, "basement_top_y", finite_coordinate, kBoundedRule.c_str());
  d.width = checked_attribute(file, "width", finite_coordinate, kBoundedRule.c_str());
  d.particles = attribute<std::int64_t>(file, "particles");
  if (d.particles <= 0 || d.particles > kMaxRunParticles)
    throw ReadFailure("attribute particles of / = " + std::to_string(d.particles) +
                      ": must lie in [1, " + std::to_string(kMaxRunParticles) + "]");
  d.steps = attribute<std::int64_t>(file, "steps");
  if (d.steps < 0)
    throw ReadFailure("attribute steps of / = " + std::to_string(d.steps) + ": must be >= 0");
  d.mean_bonds_per_particle = attribute<double>(file, "mean_bonds_per_particle");
  // Optional: run files written before the attribute existed read as NaN.
  d.gravity_number =
      file.has_attr("gravity_number") ? attribute<double>(file, "gravity_number") : NAN;
  d.complete = attribute<std::int32_t>(file, "complete") == 1;
  const long n = static_cast<long>(d.particles);

  {
    const h5::Group g = group(file, "particles");
    d.radius = bounded_vector(g, "radius", n);
    d.mass = bounded_vector(g, "mass", n);
    d.kind = dataset(g, "kind", n, 0, &h5::Group::read_int8);
    check_range(d.kind, g, "kind", 0, 2);
    d.bed = dataset(g, "bed", n, 0, &h5::Group::read_int32);
    d.initial_position = points(g, "initial_position", n);
    if (g.exists("deposited_step")) {
      d.deposited_step = dataset(g, "deposited_step", n, 0, &h5::Group::read_int64);
      check_range(d.deposited_step, g, "deposited_step", -1, d.steps);
    }
  }
  if (has_growth(d)) {
    d.growth_rate = checked_attribute(file, "growth_rate", finite_number, kFiniteRule);
    d.growth_settle_steps = attribute<std::int64_t>(file, "growth_settle_steps");
  }
  long m = 0;
  {
    const h5::Group g = group(file, "bonds");
    const Eigen::Matrix2Xi pairs = dataset(g, "pairs", -1, 2, &h5::Group::read_pairs);
    m = static_cast<long>(pairs.cols());
    d.bond_i.assign(pairs.row(0).begin(), pairs.row(0).end());
    d.bond_j.assign(pairs.row(1).begin(), pairs.row(1).end());
    check_range(d.bond_i, g, "pairs", 0, n - 1);
    check_range(d.bond_j, g, "pairs", 0, n - 1);
    d.rest_length = dataset(g, "rest_length", m, 0, &h5::Group::read_doubles);
    check_values(d.rest_length, g, "rest_length", finite_coordinate, kBoundedRule.c_str());
    d.break_step = dataset(g, "break_step", m, 0, &h5::Group::read_int64);
    check_range(d.break_step, g, "break_step", -1, d.steps);
    if (has_growth(d)) {
      d.bond_formed_step = dataset(g, "formed_step", m, 0, &h5::Group::read_int64);
      check_range(d.bond_formed_step, g, "formed_step", -1, d.steps);
    }
  }
  if (has_growth(d)) {
    const h5::Group g = group(file, "beds");
    const long beds = check_dataset(g, "deposited_step", -1, 0);
    d.bed_deposited_step = dataset(g, "deposited_step", beds, 0, &h5::Group::read_int64);
    check_range(d.bed_deposited_step, g, "deposited_step", -1, d.steps);
    d.bed_deposited_slip = dataset(g, "deposited_slip", beds, 0, &h5::Group::read_doubles);
    check_range(d.bed, group(file, "particles"), "bed", 0, beds - 1);
  }
  if (file.exists("layers")) read_layers(file, d, m);
  {
    const h5::Group g = group(file, "frames");
    for (const std::string& name : member_names(g)) {
      const long step = parse_step(name, "/frames");
      const h5::Group fg = group(g, name);
      RunFrame f;
      f.step = static_cast<long>(attribute<std::int64_t>(fg, "step"));
      if (f.step != step)
        throw ReadFailure("attribute step of " + fg.path() + " = " + std::to_string(f.step) +
                          ": must equal the group's step");
      f.slip = checked_attribute(fg, "slip", finite_coordinate, kBoundedRule.c_str());
      f.time = checked_attribute(fg, "time", finite_number, kFiniteRule);
      f.broken_bonds = static_cast<long>(attribute<std::int64_t>(fg, "broken_bonds"));
      f.position = deposited_points(fg, "position", d, step);
      f.velocity = deposited_points(fg, "velocity", d, step);
      f.hanging_wall_outline = points(fg, "hanging_wall_outline", -1);
      f.footwall_outline = points(fg, "footwall_outline", -1);
      f.bond_intact = dataset(fg, "bond_intact", m, 0, &h5::Group::read_uint8);
      check_range(f.bond_intact, fg, "bond_intact", 0, 1);
      d.frames.emplace(step, std::move(f));
    }
  }
  {
    const h5::Group g = group(file, "displacement");
    for (const std::string& name : member_names(g)) {
      const auto sep = name.find('_');
      if (sep == std::string::npos)
        throw ReadFailure("/displacement/" + name + " is not named <a>_<b>");
      const long a = parse_step(name.substr(0, sep), "/displacement");
      const long b = parse_step(name.substr(sep + 1), "/displacement");
      if (!(a < b)) throw ReadFailure("/displacement/" + name + " is not named <a>_<b> with a < b");
      d.displacement.emplace(std::make_pair(a, b), deposited_points(g, name, d, a));
    }
  }
  {
    const h5::Group g = group(file, "tip");
    const long k = check_dataset(g, "step", -1, 0);
    d.tip.step = dataset(g, "step", k, 0, &h5::Group::read_int64);
    d.tip.slip = dataset(g, "slip", k, 0, &h5::Group::read_doubles);
    d.tip.x = dataset(g, "x", k, 0, &h5::Group::read_doubles);
    d.tip.y = dataset(g, "y", k, 0, &h5::Group::read_doubles);
  }
  {
    const h5::Group g = group(file, "surface");
    for (const std::string& name : member_names(g)) {
      const long step = parse_step(name, "/surface");
      const Eigen::Matrix2Xd xy = dataset(g, name, -1, 2, &h5::Group::read_points);
      SurfaceSample s;
      s.x.assign(xy.row(0).begin(), xy.row(0).end());
      s.y.assign(xy.row(1).begin(), xy.row(1).end());
      s.forelimb_dip_deg = attribute<double>(g, "forelimb_dip_deg", name);
      d.surface.emplace(step, std::move(s));
    }
  }
  return d;
}

}  // namespace

void write_run_file(const std::filesystem::path& path, const RunData& data) {
  h5::File file = create_file(path);
  write_layout(file, data);
  file.flush();
}

RunData read_run_file(const std::filesystem::path& path, const std::string& field) {
  return read_or_explain(path, field, "not a tridem run file",
                         [](const h5::File& file) { return read_layout(file); });
}

bool is_run_file(const std::filesystem::path& path) {
  try {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return false;
    const h5::File file(path.string(), h5::File::Mode::read);
    return attribute<std::string>(file, "version").rfind("tridem-run ", 0) == 0 &&
           file.exists("particles") && file.exists("frames");
  } catch (const std::exception&) {
    return false;
  }
}

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c) {
  h5::File file = create_file(path);
  write_layout(file, c.data);
  h5::Group g = file.create_group("checkpoint");
  g.set_attr("magic", kCheckpointMagic);
  g.set_attr("config_hash", c.config_hash);
  g.set_attr("step", static_cast<std::int64_t>(c.step));
  g.write("state", std::vector<std::uint8_t>(c.state.begin(), c.state.end()));
  file.flush();
}

Checkpoint read_checkpoint(const std::filesystem::path& path, std::uint64_t expected_config_hash,
                           const std::string& field, dem::Sense expected_sense) {
  Checkpoint c =
      read_or_explain(path, field, "not a usable tridem checkpoint", [](const h5::File& file) {
        Checkpoint c;
        const h5::Group g = group(file, "checkpoint");
        const std::string magic = attribute<std::string>(g, "magic");
        if (magic != kCheckpointMagic)
          throw ReadFailure("magic = \"" + magic + "\", expected \"" + kCheckpointMagic + "\"");
        c.config_hash = attribute<std::uint64_t>(g, "config_hash");
        c.step = static_cast<long>(attribute<std::int64_t>(g, "step"));
        const std::vector<std::uint8_t> bytes = dataset(g, "state", -1, 0, &h5::Group::read_uint8);
        c.state.assign(bytes.begin(), bytes.end());
        c.data = read_layout(file);
        return c;
      });
  if (c.data.sense != expected_sense) {
    const char* other = c.data.sense == dem::Sense::normal ? "normal" : "reverse";
    throw input_error(
        field, path.string(),
        std::string("checkpoint of a ") + other + "-fault run: resume needs --sense " + other);
  }
  if (c.config_hash != expected_config_hash)
    throw input_error(
        field, path.string(),
        "checkpoint was written for another configuration (config hash differs); resume "
        "needs the same command line as the interrupted run");
  return c;
}

void write_assembly_file(const std::filesystem::path& path, const AssemblyFile& a) {
  h5::File file = create_file(path);
  file.set_attr("version", "tridem-assembly 1");
  file.set_attr("key", a.key);
  file.set_attr("units", kRunUnits);
  file.set_attr("seed", static_cast<std::int64_t>(a.seed));
  file.set_attr("width", a.width);
  file.set_attr("thickness", a.thickness);
  file.write("position", a.position);
  file.write("radius", a.radius);
  file.flush();
}

AssemblyFile read_assembly_file(const std::filesystem::path& path, const std::string& field) {
  return read_or_explain(path, field, "not a tridem assembly file", [](const h5::File& file) {
    AssemblyFile a;
    const std::string version = attribute<std::string>(file, "version");
    if (version != "tridem-assembly 1") throw ReadFailure("version = \"" + version + "\"");
    a.key = attribute<std::string>(file, "key");
    a.seed = static_cast<std::uint64_t>(attribute<std::int64_t>(file, "seed"));
    a.width = attribute<double>(file, "width");
    a.thickness = attribute<double>(file, "thickness");
    a.position = points(file, "position", -1);
    a.radius = eigen_vector(file, "radius", a.position.cols());
    return a;
  });
}

std::string xdmf_text(const RunData& d, const std::string& h5_name) {
  const long n = static_cast<long>(d.particles);
  std::ostringstream x;
  auto item = [&](const std::string& path, const char* number_type, int precision, int cols) {
    x << "        <DataItem Dimensions=\"" << n;
    if (cols > 0) x << ' ' << cols;
    x << "\" NumberType=\"" << number_type << "\" Precision=\"" << precision << "\" Format=\"HDF\">"
      << h5_name << ':' << path << "</DataItem>\n";
  };
  auto attribute = [&](const char* name, const char* type, const std::string& path,
                       const char* number_type, int precision, int cols) {
    x << "      <Attribute Name=\"" << name << "\" AttributeType=\"" << type
      << "\" Center=\"Node\">\n";
    item(path, number_type, precision, cols);
    x << "      </Attribute>\n";
  };
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
    << "    <Grid Name=\"frames\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& [step, f] : d.frames) {
    const std::string base = "/frames/" + std::to_string(step);
    x << "    <Grid Name=\"step_" << step << "\" GridType=\"Uniform\">\n";
    x << "      <Time Value=\"" << f.time << "\"/>\n";
    x << "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
      << "\" NodesPerElement=\"1\">\n";
    item("/particles/id", "Int", 4, 0);
    x << "      </Topology>\n";
    x << "      <Geometry GeometryType=\"XY\">\n";
    item(base + "/position", "Float", 8, 2);
    x << "      </Geometry>\n";
    attribute("velocity", "Vector", base + "/velocity", "Float", 8, 2);
    attribute("radius", "Scalar", "/particles/radius", "Float", 8, 0);
    attribute("mass", "Scalar", "/particles/mass", "Float", 8, 0);
    attribute("bed", "Scalar", "/particles/bed", "Int", 4, 0);
    attribute("kind", "Scalar", "/particles/kind", "Char", 1, 0);
    x << "    </Grid>\n";
  }
  x << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  return x.str();
}

}  // namespace tridem::app
