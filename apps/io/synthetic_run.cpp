#include "io/synthetic_run.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "dem/simulation.hpp"
#include "trishear/angles.hpp"
#include "trishear/kinematics.hpp"

namespace tridem::app {

namespace {

constexpr double kSlipPerStep = 2.5e-5;  // the paper run's (26.4 of slip in 1,056,000 steps)

dem::Assembly every_nth(const dem::Assembly& a, int stride) {
  if (stride == 1) return a;
  dem::Assembly out = a;
  const Eigen::Index n = (a.position.cols() + stride - 1) / stride;
  out.position.resize(2, n);
  out.radius.resize(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    out.position.col(k) = a.position.col(k * stride);
    out.radius[k] = a.radius[k * stride];
  }
  return out;
}

void check(const SyntheticRunOptions& o) {
  auto refuse = [](const std::string& field, double v, const std::string& rule) {
    throw std::invalid_argument(field + " = " + std::to_string(v) + ": " + rule);
  };
  double previous = 0;
  for (double f : o.fractions) {
    if (!(f > previous && f <= 1)) refuse("fractions", f, "must ascend within (0, 1]");
    previous = f;
  }
  if (o.fractions.empty()) refuse("fractions", 0, "at least one frame");
  if (!(o.noise >= 0) || !std::isfinite(o.noise)) refuse("noise", o.noise, "must be >= 0");
  if (!(o.fold_noise >= 0) || !std::isfinite(o.fold_noise))
    refuse("fold_noise", o.fold_noise, "must be >= 0");
  if (!(o.carried >= 0 && o.carried <= 1)) refuse("carried", o.carried, "must lie in [0, 1]");
  if (!(o.carry_band > 0)) refuse("carry_band", o.carry_band, "must be > 0");
  if (o.stride < 1) refuse("stride", o.stride, "must be >= 1");
  if (!(o.final_slip > 0)) refuse("final_slip", o.final_slip, "must be > 0");
}

}  // namespace

SyntheticRun synthetic_run(const dem::Params& params, const dem::Assembly& assembly,
                           const SyntheticRunOptions& o) {
  check(o);
  const dem::Assembly discs = every_nth(assembly, o.stride);
  dem::SetupOptions setup;
  setup.bond = false;  // only the beds, the welding and the geometry are wanted
  const dem::Simulation sim(params, discs, setup);
  const dem::Geometry& geo = sim.geometry();
  const std::vector<dem::Kind> kinds = sim.kinds();
  const std::vector<int> beds = sim.beds();
  SyntheticRun out;
  RunData& run = out.run;
  run.seed = o.seed;
  run.fault_dip_deg = trishear::degrees_from_radians(params.fault_dip);
  run.slip_per_step = kSlipPerStep;
  run.tip_x = geo.tip_x;
  run.tip_y = geo.tip_y;
  run.basement_top_y = geo.basement_top_y;
  run.width = geo.width;
  run.particles = discs.position.cols();
  run.complete = true;
  run.radius = discs.radius;
  run.initial_position = sim.initial_positions();
  const Eigen::Index n = run.initial_position.cols();
  for (Eigen::Index k = 0; k < n; ++k) {
    run.kind.push_back(static_cast<std::int8_t>(kinds[static_cast<std::size_t>(k)]));
    run.bed.push_back(beds[static_cast<std::size_t>(k)]);
  }

  trishear::Params<double> truth;
  truth.fault_angle = params.fault_dip;
  truth.apex_angle = trishear::radians_from_degrees(o.apex_deg);
  truth.ps = o.ps;
  truth.s = 1.0;
  truth.tip_x = geo.tip_x;
  truth.tip_y = geo.tip_y;
  const trishear::Integration integration{o.increments};

  // Carried discs: near the fault segment from the corner to the cover top (signed distance
  // along the fault normal; > 0 on the hanging wall, as dem's welding decides the side).
  const double c = std::cos(params.fault_dip), s = std::sin(params.fault_dip);
  const double cover_top = run.initial_position.row(1).maxCoeff();
  const double length = (cover_top - geo.tip_y) / s;
  std::mt19937_64 rng(o.seed);
  std::vector<Eigen::Index> near;
  long free_count = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    if (run.kind[static_cast<std::size_t>(k)] != 0) continue;
    ++free_count;
    const double dx = run.initial_position(0, k) - geo.tip_x,
                 dy = run.initial_position(1, k) - geo.tip_y;
    const double along = dx * c + dy * s, normal = -dx * s + dy * c;
    if (along >= 0 && along <= length && std::abs(normal) <= o.carry_band) near.push_back(k);
  }
  std::shuffle(near.begin(), near.end(), rng);
  out.candidates = static_cast<long>(near.size());
  const auto wanted = static_cast<std::size_t>(std::lround(o.carried * free_count));
  near.resize(std::min(near.size(), wanted));
  out.carried = static_cast<long>(near.size());
  std::uniform_real_distribution<double> about_one(0.75, 1.25);
  std::vector<double> carry(static_cast<std::size_t>(n), 0.0);  // signed multiple of the slip
  for (Eigen::Index k : near) {
    const double dx = run.initial_position(0, k) - geo.tip_x,
                 dy = run.initial_position(1, k) - geo.tip_y;
    const bool hanging_wall = -dx * s + dy * c > 0;
    carry[static_cast<std::size_t>(k)] = (hanging_wall ? -1.0 : 1.0) * about_one(rng);
  }

  std::normal_distribution<double> noise(0.0, 1.0);
  const Eigen::Vector2d up_dip(c, s);
  for (double fraction : o.fractions) {
    const double slip = fraction * o.final_slip;
    RunFrame f;
    f.step = std::lround(slip / kSlipPerStep);
    f.slip = slip;
    f.position.resize(2, n);
    for (Eigen::Index k = 0; k < n; ++k) {
      const Eigen::Vector2d x0 = run.initial_position.col(k);
      Eigen::Vector2d x = trishear::forward(truth, slip, x0, integration);
      if (run.kind[static_cast<std::size_t>(k)] == 0) {
        const Eigen::Vector2d moved = x - x0;
        const bool folded = moved.norm() > 1e-6 && (moved - slip * up_dip).norm() > 1e-6;
        x += carry[static_cast<std::size_t>(k)] * slip * up_dip;
        if (o.noise > 0) x += o.noise * Eigen::Vector2d(noise(rng), noise(rng));
        if (folded && o.fold_noise > 0) x += o.fold_noise * Eigen::Vector2d(noise(rng), noise(rng));
      }
      f.position.col(k) = x;
    }
    run.frames.emplace(f.step, std::move(f));
  }
  run.steps = run.frames.rbegin()->first;
  return out;
}

}  // namespace tridem::app
