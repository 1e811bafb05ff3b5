#include "io/run_reader.hpp"

#include <algorithm>
#include <charconv>

#include "io/run_checks.hpp"

namespace tridem::app {

namespace {

using namespace run_checks;

// An N x 2 dataset over the discs at `step`: NaN rows (both coordinates) allowed for the growth
// discs deposited after it, every other row finite coordinates.
Eigen::Matrix2Xd deposited_points(const h5::Group& g, const std::string& name, const RunData& d,
                                  long step) {
  if (!has_growth(d)) return points(g, name, static_cast<long>(d.particles));
  Eigen::Matrix2Xd p = dataset(g, name, static_cast<long>(d.particles), 2, &h5::Group::read_points);
  for (Eigen::Index i = 0; i < p.cols(); ++i) {
    const bool absent = !deposited_by(d, static_cast<std::size_t>(i), step) &&
                        std::isnan(p(0, i)) && std::isnan(p(1, i));
    if (!absent) check_values(p.col(i), g, name, finite_coordinate, bounded_rule());
  }
  return p;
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
  const std::vector<double> thickness = column("thickness", positive_number, kPositiveRule);
  const std::vector<double> strain = column("breaking_strain", positive_number, kPositiveRule);
  const std::vector<double> K = column("K", positive_number, kPositiveRule);
  const std::vector<double> base = column("base", finite_coordinate, bounded_rule());
  const std::vector<double> top = column("top", finite_coordinate, bounded_rule());
  for (long k = 0; k < count; ++k)
    d.layers.push_back({thickness[k], strain[k], K[k], base[k], top[k]});
  d.interface_breaking_strain =
      checked_attribute(g, "interface_breaking_strain", finite_number, kFiniteRule);
  const h5::Group particles = group(file, "particles");
  d.layer = dataset(particles, "layer", static_cast<long>(d.particles), 0, &h5::Group::read_int32);
  check_range(d.layer, particles, "layer", 0, count - 1);
  const h5::Group bonds = group(file, "bonds");
  d.bond_breaking_strain = dataset(bonds, "breaking_strain", m, 0, &h5::Group::read_doubles);
  check_values(d.bond_breaking_strain, bonds, "breaking_strain", positive_number, kPositiveRule);
  d.bond_K = dataset(bonds, "K", m, 0, &h5::Group::read_doubles);
  check_values(d.bond_K, bonds, "K", positive_number, kPositiveRule);
}

// The root attributes.
void read_attributes(const h5::Group& file, RunData& d) {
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
  d.tip_x = checked_attribute(file, "tip_x", finite_coordinate, bounded_rule());
  d.tip_y = checked_attribute(file, "tip_y", finite_coordinate, bounded_rule());
  d.basement_top_y = checked_attribute(file, "basement_top_y", finite_coordinate, bounded_rule());
  d.width = checked_attribute(file, "width", finite_coordinate, bounded_rule());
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
  if (file.has_attr("stopped_at_step")) {
    d.stopped_at_step = attribute<std::int64_t>(file, "stopped_at_step");
    if (d.complete || d.stopped_at_step < 0 || d.stopped_at_step > d.steps)
      throw ReadFailure("attribute stopped_at_step of / = " + std::to_string(d.stopped_at_step) +
                        ": must lie in [0, steps] and come with complete = 0");
    d.stop_reason = attribute<std::string>(file, "stop_reason");
  }
}

// /particles, /bonds, /beds and /layers; returns the bond count.
long read_model(const h5::Group& file, RunData& d) {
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
    // Column by column: row(1) of an empty matrix offsets its null data pointer (undefined;
    // clang's UBSan pointer-overflow check reports it).
    d.bond_i.resize(m);
    d.bond_j.resize(m);
    for (long k = 0; k < m; ++k) d.bond_i[k] = pairs(0, k), d.bond_j[k] = pairs(1, k);
    check_range(d.bond_i, g, "pairs", 0, n - 1);
    check_range(d.bond_j, g, "pairs", 0, n - 1);
    d.rest_length = dataset(g, "rest_length", m, 0, &h5::Group::read_doubles);
    check_values(d.rest_length, g, "rest_length", finite_coordinate, bounded_rule());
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
  return m;
}

// /tip and /surface: small, read whole.
void read_observers(const h5::Group& file, RunData& d) {
  {
    const h5::Group g = group(file, "tip");
    const long k = check_dataset(g, "step", -1, 0);
    d.tip.step = dataset(g, "step", k, 0, &h5::Group::read_int64);
    d.tip.slip = dataset(g, "slip", k, 0, &h5::Group::read_doubles);
    d.tip.x = dataset(g, "x", k, 0, &h5::Group::read_doubles);
    d.tip.y = dataset(g, "y", k, 0, &h5::Group::read_doubles);
  }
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

// A frame's attributes, and the shapes of its datasets (metadata only).
RunFrameInfo frame_info(const h5::Group& fg, long step, long n, long m) {
  RunFrameInfo f;
  f.step = static_cast<long>(attribute<std::int64_t>(fg, "step"));
  if (f.step != step)
    throw ReadFailure("attribute step of " + fg.path() + " = " + std::to_string(f.step) +
                      ": must equal the group's step");
  f.slip = checked_attribute(fg, "slip", finite_coordinate, bounded_rule());
  f.time = checked_attribute(fg, "time", finite_number, kFiniteRule);
  f.broken_bonds = static_cast<long>(attribute<std::int64_t>(fg, "broken_bonds"));
  check_dataset(fg, "position", n, 2);
  check_dataset(fg, "velocity", n, 2);
  check_dataset(fg, "hanging_wall_outline", -1, 2);
  check_dataset(fg, "footwall_outline", -1, 2);
  check_dataset(fg, "bond_intact", m, 0);
  return f;
}

}  // namespace

template <class Read>
auto RunReader::explained(Read read) const {
  return run_checks::explained(path_, field_, what_, read);
}

RunReader::RunReader(const std::filesystem::path& path, const std::string& field)
    : RunReader(open_file_for_reading(path, field), path, field, "not a tridem run file") {}

RunReader::RunReader(h5::File file, std::filesystem::path path, std::string field, std::string what)
    : file_(std::move(file)),
      path_(std::move(path)),
      field_(std::move(field)),
      what_(std::move(what)) {
  explained([&] {
    read_attributes(file_, header_);
    const long m = read_model(file_, header_);
    const long n = static_cast<long>(header_.particles);
    const h5::Group frames = group(file_, "frames");
    for (const std::string& name : member_names(frames)) {
      const long step = parse_step(name, "/frames");
      if (frames_.count(step) != 0) continue;  // "1000" and "01000": the first, as ever
      frames_.emplace(step, frame_info(group(frames, name), step, n, m));
      frame_groups_.emplace(step, name);
    }
    const h5::Group displacement = group(file_, "displacement");
    for (const std::string& name : member_names(displacement)) {
      const auto sep = name.find('_');
      if (sep == std::string::npos)
        throw ReadFailure("/displacement/" + name + " is not named <a>_<b>");
      const long a = parse_step(name.substr(0, sep), "/displacement");
      const long b = parse_step(name.substr(sep + 1), "/displacement");
      if (!(a < b)) throw ReadFailure("/displacement/" + name + " is not named <a>_<b> with a < b");
      check_dataset(displacement, name, n, 2);
      if (window_names_.emplace(Window{a, b}, name).second) windows_.push_back({a, b});
    }
    std::sort(windows_.begin(), windows_.end());
    read_observers(file_, header_);
    return 0;
  });
}

std::vector<long> RunReader::frame_steps() const {
  std::vector<long> steps;
  for (const auto& [step, f] : frames_) steps.push_back(step);
  return steps;
}

std::string RunReader::frame_list() const {
  std::string list;
  for (const auto& [step, f] : frames_) list += (list.empty() ? "" : ", ") + std::to_string(step);
  return list;
}

bool RunReader::has_window(Window w) const {
  return window_names_.count(w) > 0;
}

long RunReader::resolve_frame(const std::string& frame, const std::string& flag) const {
  if (frames_.empty()) throw input_error(flag, frame, "the run file holds no frames");
  if (frame == "last") return frames_.rbegin()->first;
  long step = -1;
  const auto [end, ec] = std::from_chars(frame.data(), frame.data() + frame.size(), step);
  if (ec != std::errc{} || end != frame.data() + frame.size() || !has_frame(step))
    throw input_error(flag, frame, "must be a stored frame step or last; stored: " + frame_list());
  return step;
}

RunFrame RunReader::frame(long step, FrameParts parts) const {
  const auto info = frames_.find(step);
  if (info == frames_.end())
    throw input_error(
        "--frame", step,
        "not a stored frame of " + path_.string() + " (frames: " + frame_list() + ")");
  return explained([&] {
    const h5::Group fg = file_.open_group("frames/" + frame_groups_.at(step));
    RunFrame f;
    static_cast<RunFrameInfo&>(f) = info->second;
    if (parts.position) f.position = deposited_points(fg, "position", header_, step);
    if (parts.velocity) f.velocity = deposited_points(fg, "velocity", header_, step);
    if (parts.outlines) {
      f.hanging_wall_outline = points(fg, "hanging_wall_outline", -1);
      f.footwall_outline = points(fg, "footwall_outline", -1);
    }
    if (parts.bond_intact) {
      const long m = static_cast<long>(header_.break_step.size());
      f.bond_intact = dataset(fg, "bond_intact", m, 0, &h5::Group::read_uint8);
      check_range(f.bond_intact, fg, "bond_intact", 0, 1);
    }
    return f;
  });
}

Eigen::Matrix2Xd RunReader::window(Window w) const {
  const auto name = window_names_.find(w);
  if (name == window_names_.end())
    throw input_error("--window", std::to_string(w.first) + "_" + std::to_string(w.second),
                      "not a stored displacement window of " + path_.string());
  return explained([&] {
    return deposited_points(group(file_, "displacement"), name->second, header_, w.first);
  });
}

RunData RunReader::load(const std::vector<long>& steps, FrameParts parts,
                        const std::vector<Window>& windows) const {
  RunData d = header_;
  for (long step : steps)
    if (d.frames.count(step) == 0) d.frames.emplace(step, frame(step, parts));
  for (const Window& w : windows)
    if (d.displacement.count(w) == 0) d.displacement.emplace(w, window(w));
  return d;
}

RunData RunReader::load_all() const {
  return load(frame_steps(), kAllFrameParts, windows_);
}

}  // namespace tridem::app
