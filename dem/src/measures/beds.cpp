// The marker beds of a frame: thickness of each bed, curvature beside the fault, and the fold's
// change with depth (dem/measures.hpp; docs/sweep.md "Bed measures"). Finch et al. (2003),
// section 3: beds are visual markers (10 by initial height), mechanically identical.
#include <algorithm>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "dem/measures.hpp"

namespace tridem::dem {

namespace {

constexpr double kSearchThicknesses =
    3.0;                                // the base is searched within 3 reference thicknesses in x
constexpr int kCrossingHalfWindow = 2;  // 5-bin smoothing of a bed top before it meets the fault

// Index range [first, last) of the entries of x (ascending) with lo <= x <= hi.
std::pair<std::size_t, std::size_t> range_of(const std::vector<double>& x, double lo, double hi) {
  const auto first = std::lower_bound(x.begin(), x.end(), lo);
  const auto last = std::upper_bound(x.begin(), x.end(), hi);
  return {static_cast<std::size_t>(first - x.begin()),
          static_cast<std::size_t>(std::max(first, last) - x.begin())};
}

double mean_of(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

// Mean and coefficient of variation of the layer's ratios with lo <= x <= hi (at least 2); the
// logs of the positive ones are appended to `logs`.
struct LimbStats {
  double mean = NAN, cv = NAN;
};
LimbStats limb_stats(const LayerThickness& t, double lo, double hi, std::vector<double>& logs) {
  std::vector<double> r;
  for (std::size_t k = 0; k < t.x.size(); ++k)
    if (t.x[k] >= lo && t.x[k] <= hi && std::isfinite(t.ratio[k])) {
      r.push_back(t.ratio[k]);
      if (t.ratio[k] > 0) logs.push_back(std::log(t.ratio[k]));
    }
  LimbStats s;
  if (r.size() < 2) return s;
  s.mean = mean_of(r);
  double ss = 0;
  for (double v : r) ss += (v - s.mean) * (v - s.mean);
  s.cv = std::sqrt(ss / static_cast<double>(r.size() - 1)) / std::abs(s.mean);
  return s;
}

// Broken-bond midpoints inside the layer (between base and top at their x) with lo <= x <= hi,
// and the layer's area there (sum of vertical thickness x bin width over its entries).
std::pair<int, double> broken_in_window(const Eigen::Matrix2Xd& mid, const SurfaceProfile& base,
                                        const SurfaceProfile& top, double lo, double hi,
                                        double dx) {
  int count = 0;
  for (Eigen::Index k = 0; k < mid.cols(); ++k) {
    const double x = mid(0, k), y = mid(1, k);
    if (x < lo || x > hi) continue;
    if (y >= profile_at(base.x, base.y, x) && y < profile_at(top.x, top.y, x)) ++count;
  }
  double area = 0;
  const auto [first, last] = range_of(top.x, lo, hi);
  for (std::size_t k = first; k < last; ++k)
    area += std::max(0.0, top.y[k] - profile_at(base.x, base.y, top.x[k])) * dx;
  return {count, area};
}

}  // namespace

LayerThickness layer_thickness_ratio(const SurfaceProfile& base, const SurfaceProfile& top,
                                     double reference) {
  if (!(reference > 0))
    throw std::invalid_argument("reference thickness = " + std::to_string(reference) +
                                ": must be > 0");
  LayerThickness out;
  if (base.x.size() < 2) return out;
  // The base as a polyline: segments between neighbouring entries, not across a gap in the bins.
  const double dx = base.x[1] - base.x[0];
  const double reach = kSearchThicknesses * reference;
  for (std::size_t k = 0; k < top.x.size(); ++k) {
    const Eigen::Vector2d p(top.x[k], top.y[k]);
    const auto [first, last] = range_of(base.x, p.x() - reach, p.x() + reach);
    double nearest = INFINITY;
    for (std::size_t j = first; j + 1 < last; ++j) {
      const Eigen::Vector2d a(base.x[j], base.y[j]), b(base.x[j + 1], base.y[j + 1]);
      if (b.x() - a.x() > 1.5 * dx) continue;
      const Eigen::Vector2d d = b - a;
      const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
      nearest = std::min(nearest, (p - (a + t * d)).norm());
    }
    if (!std::isfinite(nearest)) continue;
    // Below the base (the envelopes cross where a fault doubles a bed): a negative thickness.
    const double below = profile_at(base.x, base.y, p.x()) > p.y() ? -1.0 : 1.0;
    out.x.push_back(p.x());
    out.ratio.push_back(below * nearest / reference);
  }
  return out;
}

double window_mean(const LayerThickness& t, double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return NAN;
  const auto [first, last] = range_of(t.x, lo, hi);
  std::vector<double> v(t.ratio.begin() + static_cast<std::ptrdiff_t>(first),
                        t.ratio.begin() + static_cast<std::ptrdiff_t>(last));
  return mean_of(v);
}

double profile_curvature(const SurfaceProfile& p, double lo, double hi) {
  const auto [first, last] = range_of(p.x, lo, hi);
  if (last < first + 5) return NAN;
  // Normal equations of y = a + b u + c u^2 with u centred on the window.
  const double x0 = 0.5 * (lo + hi);
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (std::size_t k = first; k < last; ++k) {
    const double u = p.x[k] - x0;
    const Eigen::Vector3d phi(1, u, u * u);
    A += phi * phi.transpose();
    rhs += phi * p.y[k];
  }
  const Eigen::Vector3d c = A.ldlt().solve(rhs);
  return 2 * c[2];
}

FaultSideCurvature fault_side_curvature(const SurfaceProfile& top, const FaultSegment& fault,
                                        double window, double gap) {
  FaultSideCurvature f;
  if (!fault.valid() || top.x.size() < 5) return f;
  const Eigen::Vector2d d = fault.b - fault.a;
  if (std::abs(d.x()) < 1e-12) return f;  // a vertical segment: no line y(x)
  const std::vector<double> smooth = moving_average(top.y, kCrossingHalfWindow);
  auto line_y = [&](double x) { return fault.a.y() + (x - fault.a.x()) * d.y() / d.x(); };
  auto within = [&](double y) {
    return y >= std::min(fault.a.y(), fault.b.y()) && y <= std::max(fault.a.y(), fault.b.y());
  };
  std::vector<double> crossings;
  for (std::size_t k = 1; k < top.x.size(); ++k) {
    const double r0 = smooth[k - 1] - line_y(top.x[k - 1]), r1 = smooth[k] - line_y(top.x[k]);
    if ((r0 > 0) == (r1 > 0)) continue;
    const double x = top.x[k - 1] + (top.x[k] - top.x[k - 1]) * r0 / (r0 - r1);
    if (within(line_y(x))) crossings.push_back(x);
  }
  if (crossings.empty()) return f;
  f.crossing_x = median(crossings);
  f.hanging_wall = profile_curvature(top, f.crossing_x - gap - window, f.crossing_x - gap);
  f.footwall = profile_curvature(top, f.crossing_x + gap, f.crossing_x + gap + window);
  return f;
}

BedMeasures measure_beds(const std::vector<SurfaceProfile>& initial_tops,
                         const std::vector<SurfaceProfile>& tops,
                         const Eigen::Matrix2Xd& broken_midpoints, const FaultSegment& fault,
                         double width, double cover_base, const MeasureOptions& o) {
  if (initial_tops.size() != tops.size())
    throw std::invalid_argument("bed tops = " + std::to_string(tops.size()) + " at the frame vs " +
                                std::to_string(initial_tops.size()) + " initially: must match");
  BedMeasures m;
  const std::size_t beds = tops.size();
  for (std::size_t k = 0; k < beds; ++k) {
    m.height.push_back(median(initial_tops[k].y));
    m.top.push_back(measure_surface(tops[k], width, o));
  }
  // The fold with height: widening and dips of the bed tops.
  std::vector<double> wh, w, dh, dip;
  for (std::size_t k = 0; k < beds; ++k) {
    if (std::isfinite(m.top[k].zone_width) && std::isfinite(m.height[k]))
      wh.push_back(m.height[k]), w.push_back(m.top[k].zone_width);
    if (std::isfinite(m.top[k].limb.dip_deg) && std::isfinite(m.height[k]))
      dh.push_back(m.height[k]), dip.push_back(m.top[k].limb.dip_deg);
  }
  if (wh.size() >= 3) {
    m.width_height_slope = least_squares_slope(wh, w);
    m.width_at_base = mean_of(w) + m.width_height_slope * (cover_base - mean_of(wh));
  }
  if (dh.size() >= 3) m.dip_height_slope = least_squares_slope(dh, dip);

  // Thickness of bed k: between the tops of beds k-1 and k.
  std::vector<double> at, st, limb_mean, limb_cv, logs;
  double a_count = 0, a_area = 0, s_count = 0, s_area = 0;
  for (std::size_t k = 1; k < beds; ++k) {
    const SurfaceMeasures& hinge = m.top[k];
    if (!(hinge.hinge_right > hinge.hinge_left)) continue;
    // The bed's initial orthogonal thickness (the beds start flat: its vertical thickness).
    const double reference =
        median(layer_thickness_ratio(initial_tops[k - 1], initial_tops[k], 1.0).ratio);
    if (!(reference > 0)) continue;
    const LayerThickness t = layer_thickness_ratio(tops[k - 1], tops[k], reference);
    // Hinge windows, each kept on its side of the zone's middle (narrow zones would share them).
    const double middle = 0.5 * (hinge.hinge_left + hinge.hinge_right);
    const double a_lo = hinge.hinge_left - o.hinge_window,
                 a_hi = std::min(hinge.hinge_left + o.hinge_window, middle);
    const double s_lo = std::max(hinge.hinge_right - o.hinge_window, middle),
                 s_hi = hinge.hinge_right + o.hinge_window;
    const double a = window_mean(t, a_lo, a_hi), s = window_mean(t, s_lo, s_hi);
    if (!std::isfinite(a) || !std::isfinite(s)) continue;
    ++m.hinge_beds;
    at.push_back(a), st.push_back(s);
    const double dx = tops[k].x.size() >= 2 ? tops[k].x[1] - tops[k].x[0] : 1.0;
    const auto [ac, aa] = broken_in_window(broken_midpoints, tops[k - 1], tops[k], a_lo, a_hi, dx);
    const auto [sc, sa] = broken_in_window(broken_midpoints, tops[k - 1], tops[k], s_lo, s_hi, dx);
    a_count += ac, a_area += aa, s_count += sc, s_area += sa;
    const LimbStats limb = limb_stats(t, hinge.hinge_left, hinge.hinge_right, logs);
    if (std::isfinite(limb.mean)) limb_mean.push_back(limb.mean), limb_cv.push_back(limb.cv);
  }
  m.anticline_thickness_ratio = mean_of(at);
  m.syncline_thickness_ratio = mean_of(st);
  if (a_area > 0) m.anticline_broken_density = a_count / a_area;
  if (s_area > 0) m.syncline_broken_density = s_count / s_area;
  m.limb_thickness_ratio = mean_of(limb_mean);
  m.limb_thickness_cv = mean_of(limb_cv);
  if (!logs.empty()) {
    double ss = 0;
    for (double l : logs) ss += l * l;
    m.zone_thickness_log_rms = std::sqrt(ss / static_cast<double>(logs.size()));
  }

  // The breached monocline beside the fault.
  int pairs = 0;
  std::vector<double> amplitude;
  for (std::size_t k = 0; k < beds; ++k) {
    const FaultSideCurvature c =
        fault_side_curvature(tops[k], fault, o.fault_side_window, o.fault_side_gap);
    if (!std::isfinite(c.hanging_wall) || !std::isfinite(c.footwall)) continue;
    ++m.fault_cut_beds;
    pairs += c.hanging_wall < 0 && c.footwall > 0;
    amplitude.push_back(0.5 * (c.footwall - c.hanging_wall));
  }
  if (m.fault_cut_beds > 0)
    m.fault_fold_pair_fraction = static_cast<double>(pairs) / m.fault_cut_beds;
  m.fault_fold_curvature = mean_of(amplitude);
  return m;
}

}  // namespace tridem::dem
