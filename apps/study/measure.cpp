#include "study/measure.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "common/errors.hpp"
#include "dem/measures.hpp"
#include "fit/problem.hpp"
#include "io/fit_input.hpp"
#include "io/run_reader.hpp"
#include "study/estimators.hpp"
#include "trishear/kinematics.hpp"

namespace tridem::app::study {

namespace fs = std::filesystem;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

dem::SurfaceProfile profile(const SurfaceSample& s) {
  return dem::SurfaceProfile{s.x, s.y};
}

const FrontSample* front_at(const CaseMeasures& m, long step) {
  for (const FrontSample& f : m.fronts)
    if (f.step == step) return &f;
  return nullptr;
}

// See VelocityWindowFit::dem_hw_boundary_dip_deg and VelocityWindowFit::zone.
void measure_transition(const RunData& run, long a, long b, const Eigen::Matrix2Xd& disp,
                        const MeasureOptions& o, const CaseMeasures& m, VelocityWindowFit& v) {
  v.slip_increment = slip_between(run, a, b);
  const auto frame = run.frames.find(a);
  if (frame == run.frames.end()) return;
  const dem::Geometry g = run_geometry(run);
  const dem::HangingWallBoundary h = dem::hanging_wall_boundary(
      frame->second.position, frame->second.slip, disp, v.slip_increment, run.kind, g, o);
  v.dem_hw_boundary_dip_deg = h.dip_deg;
  v.dem_hw_boundary_antithetic = h.antithetic;
  v.dem_boundary_rows = h.rows;
  v.zone = dem::transition_zone(frame->second.position, frame->second.slip, disp, v.slip_increment,
                                run.kind, g, o);
  // The hanging wall moves at the dip (reverse) or at dip - 180 deg (normal: down-dip, to the
  // left).
  const double motion_deg =
      run.sense == dem::Sense::normal ? run.fault_dip_deg - 180.0 : run.fault_dip_deg;
  v.hw_vector_misalignment_deg = std::abs(v.zone.hanging_wall_angle_deg - motion_deg);
  const Eigen::Vector2d apex(v.zone.apex_x, v.zone.apex_y);
  if (!apex.allFinite()) return;
  const Eigen::Vector2d corner = g.fault_corner(frame->second.slip);
  v.apex_distance = (apex - corner).norm();
  if (const FrontSample* f = front_at(m, a))
    v.apex_distance = std::min(v.apex_distance, (apex - Eigen::Vector2d(f->x, f->y)).norm());
}

// The bed tops of the last frame and what the study reads from them (CaseMeasures::beds).
void measure_bed_tops(const RunData& run, const dem::SurfaceProfile& initial_surface,
                      const MeasureOptions& o, CaseMeasures& m) {
  if (run.frames.empty() ||
      static_cast<Eigen::Index>(run.bed.size()) != run.initial_position.cols())
    return;
  // the pre-growth beds (a growth run's beds follow them: docs/run-file.md "Growth strata")
  const int beds = has_growth(run)   ? static_cast<int>(std::count(run.bed_deposited_step.begin(),
                                                                   run.bed_deposited_step.end(), -1))
                   : run.bed.empty() ? 0
                                     : *std::max_element(run.bed.begin(), run.bed.end()) + 1;
  if (beds < 2) return;
  const RunFrame& last = run.frames.rbegin()->second;
  const dem::Bonds bonds{
      run.bond_i, run.bond_j, run.rest_length, run.break_step, run.bond_breaking_strain,
      run.bond_K};
  const dem::FaultSegment fault =
      m.fronts.empty() ? dem::FaultSegment{} : m.fronts.back().main_fault;
  m.beds =
      dem::measure_beds(dem::bed_tops(run.initial_position, run.radius, run.bed, beds, run.width),
                        dem::bed_tops(last.position, run.radius, run.bed, beds, run.width),
                        dem::broken_bond_midpoints(last.position, last.step, bonds), fault,
                        run.width, run.basement_top_y, o);
  // The anticlinal hinge is the upper one: the hanging-wall side's (left) in a reverse run, the
  // footwall side's (right) in a normal run, where the left hinge is the synclinal one.
  if (run.sense == dem::Sense::normal) {
    std::swap(m.beds.anticline_thickness_ratio, m.beds.syncline_thickness_ratio);
    std::swap(m.beds.anticline_broken_density, m.beds.syncline_broken_density);
  }
  m.upper_bed = beds - 2;
  const double half = 0.5 * (dem::median(initial_surface.y) + run.basement_top_y);
  for (int k = 0; k < beds; ++k) {
    const double h = m.beds.height[static_cast<std::size_t>(k)];
    if (m.mid_bed < 0 ||
        std::abs(h - half) < std::abs(m.beds.height[static_cast<std::size_t>(m.mid_bed)] - half))
      m.mid_bed = k;
    if (m.deep_bed < 0 && std::isfinite(m.beds.top[static_cast<std::size_t>(k)].zone_width))
      m.deep_bed = k;
  }
  const dem::SurfaceMeasures& mid = m.beds.top[static_cast<std::size_t>(m.mid_bed)];
  const Eigen::Vector2d corner = run_geometry(run).fault_corner(last.slip);
  m.mid_bed_hw_fraction =
      dem::hanging_wall_fraction(mid.hinge_left, mid.hinge_right, corner, run.fault_dip_deg / kDeg,
                                 0.5 * (mid.footwall_level + mid.hanging_wall_level));
  if (m.deep_bed >= 0)
    m.zone_widening = m.zone_width - m.beds.top[static_cast<std::size_t>(m.deep_bed)].zone_width;
  if (m.zone_width > 0) m.zone_width_base_fraction = m.beds.width_at_base / m.zone_width;
}

}  // namespace

RunData read_measured_run(const fs::path& run_file, const std::string& field, bool windows) {
  const RunReader reader(run_file, field);
  return reader.load(reader.frame_steps(), kPositionsOnly,
                     windows ? reader.windows() : std::vector<Window>{});
}

dem::Geometry run_geometry(const RunData& run) {
  dem::Geometry g;
  g.width = run.width;
  g.basement_top_y = run.basement_top_y;
  g.tip_x = run.tip_x;
  g.tip_y = run.tip_y;
  g.fault_dip_rad = run.fault_dip_deg / kDeg;
  return g;
}

std::string window_key(long a, long b) {
  return std::to_string(a) + "_" + std::to_string(b);
}

fs::path fit_path(const fs::path& case_dir) {
  return case_dir / "fit.json";
}

fs::path history_fit_path(const fs::path& case_dir) {
  return case_dir / "fit-history.json";
}

fs::path velocity_fit_path(const fs::path& case_dir, const std::string& window) {
  return case_dir / ("fit-velocity-" + window + ".json");
}

FitRecord read_case_fit(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return {};
  return read_fit_json(path, "fit file");
}

double fit_converged(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return NAN;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object() || !j.contains("converged") || !j["converged"].is_boolean()) return NAN;
  return j["converged"].get<bool>() ? 1.0 : 0.0;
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
  m.gravity_number = run.gravity_number;
  m.sense = run.sense;
  m.layers = static_cast<int>(run.layers.size());
  m.mean_breaking_strain = run.breaking_strain;
  if (!run.layers.empty()) {
    double thickness = 0, weighted = 0;
    for (const RunLayer& l : run.layers) {
      thickness += l.thickness;  // as configured: the mean the user set (the top layer ends at the
                                 // cover top)
      weighted += l.thickness * l.breaking_strain;
    }
    if (thickness > 0) m.mean_breaking_strain = weighted / thickness;
  }
  m.growth_rate = run.growth_rate;
  m.particles = run.particles;
  m.steps = run.steps;
  m.seed = run.seed;
  m.final_slip =
      run.frames.empty() ? slip_between(run, 0, run.steps) : run.frames.rbegin()->second.slip;
  m.bonds = static_cast<long>(run.break_step.size());
  m.broken_bonds = static_cast<long>(std::count_if(run.break_step.begin(), run.break_step.end(),
                                                   [](std::int64_t s) { return s >= 0; }));
  if (!run.frames.empty()) {
    const auto& last_frame = run.frames.rbegin()->second;
    m.voids =
        dem::surface_voids(last_frame.position, run.radius, run_geometry(run), last_frame.slip, o);
  }
  if (run.surface.empty()) return m;
  const dem::Geometry g = run_geometry(run);
  const dem::Bonds bonds{
      run.bond_i, run.bond_j, run.rest_length, run.break_step, run.bond_breaking_strain,
      run.bond_K};
  const dem::SurfaceProfile initial =
      dem::surface_profile(run.initial_position, run.radius, run.width);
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
  m.zone_hinge_left = surface.hinge_left;
  m.zone_hinge_right = surface.hinge_right;
  m.surface_chord_dip_deg = surface.chord_dip_deg;
  m.zone_hw_fraction = dem::hanging_wall_fraction(
      surface.hinge_left, surface.hinge_right, g.fault_corner(m.final_slip), g.fault_dip_rad,
      0.5 * (surface.footwall_level + surface.hanging_wall_level));

  const dem::TipPropagation tip = dem::tip_propagation(
      {run.tip.slip, run.tip.x, run.tip.y}, g, initial, final_surface,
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
    const dem::SurfaceProfile* top =
        own == run.surface.end() ? nullptr : &(surfaces[step] = profile(own->second));
    frames.push_back({step, frame.slip, &frame.position, top});
  }
  dem::FrontPropagation front = dem::front_propagation(frames, bonds, g, initial, final_surface, o);
  m.fronts = std::move(front.fronts);
  m.front_link = front.link;
  m.front_ps = front.ps;
  m.front_ps_samples = front.samples;
  for (const FrontSample& f : m.fronts) {
    FrameMeasures fm;
    fm.step = f.step;
    fm.slip = f.slip;
    if (const auto own = run.surface.find(f.step); own != run.surface.end()) {
      const dem::SurfaceMeasures s = dem::measure_surface(profile(own->second), run.width, o);
      fm.limb_dip_deg = s.limb.dip_deg;
      fm.zone_width = s.zone_width;
      fm.chord_dip_deg = s.chord_dip_deg;
    }
    fm.front_up_dip_distance = f.up_dip_distance;
    fm.front_bonds = f.bonds;
    fm.broken_bonds = f.broken;
    fm.localisation_index = f.localisation;
    if (const auto frame = run.frames.find(f.step); frame != run.frames.end())
      fm.voids = dem::surface_voids(frame->second.position, run.radius, g, frame->second.slip, o);
    m.frame_measures.push_back(fm);
  }
  if (m.fronts.empty()) return m;
  m.front_height_fraction = front.height_fraction;
  m.front_breached = front.breached;
  m.front_depth = front.depth;
  const FrontSample& last_front = m.fronts.back();
  m.final_front_x = last_front.x;
  m.final_front_y = last_front.y;
  m.final_front_bonds = last_front.bonds;
  m.front_cluster_angle_deg = dem::segment_angle_deg(last_front.main_fault);
  m.localisation_index = last_front.localisation;
  if (last_front.broken > 0)
    m.front_cluster_fraction = static_cast<double>(last_front.bonds) / last_front.broken;
  if (last_front.bonds > 0) {
    const Eigen::Vector2d r =
        Eigen::Vector2d(last_front.x, last_front.y) - g.fault_corner(last_front.slip);
    m.front_line_angle_deg = std::atan2(r.y(), r.x()) * kDeg;
  }
  measure_bed_tops(run, initial, o, m);
  return m;
}

std::vector<double> rms_per_bed(const std::vector<double>& residual,
                                const std::vector<std::int32_t>& bed, int beds) {
  std::vector<double> sum(static_cast<std::size_t>(std::max(0, beds)), 0.0), count(sum.size(), 0.0);
  for (std::size_t i = 0; i < residual.size() && i < bed.size(); ++i) {
    if (bed[i] < 0 || bed[i] >= beds || !std::isfinite(residual[i])) continue;
    sum[static_cast<std::size_t>(bed[i])] += residual[i] * residual[i];
    count[static_cast<std::size_t>(bed[i])] += 1;
  }
  std::vector<double> rms(sum.size(), NAN);
  for (std::size_t k = 0; k < sum.size(); ++k)
    if (count[k] > 0) rms[k] = std::sqrt(sum[k] / count[k]);
  return rms;
}

void measure_fits(const RunData& run, CaseMeasures& m) {
  const Eigen::Vector2d up = run_geometry(run).up_dip();
  if (m.velocity.size() >= 2) {
    const VelocityWindowFit &early = m.velocity.front(), &late = m.velocity.back();
    const Eigen::Vector2d a(early.fit.value(fit::kTipX), early.fit.value(fit::kTipY));
    const Eigen::Vector2d b(late.fit.value(fit::kTipX), late.fit.value(fit::kTipY));
    m.vel_tip_advance = (b - a).dot(up);
    const auto start = [](const VelocityWindowFit& v) {
      return std::stol(v.window.substr(0, v.window.find('_')));
    };
    const FrontSample* fa = front_at(m, start(early));
    const FrontSample* fb = front_at(m, start(late));
    if (fa && fb) m.front_window_advance = fb->up_dip_distance - fa->up_dip_distance;
  }
  if (!m.history.present || run.frames.empty() || run.bed.size() != run.kind.size()) return;
  // The history fit forward-models every free disc to the last frame's slip (trishear, the
  // fit's own integration; docs/fit.md): residual = |model - DEM| per disc, rms per bed. Its
  // fitted slip is its last fitted frame's; the observations of frame k carry slip_k / slip_last
  // (docs/fit.md), so at the last stored frame the model slip is slip_fit x slip_final /
  // slip_last_fitted: model and DEM compared at the same slip, whichever frames were fitted.
  const fit::Vector v = model_values(m.history);
  const trishear::Params<double> p = fit::trishear_params(v);
  const auto& final_frame = run.frames.rbegin()->second;
  const Eigen::Matrix2Xd& last = final_frame.position;
  const std::vector<Eigen::Index> free = free_discs(run);
  if (free.empty() || !std::isfinite(v[fit::kSlip])) return;
  double slip_ratio = 1;
  if (m.history.frame) {
    const auto fitted = run.frames.find(*m.history.frame);
    if (fitted == run.frames.end() || !(fitted->second.slip != 0)) return;
    slip_ratio = final_frame.slip / fitted->second.slip;
  }
  m.hist_model_slip = v[fit::kSlip] * slip_ratio;
  Eigen::Matrix2Xd initial(2, static_cast<Eigen::Index>(free.size()));
  for (std::size_t k = 0; k < free.size(); ++k)
    initial.col(static_cast<Eigen::Index>(k)) = run.initial_position.col(free[k]);
  const Eigen::Matrix2Xd model = trishear::forward(
      p, m.hist_model_slip, initial, trishear::Integration{fit::FitOptions{}.increments});
  const int beds = *std::max_element(run.bed.begin(), run.bed.end()) + 1;
  std::vector<double> residual(free.size());
  std::vector<std::int32_t> bed(free.size());
  std::vector<double> height_sum(static_cast<std::size_t>(beds), 0.0),
      height_count(height_sum.size(), 0.0);
  for (std::size_t k = 0; k < free.size(); ++k) {
    residual[k] = (model.col(static_cast<Eigen::Index>(k)) - last.col(free[k])).norm();
    bed[k] = run.bed[static_cast<std::size_t>(free[k])];
    height_sum[static_cast<std::size_t>(bed[k])] += initial(1, static_cast<Eigen::Index>(k));
    height_count[static_cast<std::size_t>(bed[k])] += 1;
  }
  m.hist_bed_rms = rms_per_bed(residual, bed, beds);
  std::vector<double> h, r;
  for (int k = 0; k < beds; ++k)
    if (std::isfinite(m.hist_bed_rms[static_cast<std::size_t>(k)]))
      h.push_back(height_sum[static_cast<std::size_t>(k)] /
                  height_count[static_cast<std::size_t>(k)]),
          r.push_back(m.hist_bed_rms[static_cast<std::size_t>(k)]);
  if (h.size() >= 3) m.hist_bed_rms_slope = dem::least_squares_slope(h, r);
}

double determined_history_ps(const CaseMeasures& m) {
  return m.history.at_bound.empty() && m.hist_converged != 0.0 ? m.history.value(fit::kPs) : NAN;
}

CaseMeasures measure_case(const fs::path& case_dir, const std::string& name,
                          const MeasureOptions& o) {
  // The measures read every frame's positions and every window, and nothing else of the frames.
  const RunData run = read_measured_run(case_dir / "run.h5", "case " + name, true);
  CaseMeasures m = measure_run(run, o);
  m.name = name;
  m.fit = read_case_fit(fit_path(case_dir));
  m.history = read_case_fit(history_fit_path(case_dir));
  m.fit_converged = fit_converged(fit_path(case_dir));
  m.hist_converged = fit_converged(history_fit_path(case_dir));
  for (const Estimator& e : estimators())
    m.estimates.push_back(
        {e.name, read_case_fit(case_dir / e.file), fit_converged(case_dir / e.file)});
  m.growth_fit = read_case_fit(case_dir / "fit-growth.json");
  m.growth_fit_converged = fit_converged(case_dir / "fit-growth.json");
  for (const auto& [window, field] : run.displacement) {
    VelocityWindowFit v;
    measure_transition(run, window.first, window.second, field, o, m, v);
    v.window = window_key(window.first, window.second);
    v.fit = read_case_fit(velocity_fit_path(case_dir, v.window));
    v.fit_converged = fit_converged(velocity_fit_path(case_dir, v.window));
    const double apex_deg = v.fit.value(fit::kApex), fault_deg = v.fit.value(fit::kFaultAngle);
    if (std::isfinite(apex_deg)) {
      const double fault = std::isfinite(fault_deg) ? fault_deg : run.fault_dip_deg;
      const double boundary = fault + 0.5 * apex_deg;  // direction from +x [deg]
      v.hw_boundary_antithetic = boundary > 90.0;
      v.hw_boundary_dip_deg = v.hw_boundary_antithetic ? 180.0 - boundary : boundary;
    }
    m.velocity.push_back(std::move(v));
  }
  measure_fits(run, m);
  return m;
}

}  // namespace tridem::app::study
