#include "study/measure.hpp"

#include <algorithm>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>


#include "common/errors.hpp"
#include "dem/measures.hpp"

namespace tridem::app::study {

namespace fs = std::filesystem;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// The run's arrays as the dem measures take them.
dem::Geometry geometry(const RunData& run) {
  dem::Geometry g;
  g.width = run.width;
  g.basement_top_y = run.basement_top_y;
  g.tip_x = run.tip_x;
  g.tip_y = run.tip_y;
  g.fault_dip_rad = run.fault_dip_deg / kDeg;
  return g;
}
dem::SurfaceProfile profile(const SurfaceSample& s) { return dem::SurfaceProfile{s.x, s.y}; }

// See VelocityWindowFit::dem_hw_boundary_dip_deg.
void measure_transition(const RunData& run, long a, long b, const Eigen::Matrix2Xd& disp, const MeasureOptions& o,
                        VelocityWindowFit& v) {
  const auto frame = run.frames.find(a);
  if (frame == run.frames.end()) return;
  const dem::HangingWallBoundary h =
      dem::hanging_wall_boundary(frame->second.position, frame->second.slip, disp,
                                 static_cast<double>(b - a) * run.slip_per_step, run.kind, geometry(run), o);
  v.dem_hw_boundary_dip_deg = h.dip_deg;
  v.dem_hw_boundary_antithetic = h.antithetic;
  v.dem_boundary_rows = h.rows;
}

}  // namespace

std::string window_key(long a, long b) { return std::to_string(a) + "_" + std::to_string(b); }

fs::path fit_path(const fs::path& case_dir) { return case_dir / "fit.json"; }

fs::path history_fit_path(const fs::path& case_dir) { return case_dir / "fit-history.json"; }

fs::path velocity_fit_path(const fs::path& case_dir, const std::string& window) {
  return case_dir / ("fit-velocity-" + window + ".json");
}

FitRecord read_case_fit(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return {};
  return read_fit_json(path, "fit file");
}

std::pair<double, double> ps_profile_range(const FitRecord& f, double tolerance) {
  double best = INFINITY;
  for (double r : f.profile.rms)
    if (std::isfinite(r)) best = std::min(best, r);
  double lo = NAN, hi = NAN;
  if (!std::isfinite(best)) return {lo, hi};
  for (std::size_t k = 0; k < f.profile.ps.size() && k < f.profile.rms.size(); ++k) {
    if (!(f.profile.rms[k] <= (1 + tolerance) * best)) continue;
    lo = std::isfinite(lo) ? std::min(lo, f.profile.ps[k]) : f.profile.ps[k];
    hi = std::isfinite(hi) ? std::max(hi, f.profile.ps[k]) : f.profile.ps[k];
  }
  return {lo, hi};
}

std::optional<std::vector<long>> frames_before_breach(const CaseMeasures& m) {
  std::vector<long> before;
  for (const FrontSample& f : m.fronts) {
    if (f.bonds > 0 && !f.in_cover) return before;
    before.push_back(f.step);
  }
  return std::nullopt;
}

CaseMeasures measure_run(const RunData& run, const MeasureOptions& o) {
  CaseMeasures m;
  m.breaking_strain = run.breaking_strain;
  m.dip_deg = run.fault_dip_deg;
  m.particles = run.particles;
  m.steps = run.steps;
  m.final_slip = run.frames.empty() ? static_cast<double>(run.steps) * run.slip_per_step : run.frames.rbegin()->second.slip;
  m.bonds = static_cast<long>(run.break_step.size());
  m.broken_bonds = static_cast<long>(std::count_if(run.break_step.begin(), run.break_step.end(), [](std::int64_t s) { return s >= 0; }));
  if (run.surface.empty()) return m;
  const dem::Geometry g = geometry(run);
  const dem::Bonds bonds{run.bond_i, run.bond_j, run.rest_length, run.break_step};
  const dem::SurfaceProfile initial = dem::surface_profile(run.initial_position, run.radius, run.width);
  const SurfaceSample& last = run.surface.rbegin()->second;
  const dem::SurfaceProfile final_surface = profile(last);

  m.forelimb_max_dip_deg = last.forelimb_dip_deg;
  const dem::SurfaceMeasures surface = dem::measure_surface(final_surface, run.width, o);
  m.footwall_level = surface.footwall_level;
  m.hanging_wall_level = surface.hanging_wall_level;
  m.zone_width = surface.zone_width;
  m.zone_width_threshold = surface.zone_width_threshold;
  m.forelimb_dip_deg = surface.limb.dip_deg;
  if (surface.limb.bins > 0) m.forelimb_limb_width = surface.limb.x_last - surface.limb.x_first;

  const dem::TipPropagation tip =
      dem::tip_propagation({run.tip.slip, run.tip.x, run.tip.y}, g, initial, final_surface,
                           run.frames.empty() ? nullptr : &run.frames.rbegin()->second.position, bonds, o);
  m.measured_ps = tip.ps;
  m.ps_samples = tip.samples;
  m.final_tip_x = tip.final_x;
  m.final_tip_y = tip.final_y;
  m.tip_height_fraction = tip.height_fraction;
  m.tip_breached = tip.breached;
  m.fault_angle_in_cover_deg = tip.fault_angle_deg;

  std::map<long, dem::SurfaceProfile> surfaces;
  std::vector<dem::FrameView> frames;
  for (const auto& [step, frame] : run.frames) {
    const auto own = run.surface.find(step);
    const dem::SurfaceProfile* top = own == run.surface.end() ? nullptr : &(surfaces[step] = profile(own->second));
    frames.push_back({step, frame.slip, &frame.position, top});
  }
  dem::FrontPropagation front = dem::front_propagation(frames, bonds, g, initial, final_surface, o);
  m.fronts = std::move(front.fronts);
  m.front_link = front.link;
  m.front_ps = front.ps;
  m.front_ps_samples = front.samples;
  if (m.fronts.empty()) return m;
  m.front_height_fraction = front.height_fraction;
  m.front_breached = front.breached;
  m.front_depth = front.depth;
  m.final_front_x = m.fronts.back().x;
  m.final_front_y = m.fronts.back().y;
  m.final_front_bonds = m.fronts.back().bonds;
  return m;
}

CaseMeasures measure_case(const fs::path& case_dir, const std::string& name, const MeasureOptions& o) {
  const RunData run = read_run_file(case_dir / "run.h5", "case " + name);
  CaseMeasures m = measure_run(run, o);
  m.name = name;
  m.fit = read_case_fit(fit_path(case_dir));
  m.history = read_case_fit(history_fit_path(case_dir));
  for (const auto& [window, field] : run.displacement) {
    VelocityWindowFit v;
    measure_transition(run, window.first, window.second, field, o, v);
    v.window = window_key(window.first, window.second);
    v.fit = read_case_fit(velocity_fit_path(case_dir, v.window));
    const double apex_deg = v.fit.value(fit::kApex), fault_deg = v.fit.value(fit::kFaultAngle);
    if (std::isfinite(apex_deg)) {
      const double fault = std::isfinite(fault_deg) ? fault_deg : run.fault_dip_deg;
      const double boundary = fault + 0.5 * apex_deg;  // direction from +x [deg]
      v.hw_boundary_antithetic = boundary > 90.0;
      v.hw_boundary_dip_deg = v.hw_boundary_antithetic ? 180.0 - boundary : boundary;
    }
    m.velocity.push_back(std::move(v));
  }
  return m;
}

}  // namespace tridem::app::study
