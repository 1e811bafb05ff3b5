// The top surface of the cover (and the top of each marker bed) and what the study reads from
// it: forelimb dips, undeformed levels, deformed-zone widths and hinges, the fold's asymmetry
// about the fault (dem/measures.hpp; docs/dem.md, docs/sweep.md).
#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "dem/measures.hpp"
#include "units.hpp"

namespace tridem::dem {

namespace {
// The envelope of the discs of each group (group[i] in [0, groups); an empty span: one group).
std::vector<SurfaceProfile> envelopes(const Eigen::Matrix2Xd& pos, const Eigen::VectorXd& radius,
                                      std::span<const std::int32_t> group, int groups, double width,
                                      double dx) {
  if (!(dx > 0)) throw std::invalid_argument("dx = " + std::to_string(dx) + ": must be > 0");
  const int nb = std::max(1, static_cast<int>(std::ceil(width / dx)));
  std::vector<std::vector<double>> top(
      static_cast<std::size_t>(groups),
      std::vector<double>(nb, -std::numeric_limits<double>::infinity()));
  // Height of the disc envelope above each bin centre xc: y + sqrt(r^2 - (xc - x)^2) over the
  // discs that span xc (a disc whose centre lies in a neighbouring bin may still form the top).
  for (Eigen::Index i = 0; i < pos.cols(); ++i) {
    const int g = group.empty() ? 0 : group[static_cast<std::size_t>(i)];
    if (g < 0 || g >= groups) continue;
    std::vector<double>& t = top[static_cast<std::size_t>(g)];
    const double xi = pos(0, i), yi = pos(1, i), ri = radius[i];
    if (!std::isfinite(xi) || !std::isfinite(yi)) continue;  // a growth disc not yet deposited
    // the bins it spans, clamped before the conversion (a disc thrown far out by a blow-up lies
    // beyond the int range); the same bins as clamping after it, for every other disc
    const int lo = static_cast<int>(std::clamp(std::ceil((xi - ri) / dx - 0.5), 0.0, 1.0 * nb));
    const int hi = static_cast<int>(std::clamp(std::floor((xi + ri) / dx - 0.5), -1.0, nb - 1.0));
    for (int b = lo; b <= hi; ++b) {
      const double u = (b + 0.5) * dx - xi;
      t[b] = std::max(t[b], yi + std::sqrt(std::max(0.0, ri * ri - u * u)));
    }
  }
  std::vector<SurfaceProfile> out(static_cast<std::size_t>(groups));
  for (int g = 0; g < groups; ++g)
    for (int b = 0; b < nb; ++b)
      if (const double y = top[static_cast<std::size_t>(g)][b]; std::isfinite(y)) {
        out[static_cast<std::size_t>(g)].x.push_back((b + 0.5) * dx);
        out[static_cast<std::size_t>(g)].y.push_back(y);
      }
  return out;
}
}  // namespace

SurfaceProfile surface_profile(const Eigen::Matrix2Xd& pos, const Eigen::VectorXd& radius,
                               double width, double dx) {
  return envelopes(pos, radius, {}, 1, width, dx).front();
}

double cover_level(const Eigen::Matrix2Xd& pos, const Eigen::VectorXd& radius, double width) {
  return median(surface_profile(pos, radius, width, 1.0).y);
}

std::vector<SurfaceProfile> bed_tops(const Eigen::Matrix2Xd& pos, const Eigen::VectorXd& radius,
                                     std::span<const std::int32_t> bed, int beds, double width,
                                     double dx) {
  if (beds < 1) throw std::invalid_argument("beds = " + std::to_string(beds) + ": must be >= 1");
  if (static_cast<Eigen::Index>(bed.size()) != pos.cols())
    throw std::invalid_argument("bed = " + std::to_string(bed.size()) +
                                " entries: must match the " + std::to_string(pos.cols()) +
                                " positions");
  return envelopes(pos, radius, bed, beds, width, dx);
}

namespace {
constexpr int kSurfaceHalfWindow = 4;  // 9-bin moving average: wider than the disc-scale roughness
constexpr int kSlopeHalfBase = 2;      // local slope over +-2 bins of the smoothed profile
constexpr int kLevelHalfWindow = 2;    // undeformed levels and zone edges: 5-bin moving average

double local_slope(const SurfaceProfile& p, const std::vector<double>& smooth, int k) {
  return (smooth[k + kSlopeHalfBase] - smooth[k - kSlopeHalfBase]) /
         (p.x[k + kSlopeHalfBase] - p.x[k - kSlopeHalfBase]);
}

// Scanning inward from the inner edge of each reference band, the first bin of the smoothed
// surface y that departs from its side's level by more than `threshold`: (left, right) edges, NaN
// where the surface never departs. The hanging wall is on the left (docs/ARCHITECTURE.md,
// Conventions).
std::pair<double, double> zone_edges(const std::vector<double>& x, const std::vector<double>& y,
                                     double left_band, double right_band, double hanging_wall_level,
                                     double footwall_level, double threshold) {
  double zone_left = NAN, zone_right = NAN;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (x[k] <= left_band) continue;
    if (std::abs(y[k] - hanging_wall_level) > threshold) {
      zone_left = x[k];
      break;
    }
  }
  for (std::size_t k = x.size(); k-- > 0;) {
    if (x[k] >= right_band) continue;
    if (std::abs(y[k] - footwall_level) > threshold) {
      zone_right = x[k];
      break;
    }
  }
  return {zone_left, zone_right};
}

// Zone width between the edges; 0 if the surface never departs on both sides.
double edge_width(const std::pair<double, double>& e) {
  if (std::isfinite(e.first) && std::isfinite(e.second)) return std::max(0.0, e.second - e.first);
  return 0.0;
}

}  // namespace

double forelimb_dip_deg(const SurfaceProfile& p) {
  const int n = static_cast<int>(p.x.size());
  if (n < 2 * kSlopeHalfBase + 1) return 0.0;
  const std::vector<double> smooth = moving_average(p.y, kSurfaceHalfWindow);
  double steepest = 0;
  for (int k = kSlopeHalfBase; k + kSlopeHalfBase < n; ++k)
    steepest = std::max(steepest, std::abs(local_slope(p, smooth, k)));
  return std::atan(steepest) * kDegPerRad;
}

double forelimb_mean_dip_deg(const SurfaceProfile& p, double footwall_level,
                             double hanging_wall_level) {
  return forelimb_limb(p, footwall_level, hanging_wall_level).dip_deg;
}

LimbDip forelimb_limb(const SurfaceProfile& p, double footwall_level, double hanging_wall_level) {
  if (!std::isfinite(footwall_level))
    throw std::invalid_argument("footwall_level = " + std::to_string(footwall_level) +
                                ": must be finite");
  if (!std::isfinite(hanging_wall_level))
    throw std::invalid_argument("hanging_wall_level = " + std::to_string(hanging_wall_level) +
                                ": must be finite");
  const double relief = hanging_wall_level - footwall_level;
  if (relief == 0)
    throw std::invalid_argument(
        "hanging_wall_level - footwall_level = 0: the structural relief must be non-zero");
  if (p.x.size() != p.y.size())
    throw std::invalid_argument("surface profile = " + std::to_string(p.x.size()) + " x vs " +
                                std::to_string(p.y.size()) + " y values: must match");
  const int n = static_cast<int>(p.x.size());
  if (n < 2 * kSlopeHalfBase + 1) return {};
  const std::vector<double> smooth = moving_average(p.y, kSurfaceHalfWindow);
  // The middle half of the relief; R < 0 (a hanging wall below the footwall) flips the band.
  const double a = footwall_level + 0.25 * relief, b = footwall_level + 0.75 * relief;
  const double lo = std::min(a, b), hi = std::max(a, b);
  auto in_band = [&](int k) { return smooth[k] >= lo && smooth[k] <= hi; };
  int anchor = -1;
  double steepest = -1;
  for (int k = kSlopeHalfBase; k + kSlopeHalfBase < n; ++k) {
    if (!in_band(k)) continue;
    const double s = std::abs(local_slope(p, smooth, k));
    if (s > steepest) steepest = s, anchor = k;
  }
  if (anchor < 0) return {};
  int first = anchor, last = anchor;
  while (first > 0 && in_band(first - 1)) --first;
  while (last + 1 < n && in_band(last + 1)) ++last;
  const int bins = last - first + 1;
  if (bins < 3) return {};
  const std::span<const double> x(p.x), y(p.y);
  const double slope = least_squares_slope(x.subspan(first, bins), y.subspan(first, bins));
  if (std::isnan(slope)) return {};
  return LimbDip{std::atan(std::abs(slope)) * kDegPerRad, p.x[first], p.x[last], bins};
}

SurfaceMeasures measure_surface(const SurfaceProfile& surface, double width,
                                const MeasureOptions& o) {
  SurfaceMeasures m;
  const std::vector<double>& x = surface.x;
  if (x.size() < 10) return m;
  const std::vector<double> y = moving_average(surface.y, kLevelHalfWindow);
  // The outer reference_fraction of the width at each end, but at least half of it on the
  // surface: a side wall that moved in (the hanging-wall wall moves with the block) may have
  // uncovered the model's edge, and a narrow model's band would then hold no bin.
  const double band = o.reference_fraction * width;
  const double left_band = std::max(band, x.front() + 0.5 * band);
  const double right_band = std::min(width - band, x.back() - 0.5 * band);
  std::vector<double> left, right;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (x[k] <= left_band) left.push_back(y[k]);
    if (x[k] >= right_band) right.push_back(y[k]);
  }
  m.hanging_wall_level = median(left);
  m.footwall_level = median(right);
  if (!std::isfinite(m.hanging_wall_level) || !std::isfinite(m.footwall_level)) return m;
  m.zone_width_threshold = edge_width(zone_edges(x, y, left_band, right_band, m.hanging_wall_level,
                                                 m.footwall_level, o.zone_threshold));
  // Relief-relative measures need a relief above the roughness of the smoothed surface.
  const double relief = std::abs(m.hanging_wall_level - m.footwall_level);
  if (!(relief > o.zone_threshold)) return m;
  const auto edges = zone_edges(x, y, left_band, right_band, m.hanging_wall_level, m.footwall_level,
                                o.zone_relief_fraction * relief);
  m.zone_width = edge_width(edges);
  if (edges.second > edges.first) {
    m.hinge_left = edges.first;
    m.hinge_right = edges.second;
    const double drop = profile_at(x, y, m.hinge_left) - profile_at(x, y, m.hinge_right);
    m.chord_dip_deg = std::atan(std::abs(drop) / (m.hinge_right - m.hinge_left)) * kDegPerRad;
  }
  m.limb = forelimb_limb(surface, m.footwall_level, m.hanging_wall_level);
  return m;
}

double hanging_wall_fraction(double hinge_left, double hinge_right, const Eigen::Vector2d& corner,
                             double dip_rad, double height) {
  if (!(hinge_right > hinge_left) || !corner.allFinite() || !std::isfinite(dip_rad) ||
      !std::isfinite(height))
    return NAN;
  const double fault_x = corner.x() + (height - corner.y()) / std::tan(dip_rad);
  return std::clamp((fault_x - hinge_left) / (hinge_right - hinge_left), 0.0, 1.0);
}

}  // namespace tridem::dem
