// Laboratory tests of the bonded cover (dem/lab.hpp, docs/lab.md): sample, grips, confinement,
// loading until the peak has passed.
#include "dem/lab.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "dem/resolution.hpp"
#include "dem/simulation.hpp"

namespace tridem::dem {

namespace {

// Centres within one large diameter of the sample's lowest / highest centre belong to a grip.
double grip_height(const Params& p) {
  return 2.0 * p.max_radius();
}

// Horizontal confining forces: bands of height about two large diameters over the free discs'
// height; in each, the free disc reaching furthest left gets s3 h to the right, the one reaching
// furthest right s3 h to the left, so each side carries s3 x the free height in total.
Eigen::Matrix2Xd confining_forces(const Simulation& sim, double s3) {
  const Eigen::Matrix2Xd x = sim.positions();
  const Eigen::VectorXd r = sim.radii();
  const std::vector<Kind> kind = sim.kinds();
  const int n = sim.particle_count();
  Eigen::Matrix2Xd f = Eigen::Matrix2Xd::Zero(2, n);
  double y0 = std::numeric_limits<double>::infinity(), y1 = -y0;
  for (int i = 0; i < n; ++i)
    if (kind[i] == Kind::free) {
      y0 = std::min(y0, x(1, i));
      y1 = std::max(y1, x(1, i));
    }
  if (!(y1 > y0)) return f;
  const int bands = std::max(1, static_cast<int>(std::ceil((y1 - y0) / grip_height(sim.params()))));
  const double h = (y1 - y0) / bands;
  std::vector<int> left(bands, -1), right(bands, -1);
  for (int i = 0; i < n; ++i) {
    if (kind[i] != Kind::free) continue;
    const int b = std::min(bands - 1, static_cast<int>((x(1, i) - y0) / h));
    if (left[b] < 0 || x(0, i) - r[i] < x(0, left[b]) - r[left[b]]) left[b] = i;
    if (right[b] < 0 || x(0, i) + r[i] > x(0, right[b]) + r[right[b]]) right[b] = i;
  }
  for (int b = 0; b < bands; ++b) {
    if (left[b] < 0) continue;
    f(0, left[b]) += s3 * h;
    f(0, right[b]) -= s3 * h;
  }
  return f;
}

LabResult run_test(const LabSample& sample, LabTest test, double s3, const LabLoading& load) {
  if (!(s3 >= 0) || !std::isfinite(s3))
    throw std::invalid_argument("confining = " + std::to_string(s3) +
                                ": must be a finite number >= 0");
  if (!(load.velocity > 0) || !std::isfinite(load.velocity))
    throw std::invalid_argument("velocity = " + std::to_string(load.velocity) + ": must be > 0");
  Params p = sample.params;
  p.gravity = 0;
  p.sense = test == LabTest::tension ? Sense::reverse : Sense::normal;
  p.slip_per_step = load.velocity * p.dt;  // dt already / k: the velocity is held
  p.frame_steps.clear();
  p.displacement_windows.clear();
  p.threads = load.threads;
  SetupOptions opt;
  opt.walls = false;
  opt.weld = false;
  opt.grip_height = grip_height(p);
  Simulation sim(p, sample.assembly, opt);

  LabResult out;
  out.test = test;
  out.confining = s3;
  out.velocity = load.velocity;
  out.particles = sim.particle_count();
  out.bonds = static_cast<long>(sim.bond_count());
  // The gauge: the grips are rigid, so the sample strains between the innermost grip centres,
  // where the bonds to the free discs are anchored: L0 = lowest top-grip centre - highest
  // bottom-grip centre (about H - 2 (grip_height + r), 86 % of H at k = 1, 93 % at k = 2).
  {
    const std::vector<Kind> kinds = sim.kinds();
    const Eigen::Matrix2Xd x = sim.positions();
    double top = std::numeric_limits<double>::infinity(), bottom = -top;
    long free_discs = 0;
    for (int i = 0; i < sim.particle_count(); ++i) {
      if (kinds[i] == Kind::welded_hanging_wall) top = std::min(top, x(1, i));
      if (kinds[i] == Kind::welded_footwall) bottom = std::max(bottom, x(1, i));
      out.grip_particles += kinds[i] != Kind::free;
      free_discs += kinds[i] == Kind::free;
    }
    out.gauge_length = top - bottom;
    out.bonds_per_free_disc = free_discs > 0 ? 2.0 * out.bonds / free_discs : 0.0;
  }
  if (!(out.gauge_length > 0))
    throw std::invalid_argument("height = " + std::to_string(sample.height) +
                                ": the sample leaves no gauge between its grips");
  const double eps_b = p.breaking_strain;
  const double max_strain =
      load.max_strain > 0 ? load.max_strain : (test == LabTest::tension ? 4.0 : 8.0) * eps_b;
  const double window = load.peak_window > 0 ? load.peak_window : 2.0 * eps_b;
  const double d_strain = load.strain_step > 0 ? load.strain_step : eps_b / 50.0;
  const long every = std::max(1L, std::lround(d_strain * out.gauge_length / p.slip_per_step));
  const double sign = test == LabTest::tension ? -1.0 : 1.0;

  auto record = [&] {
    const Eigen::Vector2d F = sim.block_reaction(Kind::welded_hanging_wall);
    out.curve.strain.push_back(std::abs(sim.slip()) / out.gauge_length);
    out.curve.stress.push_back(sign * F.y() / sample.width);
    out.curve.broken.push_back(static_cast<long>(sim.broken_bond_count()));
  };
  if (s3 > 0) sim.set_external_forces(confining_forces(sim, s3));
  record();
  std::size_t peak = 0;
  while (true) {
    if (s3 > 0) sim.set_external_forces(confining_forces(sim, s3));
    sim.advance(every);
    record();
    const std::size_t last = out.curve.stress.size() - 1;
    if (out.curve.stress[last] > out.curve.stress[peak]) peak = last;
    const bool fallen = out.curve.stress[last] < load.stop_fraction * out.curve.stress[peak] &&
                        out.curve.stress[peak] > 0;
    const bool passed = out.curve.strain[last] - out.curve.strain[peak] >= window;
    if (fallen || passed || out.curve.strain[last] >= max_strain) break;
  }
  out.steps = sim.step();
  out.peak_stress = out.curve.stress[peak];
  out.strain_at_peak = out.curve.strain[peak];
  out.broken_at_peak = out.curve.broken[peak];
  out.elastic = elastic_slope(out.curve);
  return out;
}

}  // namespace

Params lab_standard(const Params& model, double width, double height) {
  if (!(width > 0) || !std::isfinite(width))
    throw std::invalid_argument("width = " + std::to_string(width) + ": must be > 0");
  if (!(height > 0) || !std::isfinite(height))
    throw std::invalid_argument("height = " + std::to_string(height) + ": must be > 0");
  Params q = model;
  q.resolution = 1.0;
  q.cover_thickness = height;
  q.particles =
      std::max(1, static_cast<int>(std::lround(width * height * q.packing_fraction_estimate /
                                               q.mean_disc_area())));
  q.gravity = 0;
  q.frame_steps.clear();
  q.displacement_windows.clear();
  return q;
}

LabSample make_lab_sample(const Params& model, double k, double width, double height) {
  LabSample s;
  s.params = refined(lab_standard(model, width, height), k);
  s.assembly = build_assembly(s.params);
  const Eigen::Matrix2Xd& x = s.assembly.position;
  const Eigen::VectorXd& r = s.assembly.radius;
  s.width = s.assembly.width;
  s.height = (x.row(1).transpose() + r).maxCoeff() - (x.row(1).transpose() - r).minCoeff();
  s.packing_fraction = 3.14159265358979323846 * r.squaredNorm() / (s.width * s.height);
  return s;
}

double quasi_static_velocity(const Params& p, double height, double packing_fraction,
                             double drag_fraction) {
  const double per_area = packing_fraction / p.mean_disc_area();
  const double v = 2.0 * drag_fraction * p.spring_constant * p.breaking_strain /
                   (p.viscosity * per_area * height);
  const double run_velocity = p.slip_per_step / p.dt;
  return p.viscosity > 0 ? std::min(v, run_velocity) : run_velocity;
}

LabResult tension_test(const LabSample& s, const LabLoading& load) {
  return run_test(s, LabTest::tension, 0.0, load);
}

LabResult compression_test(const LabSample& s, double confining, const LabLoading& load) {
  return run_test(s, LabTest::compression, confining, load);
}

}  // namespace tridem::dem
