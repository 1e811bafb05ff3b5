#include "io/run_recorder.hpp"

#include <cmath>
#include <sstream>

#include "common/atomic_file.hpp"
#include "dem/observers.hpp"
#include "io/hdf5.hpp"

namespace tridem::app {

namespace {

Eigen::Matrix2Xd points(const std::vector<Eigen::Vector2d>& outline) {
  Eigen::Matrix2Xd m(2, static_cast<Eigen::Index>(outline.size()));
  for (std::size_t k = 0; k < outline.size(); ++k) m.col(static_cast<Eigen::Index>(k)) = outline[k];
  return m;
}

// The growth datasets, and every frame over all discs and bonds now (docs/run-file.md "Growth
// strata"): NaN positions and velocities for the discs deposited after the frame (displacement
// windows: after the window's end), bond_intact 0 for the bonds formed after it.
void fill_growth(RunData& d, const dem::Simulation& sim) {
  const std::vector<long> deposited = sim.deposited_steps(), formed = sim.bond_formed_steps();
  d.growth_rate = sim.params().growth_rate;
  d.growth_settle_steps = sim.params().growth_settle_steps;
  d.deposited_step.assign(deposited.begin(), deposited.end());
  d.bond_formed_step.assign(formed.begin(), formed.end());
  d.bed_deposited_step.assign(static_cast<std::size_t>(sim.params().beds), -1);
  d.bed_deposited_slip.assign(static_cast<std::size_t>(sim.params().beds), NAN);
  for (const dem::GrowthBed& b : sim.growth_beds()) {
    d.bed_deposited_step.push_back(b.step);
    d.bed_deposited_slip.push_back(b.slip);
  }
  const Eigen::Index n = sim.particle_count();
  const auto pad = [n](Eigen::Matrix2Xd& m) {
    const Eigen::Index had = m.cols();
    m.conservativeResize(2, n);
    m.rightCols(n - had).setConstant(NAN);
  };
  for (auto& [step, f] : d.frames) {
    pad(f.position);
    pad(f.velocity);
    f.bond_intact.resize(formed.size(), 0);
  }
  for (auto& [window, displacement] : d.displacement) pad(displacement);
}

}  // namespace

// Everything the file holds that is not an observer: root attributes, particles, bonds.
void fill_static(RunData& d, const dem::Simulation& sim, const RunLabel& label) {
  const dem::Params& p = sim.params();
  const dem::Geometry& g = sim.geometry();
  d.version = kRunFileVersion;
  d.config = label.config;
  d.units = kRunUnits;
  d.seed = p.seed;
  d.fault_dip_deg = label.fault_dip_deg;
  d.breaking_strain = p.breaking_strain;
  d.slip_per_step = p.slip_per_step;
  d.sense = p.sense;
  d.tip_x = g.tip_x;
  d.tip_y = g.tip_y;
  d.basement_top_y = g.basement_top_y;
  d.width = g.width;
  d.particles = sim.particle_count();
  d.steps = p.steps;
  d.mean_bonds_per_particle = sim.mean_bonds_per_particle();
  d.gravity_number = sim.gravity_number();
  d.radius = sim.radii();
  d.mass = sim.masses();
  d.initial_position = sim.initial_positions();
  d.kind.clear();
  for (dem::Kind k : sim.kinds()) d.kind.push_back(static_cast<std::int8_t>(k));
  d.bed.clear();
  for (int b : sim.beds()) d.bed.push_back(b);
  const dem::Bonds bonds = sim.bonds();
  d.bond_i.assign(bonds.i.begin(), bonds.i.end());
  d.bond_j.assign(bonds.j.begin(), bonds.j.end());
  d.rest_length = bonds.rest_length;
  d.break_step.assign(bonds.break_step.begin(), bonds.break_step.end());
  if (dem::grows(p)) fill_growth(d, sim);
  d.layers.clear();
  if (p.layers.empty()) return;
  double base = 0;
  for (std::size_t k = 0; k < p.layers.size(); ++k) {
    const dem::Layer& l = p.layers[k];
    const double top = k + 1 == p.layers.size() ? sim.cover_top() : base + l.thickness;
    d.layers.push_back({l.thickness, l.breaking_strain, l.spring_constant, base, top});
    base += l.thickness;
  }
  d.interface_breaking_strain = p.interface_breaking_strain;
  const std::vector<int> layer = sim.layers();
  d.layer.assign(layer.begin(), layer.end());
  d.bond_breaking_strain = bonds.breaking_strain;
  d.bond_K = bonds.spring_constant;
}

void write_stopped_run_file(const std::filesystem::path& path, RunData& data,
                            const dem::Simulation& sim, const RunLabel& label,
                            const dem::NonFiniteState& stop) {
  fill_static(data, sim, label);
  data.complete = false;
  data.stopped_at_step = stop.step;
  data.stop_reason = stop.what();
  write_run_file(path, data);
}

void RunRecorder::on_frame(const dem::Simulation& sim) {
  RunFrame f;
  f.step = sim.step();
  f.slip = sim.slip();
  f.time = sim.time();
  f.position = sim.positions();
  f.velocity = sim.velocities();
  f.hanging_wall_outline = points(sim.hanging_wall_outline());
  f.footwall_outline = points(sim.footwall_outline());
  const dem::Bonds bonds = sim.bonds();
  f.bond_intact.resize(bonds.break_step.size());
  for (std::size_t k = 0; k < bonds.break_step.size(); ++k)
    f.bond_intact[k] = bonds.break_step[k] < 0 ? 1 : 0;
  f.broken_bonds = static_cast<long>(sim.broken_bond_count());
  data_.frames[f.step] = std::move(f);

  // The surface profile and forelimb dip at every frame step (paper figs 4-7).
  const dem::SurfaceProfile profile = dem::surface_profile(sim);
  SurfaceSample s{profile.x, profile.y, dem::forelimb_dip_deg(profile)};
  data_.surface[sim.step()] = std::move(s);
}

void RunRecorder::on_tip(const dem::TipSample& t) {
  data_.tip.step.push_back(t.step);
  data_.tip.slip.push_back(t.slip);
  data_.tip.x.push_back(t.x);
  data_.tip.y.push_back(t.y);
}

void RunRecorder::on_checkpoint(const dem::Simulation& sim) {
  write_checkpoint(sim);
  if (stop_after_ > 0 && sim.step() >= stop_after_) throw StopRequested{};
}

void RunRecorder::write_checkpoint(const dem::Simulation& sim) {
  Checkpoint c;
  c.data = data_;
  fill_static(c.data, sim, label_);  // a checkpoint is a readable partial run file
  c.data.complete = false;
  c.config_hash = config_hash_;
  c.step = sim.step();
  std::ostringstream state;
  sim.save_checkpoint(state);
  c.state = std::move(state).str();
  // A checkpoint that cannot be written leaves the previous one in place (only the temporary
  // is lost), and the run stops: WriteFailed, exit status 2.
  AtomicOutput(checkpoint_path_, "--checkpoint").write([&](const std::filesystem::path& temp) {
    app::write_checkpoint(temp, c);
  });
}

}  // namespace tridem::app
