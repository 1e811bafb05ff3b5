#include "io/lammps_dumps.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "config/simulate_config.hpp"
#include "dem/measures.hpp"
#include "io/lammps_model.hpp"
#include "io/run_reader.hpp"

namespace tridem::app {

namespace fs = std::filesystem;

namespace {

// One dump file read line by line; every error names the file and the line.
class DumpReader {
 public:
  explicit DumpReader(fs::path path) : path_(std::move(path)), in_(path_) {
    if (!in_)
      throw input_error(path_.string(), "(missing)",
                        "no such dump: did the LAMMPS run reach this step?");
  }
  [[nodiscard]] InputError error(const std::string& cell, const std::string& rule) const {
    return input_error(path_.string() + ":" + std::to_string(line_), "\"" + cell + "\"", rule);
  }
  std::string next() {
    std::string text;
    if (!std::getline(in_, text)) throw error("", "the file ends early (truncated dump)");
    ++line_;
    while (!text.empty() && (text.back() == '\r' || text.back() == ' '))
      text.pop_back();  // dump local pads lines
    return text;
  }
  void expect(const std::string& header) {
    const std::string text = next();
    if (text.rfind(header, 0) != 0) throw error(text, "expected \"" + header + "\"");
  }
  void expect_exactly(const std::string& header) {
    const std::string text = next();
    if (text != header)
      throw error(text, "expected \"" + header + "\" (the columns in.tridem dumps)");
  }
  long integer(const std::string& cell, long lo, long hi, const std::string& what) const {
    std::size_t used = 0;
    long v = 0;
    try {
      v = std::stol(cell, &used);
    } catch (const std::exception&) {
      throw error(cell, what + " must be an integer");
    }
    if (used != cell.size()) throw error(cell, what + " must be an integer");
    if (v < lo || v > hi)
      throw error(cell,
                  what + " must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }
  double number(const std::string& cell, const std::string& what) const {
    std::size_t used = 0;
    double v = NAN;
    try {
      v = std::stod(cell, &used);
    } catch (const std::exception&) {
      throw error(cell, what + " must be a number");
    }
    if (used != cell.size() || !std::isfinite(v))
      throw error(cell, what + " must be a finite number");
    return v;
  }
  // The cells of the next line; exactly `n` of them.
  std::vector<std::string> cells(std::size_t n) {
    const std::string text = next();
    std::istringstream s(text);
    std::vector<std::string> out;
    for (std::string c; s >> c;) out.push_back(c);
    if (out.size() != n) throw error(text, "expected " + std::to_string(n) + " columns");
    return out;
  }
  // ITEM: TIMESTEP, the step, ITEM: NUMBER OF <what>, the count, ITEM: BOX BOUNDS and its 3 lines.
  long header(long step, const std::string& what, long max_count) {
    expect("ITEM: TIMESTEP");
    const std::string s = next();
    if (integer(s, 0, std::numeric_limits<long>::max(), "the timestep") != step)
      throw error(s, "the timestep must be " + std::to_string(step) + " (the file's name)");
    expect("ITEM: NUMBER OF " + what);
    const long count = integer(next(), 0, max_count, "the number of " + what);
    expect("ITEM: BOX BOUNDS");
    for (int k = 0; k < 3; ++k) next();
    return count;
  }
  void end() {
    std::string text;
    while (std::getline(in_, text)) {
      ++line_;
      if (text.find_first_not_of(" \t\r") != std::string::npos)
        throw error(text, "more lines than the header counts");
    }
  }

 private:
  fs::path path_;
  std::ifstream in_;
  long line_ = 0;
};

struct DiscDump {
  Eigen::Matrix2Xd position, velocity;
};

DiscDump read_disc_dump(const fs::path& path, long step, long particles) {
  DumpReader r(path);
  const std::string count = std::to_string(r.header(step, "ATOMS", particles));
  if (std::stol(count) != particles)
    throw r.error(count, "the dump must hold every disc (" + std::to_string(particles) + ")");
  r.expect_exactly("ITEM: ATOMS id x y vx vy");
  DiscDump d{Eigen::Matrix2Xd::Constant(2, particles, NAN), Eigen::Matrix2Xd::Zero(2, particles)};
  for (long k = 0; k < particles; ++k) {
    const std::vector<std::string> c = r.cells(5);
    const long id = r.integer(c[0], 1, particles, "the atom id") - 1;
    if (!std::isnan(d.position(0, id))) throw r.error(c[0], "the atom id appears twice");
    d.position.col(id) << r.number(c[1], "x"), r.number(c[2], "y");
    d.velocity.col(id) << r.number(c[3], "vx"), r.number(c[4], "vy");
  }
  r.end();
  return d;
}

// Which of the model's bonds the dump lists (intact: fix bond/break deletes a broken bond).
std::vector<std::uint8_t> read_bond_dump(
    const fs::path& path, long step, const RunData& model,
    const std::map<std::pair<long, long>, std::size_t>& bond_of) {
  DumpReader r(path);
  const long n = r.header(step, "ENTRIES", static_cast<long>(model.bond_i.size()));
  r.expect_exactly("ITEM: ENTRIES c_bond_list[1] c_bond_list[2] c_bond_list[3]");
  std::vector<std::uint8_t> intact(model.bond_i.size(), 0);
  for (long k = 0; k < n; ++k) {
    const std::vector<std::string> c = r.cells(3);
    long a = r.integer(c[0], 1, model.particles, "the first atom id") - 1;
    long b = r.integer(c[1], 1, model.particles, "the second atom id") - 1;
    r.integer(c[2], 1, std::numeric_limits<int>::max(), "the bond type");
    if (a > b) std::swap(a, b);
    const auto it = bond_of.find({a, b});
    if (it == bond_of.end()) throw r.error(c[0] + " " + c[1], "not a bond of the exported model");
    if (intact[it->second] != 0) throw r.error(c[0] + " " + c[1], "the bond appears twice");
    intact[it->second] = 1;
  }
  r.end();
  return intact;
}

// dem::Simulation::hanging_wall_outline at slip `s` from its step-0 polygon (bottom left, bottom
// on the fault, tip, top left): the top corners move up-dip by s, the bottom left corner along
// the bottom, the bottom corner on the fault line stays.
Eigen::Matrix2Xd moved_hanging_wall(Eigen::Matrix2Xd outline, const Eigen::Vector2d& by) {
  if (outline.cols() != 4) return outline;
  outline(0, 0) += by.x();
  outline.col(2) += by;
  outline.col(3) += by;
  return outline;
}

}  // namespace

RunData import_lammps_run(const fs::path& dir) {
  // The model's header and its step-0 frame (positions, basement outlines): the importer's start.
  const RunReader model(dir / kLammpsModel, "DIR");
  RunData run = model.header();
  const SimulateOptions o = resolve_simulate_config(run.config, (dir / kLammpsModel).string());
  const dem::Params& p = o.input.params;
  if (!model.has_frame(0))
    throw input_error("DIR", (dir / kLammpsModel).string(),
                      "no step-0 frame: not written by tridem export lammps");
  const RunFrame start = model.frame(0, FrameParts{true, false, false, true});
  run.surface.clear();
  std::map<std::pair<long, long>, std::size_t> bond_of;
  for (std::size_t b = 0; b < run.bond_i.size(); ++b) bond_of[{run.bond_i[b], run.bond_j[b]}] = b;

  const std::vector<long> steps = lammps_dump_steps(p);
  std::map<long, Eigen::Matrix2Xd> positions{{0, start.position}};
  const double c = std::cos(dem::radians_from_degrees(run.fault_dip_deg));
  const Eigen::Vector2d up_dip(c, std::sin(dem::radians_from_degrees(run.fault_dip_deg)));
  run.break_step.assign(run.bond_i.size(), -1);
  for (long step : steps) {
    DiscDump d = read_disc_dump(lammps_disc_dump(dir, step), step, run.particles);
    const std::vector<std::uint8_t> intact =
        read_bond_dump(lammps_bond_dump(dir, step), step, run, bond_of);
    for (std::size_t b = 0; b < intact.size(); ++b)
      if (intact[b] == 0 && run.break_step[b] < 0) run.break_step[b] = step;  // broken by this dump
    positions[step] = d.position;
    if (std::find(p.frame_steps.begin(), p.frame_steps.end(), step) == p.frame_steps.end())
      continue;
    RunFrame f;
    f.step = step;
    f.slip = static_cast<double>(step) * p.slip_per_step;
    f.time = static_cast<double>(step) * p.dt;
    f.position = std::move(d.position);
    f.velocity = std::move(d.velocity);
    f.hanging_wall_outline = moved_hanging_wall(start.hanging_wall_outline, f.slip * up_dip);
    f.footwall_outline = start.footwall_outline;
    f.bond_intact = intact;
    f.broken_bonds = std::count(intact.begin(), intact.end(), 0);
    // The surface as `tridem simulate` records it (dem::surface_profile of a Simulation): every
    // bin, less those within one disc diameter of a side wall (the left one moved by the slip).
    const dem::SurfaceProfile full = dem::surface_profile(f.position, run.radius, run.width);
    SurfaceSample s;
    for (std::size_t k = 0; k < full.x.size(); ++k)
      if (full.x[k] >= f.slip * c + 2 * run.radius.maxCoeff() &&
          full.x[k] <= run.width - 2 * run.radius.maxCoeff()) {
        s.x.push_back(full.x[k]);
        s.y.push_back(full.y[k]);
      }
    s.forelimb_dip_deg = dem::forelimb_dip_deg(dem::SurfaceProfile{s.x, s.y});
    run.surface[step] = std::move(s);
    run.frames[step] = std::move(f);
  }
  for (const auto& [a, b] : p.displacement_windows)
    run.displacement[{a, b}] = positions.at(b) - positions.at(a);
  run.complete = true;
  return run;
}

}  // namespace tridem::app
