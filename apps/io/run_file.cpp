#include "io/run_file.hpp"

#include <sstream>

#include "common/errors.hpp"
#include "io/hdf5.hpp"
#include "io/run_checks.hpp"
#include "io/run_reader.hpp"

namespace tridem::app {

namespace {

using namespace run_checks;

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
  if (d.stopped_at_step >= 0) {  // a run stopped by a blow-up
    file.set_attr("stopped_at_step", d.stopped_at_step);
    file.set_attr("stop_reason", d.stop_reason);
  }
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

}  // namespace

void write_run_file(const std::filesystem::path& path, const RunData& data) {
  h5::File file = create_file(path);
  write_layout(file, data);
  file.close();
}

std::string incomplete_note(const RunData& run, const std::string& file) {
  if (run.complete) return {};
  if (run.stopped_at_step < 0)
    return file + " is incomplete (complete = 0): its frames are those of the steps it reached";
  return file + " is incomplete: it stopped at step " + std::to_string(run.stopped_at_step) + " (" +
         run.stop_reason + "); its frames are those before that step";
}

RunData read_run_file(const std::filesystem::path& path, const std::string& field) {
  return RunReader(path, field).load_all();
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
  {
    h5::Group g = file.create_group("checkpoint");
    g.set_attr("magic", kCheckpointMagic);
    g.set_attr("config_hash", c.config_hash);
    g.set_attr("step", static_cast<std::int64_t>(c.step));
    g.write("state", std::vector<std::uint8_t>(c.state.begin(), c.state.end()));
  }
  file.close();
}

Checkpoint read_checkpoint(const std::filesystem::path& path, std::uint64_t expected_config_hash,
                           const std::string& field, dem::Sense expected_sense) {
  const std::string what = "not a usable tridem checkpoint";
  h5::File file = open_file_for_reading(path, field);
  // The /checkpoint group first: a foreign file is refused for lacking it.
  Checkpoint c = explained(path, field, what, [&] {
    Checkpoint read;
    const h5::Group g = group(file, "checkpoint");
    const std::string magic = attribute<std::string>(g, "magic");
    if (magic != kCheckpointMagic)
      throw ReadFailure("magic = \"" + magic + "\", expected \"" + kCheckpointMagic + "\"");
    read.config_hash = attribute<std::uint64_t>(g, "config_hash");
    read.step = static_cast<long>(attribute<std::int64_t>(g, "step"));
    const std::vector<std::uint8_t> bytes = dataset(g, "state", -1, 0, &h5::Group::read_uint8);
    read.state.assign(bytes.begin(), bytes.end());
    return read;
  });
  // A resumed run continues from everything the checkpoint gathered: every frame and window.
  c.data = RunReader(std::move(file), path, field, what).load_all();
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
  file.close();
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
