#include "study/measure.hpp"

#include <algorithm>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "common/errors.hpp"
#include "dem/observers.hpp"

namespace tridem::app::study {

namespace fs = std::filesystem;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// Linear interpolation of a profile (x ascending) at x; the end values outside.
double profile_at(const std::vector<double>& px, const std::vector<double>& py, double x) {
  if (px.empty()) return NAN;
  if (x <= px.front()) return py.front();
  if (x >= px.back()) return py.back();
  const auto it = std::upper_bound(px.begin(), px.end(), x);
  const std::size_t k = static_cast<std::size_t>(it - px.begin());
  const double t = (x - px[k - 1]) / (px[k] - px[k - 1]);
  return py[k - 1] + t * (py[k] - py[k - 1]);
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  return v[mid];
}

// Ordinary least-squares slope of y against x; NaN if x has no spread.
double ls_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < x.size(); ++k) mx += x[k], my += y[k];
  mx /= n, my /= n;
  double sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) sxx += (x[k] - mx) * (x[k] - mx), sxy += (x[k] - mx) * (y[k] - my);
  return sxx > 0 ? sxy / sxx : NAN;
}

// Tip propagation against slip (see CaseMeasures::measured_ps): ordinary least squares slope.
void measure_tip(const RunData& run, const SurfaceSample& initial_surface, const SurfaceSample& final_surface,
                 const MeasureOptions& o, CaseMeasures& m) {
  const double d = run.fault_dip_deg / kDeg;
  const Eigen::Vector2d up_dip(std::cos(d), std::sin(d));
  const Eigen::Vector2d tip0(run.tip_x, run.tip_y);
  std::vector<double> s, dist;
  for (std::size_t k = 0; k < run.tip.step.size(); ++k) {
    if (!(run.tip.slip[k] > 0)) continue;
    const double x = run.tip.x[k], y = run.tip.y[k];
    // "In the cover": below both the initial and the final surface by the margin.
    const double top = std::min(profile_at(initial_surface.x, initial_surface.y, x),
                                profile_at(final_surface.x, final_surface.y, x));
    if (!(y < top - o.breach_margin)) continue;
    s.push_back(run.tip.slip[k]);
    dist.push_back((Eigen::Vector2d(x, y) - tip0).dot(up_dip));
  }
  m.ps_samples = static_cast<int>(s.size());
  if (s.size() >= 3) m.measured_ps = ls_slope(s, dist);
  if (run.tip.step.empty()) return;
  m.final_tip_x = run.tip.x.back();
  m.final_tip_y = run.tip.y.back();
  const Eigen::Vector2d corner = tip0 + run.tip.slip.back() * up_dip;
  const double surface_above = profile_at(final_surface.x, final_surface.y, m.final_tip_x);
  if (surface_above - corner.y() > 0)
    m.tip_height_fraction = (m.final_tip_y - corner.y()) / (surface_above - corner.y());
  m.tip_breached = m.final_tip_y >= surface_above - o.breach_margin;

  // Angle of the localised fault in the cover: principal direction (through the hanging-wall
  // corner) of the final positions of broken-bond midpoints within the tip's reach of the corner
  // and within 40 deg of the basement dip. The tracker itself follows the basement dip by
  // construction, so this is the independent measure of the paper's "approximately 45 deg".
  const double reach = (Eigen::Vector2d(m.final_tip_x, m.final_tip_y) - corner).norm();
  if (reach < 1.0 || run.frames.empty()) return;
  const RunFrame& last = run.frames.rbegin()->second;
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  int used = 0;
  for (std::size_t k = 0; k < run.break_step.size(); ++k) {
    if (run.break_step[k] < 0) continue;
    const Eigen::Vector2d mid = 0.5 * (last.position.col(run.bond_i[k]) + last.position.col(run.bond_j[k]));
    const Eigen::Vector2d r = mid - corner;
    const double len = r.norm();
    if (len < 0.5 || len > reach + 1.0 || r.y() <= 0) continue;
    const double angle = std::atan2(r.y(), r.x());
    if (std::abs(angle - d) > 40.0 / kDeg) continue;
    scatter += r * r.transpose();
    ++used;
  }
  if (used < 5) return;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
  Eigen::Vector2d axis = eig.eigenvectors().col(1);
  if (axis.y() < 0) axis = -axis;
  m.fault_angle_in_cover_deg = std::atan2(axis.y(), axis.x()) * kDeg;
}

// Post-hoc fault front at every stored frame (see CaseMeasures::front_ps). The tracker
// (dem::FaultTipTracker) only admits broken bonds within tip_band of the straight basement-dip
// line and chains them one-dimensionally along it, so it stops where the zone bends out of the
// band and jumps when one late break closes a gap to a zone that formed higher up; the front
// instead follows the broken bonds wherever they connect in two dimensions.
void measure_front(const RunData& run, const SurfaceSample& initial_surface, const SurfaceSample& final_surface,
                   const MeasureOptions& o, CaseMeasures& m) {
  if (run.frames.empty()) return;
  double rest_sum = 0;
  for (double r : run.rest_length) rest_sum += r;
  if (run.rest_length.empty() || !(rest_sum > 0)) return;
  m.front_link = o.front_link_factor * rest_sum / static_cast<double>(run.rest_length.size());
  const double d = run.fault_dip_deg / kDeg;
  const Eigen::Vector2d up_dip(std::cos(d), std::sin(d));
  const Eigen::Vector2d tip0(run.tip_x, run.tip_y);
  std::vector<double> s, dist;
  for (const auto& [step, frame] : run.frames) {
    if (!(frame.slip > 0)) continue;
    const Eigen::Vector2d corner = tip0 + frame.slip * up_dip;
    const FaultFront f = fault_front(broken_bond_midpoints(run, frame), corner, up_dip, m.front_link);
    FrontSample sample;
    sample.step = step;
    sample.slip = frame.slip;
    sample.x = f.point.x();
    sample.y = f.point.y();
    sample.up_dip_distance = (f.point - tip0).dot(up_dip);
    sample.bonds = f.bonds;
    // In the cover at that frame: below its own surface (stored at the frame's step) by the
    // margin; without one, below both the initial and the final surface, as the tracker's rule.
    const auto own = run.surface.find(step);
    const double top = own != run.surface.end()
                           ? profile_at(own->second.x, own->second.y, sample.x)
                           : std::min(profile_at(initial_surface.x, initial_surface.y, sample.x),
                                      profile_at(final_surface.x, final_surface.y, sample.x));
    sample.in_cover = sample.y < top - o.breach_margin;
    // A front that is only the corner says nothing about propagation (its distance grows as the
    // slip by construction), so such frames stay out of the slope.
    if (sample.bonds > 0 && sample.in_cover) {
      s.push_back(sample.slip);
      dist.push_back(sample.up_dip_distance);
    }
    m.fronts.push_back(sample);
  }
  m.front_ps_samples = static_cast<int>(s.size());
  if (s.size() >= 3) m.front_ps = ls_slope(s, dist);
  if (m.fronts.empty()) return;
  const FrontSample& last = m.fronts.back();
  m.final_front_x = last.x;
  m.final_front_y = last.y;
  m.final_front_bonds = last.bonds;
  const double corner_y = tip0.y() + last.slip * up_dip.y();
  const double surface_above = profile_at(final_surface.x, final_surface.y, last.x);
  if (surface_above - corner_y > 0) m.front_height_fraction = (last.y - corner_y) / (surface_above - corner_y);
  m.front_breached = last.y >= surface_above - o.breach_margin;
  m.front_depth = surface_above - last.y;
}

// Width of the deformed zone at the surface: scanning inward from the inner edge of each
// reference band, the first bin of the smoothed surface y that departs from its side's level by
// more than `threshold`; 0 if the surface never departs on both sides. The hanging wall is on
// the left (DESIGN section 3).
double zone_width_between(const std::vector<double>& x, const std::vector<double>& y, double band, double width,
                          double hanging_wall_level, double footwall_level, double threshold) {
  double zone_left = NAN, zone_right = NAN;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (x[k] <= band) continue;
    if (std::abs(y[k] - hanging_wall_level) > threshold) {
      zone_left = x[k];
      break;
    }
  }
  for (std::size_t k = x.size(); k-- > 0;) {
    if (x[k] >= width - band) continue;
    if (std::abs(y[k] - footwall_level) > threshold) {
      zone_right = x[k];
      break;
    }
  }
  if (std::isfinite(zone_left) && std::isfinite(zone_right)) return std::max(0.0, zone_right - zone_left);
  return 0.0;
}

// Undeformed levels, the zone widths and the forelimb mean dip of the final surface.
void measure_surface(const RunData& run, const SurfaceSample& surface, const MeasureOptions& o, CaseMeasures& m) {
  m.forelimb_max_dip_deg = surface.forelimb_dip_deg;
  const std::vector<double>& x = surface.x;
  if (x.size() < 10) return;
  const std::vector<double> y = dem::moving_average(surface.y, 2);  // 5 bins
  const double band = o.reference_fraction * run.width;
  std::vector<double> left, right;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (x[k] <= band) left.push_back(y[k]);
    if (x[k] >= run.width - band) right.push_back(y[k]);
  }
  m.hanging_wall_level = median(left);
  m.footwall_level = median(right);
  if (!std::isfinite(m.hanging_wall_level) || !std::isfinite(m.footwall_level)) return;
  m.zone_width_threshold = zone_width_between(x, y, band, run.width, m.hanging_wall_level, m.footwall_level, o.zone_threshold);
  // Relief-relative measures need a relief above the roughness of the smoothed surface.
  const double relief = std::abs(m.hanging_wall_level - m.footwall_level);
  if (!(relief > o.zone_threshold)) return;
  m.zone_width = zone_width_between(x, y, band, run.width, m.hanging_wall_level, m.footwall_level,
                                    o.zone_relief_fraction * relief);
  const dem::LimbDip limb = dem::forelimb_limb(dem::SurfaceProfile{surface.x, surface.y}, m.footwall_level,
                                               m.hanging_wall_level);
  m.forelimb_dip_deg = limb.dip_deg;
  if (limb.bins > 0) m.forelimb_limb_width = limb.x_last - limb.x_first;
}

// See VelocityWindowFit::dem_hw_boundary_dip_deg.
void measure_transition(const RunData& run, long a, long b, const Eigen::Matrix2Xd& disp, const MeasureOptions& o,
                        VelocityWindowFit& v) {
  const auto frame = run.frames.find(a);
  if (frame == run.frames.end() || disp.cols() != frame->second.position.cols()) return;
  const double d = run.fault_dip_deg / kDeg;
  const Eigen::Vector2d up_dip(std::cos(d), std::sin(d));
  const double increment = static_cast<double>(b - a) * run.slip_per_step;
  if (!(increment > 0)) return;
  const Eigen::Vector2d corner = Eigen::Vector2d(run.tip_x, run.tip_y) + frame->second.slip * up_dip;
  std::vector<Eigen::Index> free;
  for (Eigen::Index i = 0; i < disp.cols(); ++i)
    if (static_cast<std::size_t>(i) < run.kind.size() && run.kind[static_cast<std::size_t>(i)] == 0) free.push_back(i);
  if (free.size() < 10) return;
  Eigen::Matrix2Xd pos(2, static_cast<Eigen::Index>(free.size())), frac(2, static_cast<Eigen::Index>(free.size()));
  for (std::size_t k = 0; k < free.size(); ++k) {
    pos.col(static_cast<Eigen::Index>(k)) = frame->second.position.col(free[k]);
    frac.col(static_cast<Eigen::Index>(k)) << disp.col(free[k]).dot(up_dip) / increment, 0.0;
  }
  const dem::GriddedField g = dem::grid_displacement(pos, frac, o.transition_cell);
  std::vector<double> xs, ys;
  for (int r = 0; r < g.ny; ++r) {
    const double y = g.y0 + (r + 0.5) * g.dx;
    if (y < corner.y() + g.dx) continue;
    int boundary = -1;
    bool seen_hanging_wall = false, footwall_beyond = false;
    for (int c = 0; c < g.nx; ++c) {
      if (g.count(r, c) == 0) continue;
      const double f = g.ux(r, c);
      if (boundary < 0) {
        if (f >= o.transition_fraction) seen_hanging_wall = true;
        else if (seen_hanging_wall) boundary = c;
      } else if (f < 1.0 - o.transition_fraction) {
        footwall_beyond = true;
        break;
      }
    }
    if (boundary >= 0 && footwall_beyond) {
      xs.push_back(g.x0 + boundary * g.dx);  // left edge of the first transition cell
      ys.push_back(y);
    }
  }
  v.dem_boundary_rows = static_cast<int>(xs.size());
  if (xs.size() < 3) return;
  const double dxdy = ls_slope(ys, xs);  // the boundary moves dxdy to the right per unit of height
  if (!std::isfinite(dxdy)) return;
  v.dem_hw_boundary_dip_deg = std::atan2(1.0, std::abs(dxdy)) * kDeg;
  // Rising to the left means dipping to the right: against the fault, which dips left.
  v.dem_hw_boundary_antithetic = dxdy < 0;
}

}  // namespace

FaultFront fault_front(const Eigen::Matrix2Xd& midpoints, const Eigen::Vector2d& corner, const Eigen::Vector2d& up_dip,
                       double link) {
  if (!(link > 0)) throw std::invalid_argument("front link = " + std::to_string(link) + ": must be > 0");
  const Eigen::Index n = midpoints.cols();
  const double link2 = link * link;
  std::vector<char> member(static_cast<std::size_t>(n), 0);
  std::vector<Eigen::Index> queue;
  for (Eigen::Index k = 0; k < n; ++k)
    if ((midpoints.col(k) - corner).squaredNorm() <= link2) member[static_cast<std::size_t>(k)] = 1, queue.push_back(k);
  // Breadth-first single linkage: every midpoint within the link of a member joins.
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const Eigen::Vector2d p = midpoints.col(queue[head]);
    for (Eigen::Index k = 0; k < n; ++k)
      if (!member[static_cast<std::size_t>(k)] && (midpoints.col(k) - p).squaredNorm() <= link2)
        member[static_cast<std::size_t>(k)] = 1, queue.push_back(k);
  }
  FaultFront front;
  front.point = corner;
  front.bonds = static_cast<int>(queue.size());
  double best = -INFINITY;
  for (Eigen::Index k : queue) {
    const double along = (midpoints.col(k) - corner).dot(up_dip);
    if (along > best) best = along, front.point = midpoints.col(k);
  }
  return front;
}

Eigen::Matrix2Xd broken_bond_midpoints(const RunData& run, const RunFrame& frame) {
  const Eigen::Index n = frame.position.cols();
  std::vector<std::size_t> broken;
  for (std::size_t k = 0; k < run.break_step.size(); ++k)
    if (run.break_step[k] >= 0 && run.break_step[k] <= frame.step) broken.push_back(k);
  Eigen::Matrix2Xd mid(2, static_cast<Eigen::Index>(broken.size()));
  for (std::size_t c = 0; c < broken.size(); ++c) {
    const std::size_t k = broken[c];
    if (k >= run.bond_i.size() || k >= run.bond_j.size())
      throw std::invalid_argument("bonds = " + std::to_string(run.bond_i.size()) + " pairs: fewer than the " +
                                  std::to_string(run.break_step.size()) + " break steps");
    const std::int32_t i = run.bond_i[k], j = run.bond_j[k];
    if (i < 0 || j < 0 || i >= n || j >= n)
      throw std::invalid_argument("bond " + std::to_string(k) + " = (" + std::to_string(i) + ", " + std::to_string(j) +
                                  "): particle index outside the frame's " + std::to_string(n) + " positions");
    mid.col(static_cast<Eigen::Index>(c)) = 0.5 * (frame.position.col(i) + frame.position.col(j));
  }
  return mid;
}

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

CaseMeasures measure_run(const RunData& run, const MeasureOptions& o) {
  CaseMeasures m;
  m.breaking_strain = run.breaking_strain;
  m.dip_deg = run.fault_dip_deg;
  m.particles = run.particles;
  m.steps = run.steps;
  m.final_slip = run.frames.empty() ? static_cast<double>(run.steps) * run.slip_per_step : run.frames.rbegin()->second.slip;
  m.bonds = static_cast<long>(run.break_step.size());
  m.broken_bonds = static_cast<long>(std::count_if(run.break_step.begin(), run.break_step.end(), [](std::int64_t s) { return s >= 0; }));
  SurfaceSample initial;
  {
    const dem::SurfaceProfile p = dem::surface_profile(run.initial_position, run.radius, run.width);
    initial.x = p.x;
    initial.y = p.y;
  }
  if (!run.surface.empty()) {
    const SurfaceSample& last = run.surface.rbegin()->second;
    measure_surface(run, last, o, m);
    measure_tip(run, initial, last, o, m);
    measure_front(run, initial, last, o, m);
  }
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
