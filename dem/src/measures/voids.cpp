// Cavities, overhangs and scarps of the cover, seen along vertical lines (dem/measures.hpp
// surface_voids; docs/sweep.md "Overhangs and scarps"). The top-surface profile (surface.cpp)
// keeps the highest disc point of each bin, so it cannot see a void under the cover: here every
// line keeps the whole column of disc chords.
#include <algorithm>
#include <limits>
#include <unordered_map>
#include <utility>

#include "dem/measures.hpp"
#include "units.hpp"

namespace tridem::dem {

namespace {

using Chord = std::pair<double, double>;  // [lo, hi] of one disc on one line

double point_segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                              const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// Discs binned in square cells of side `cell` for the clearance queries.
class DiscCells {
 public:
  DiscCells(const Eigen::Matrix2Xd& pos, const std::vector<Eigen::Index>& discs, double cell)
      : pos_(pos), cell_(cell) {
    for (Eigen::Index i : discs) cells_[key(index(pos(0, i)), index(pos(1, i)))].push_back(i);
  }
  // Distance from p to the nearest disc surface, |p - c| - r, or `cap` when none is nearer
  // (exact below cap when cap + r_max <= cell).
  double clearance(const Eigen::Vector2d& p, const Eigen::VectorXd& radius, double cap) const {
    double best = cap;
    const long cx = index(p.x()), cy = index(p.y());
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy) {
        const auto it = cells_.find(key(cx + dx, cy + dy));
        if (it == cells_.end()) continue;
        for (Eigen::Index i : it->second)
          best = std::min(best, (p - pos_.col(i)).norm() - radius[i]);
      }
    return best;
  }

 private:
  // Clamped before the conversion: a disc thrown far out by a blow-up stays in an edge cell.
  long index(double v) const {
    return static_cast<long>(std::floor(std::clamp(v / cell_, -1e9, 1e9)));
  }
  static long long key(long a, long b) {
    return (static_cast<long long>(a) << 32) ^ (b & 0xffffffffLL);
  }
  const Eigen::Matrix2Xd& pos_;
  double cell_;
  std::unordered_map<long long, std::vector<Eigen::Index>> cells_;
};

// Mean of the finite entries within half_window of each finite entry (NaN stays NaN).
std::vector<double> nan_moving_average(const std::vector<double>& y, int half_window) {
  const int n = static_cast<int>(y.size());
  std::vector<double> out(y.size(), NAN);
  for (int k = 0; k < n; ++k) {
    if (!std::isfinite(y[k])) continue;
    double s = 0;
    int c = 0;
    for (int q = std::max(0, k - half_window); q <= std::min(n - 1, k + half_window); ++q)
      if (std::isfinite(y[q])) s += y[q], ++c;
    out[k] = s / c;
  }
  return out;
}

}  // namespace

double basement_top_at(const Geometry& g, double slip, double x) {
  const double c = std::cos(g.fault_dip_rad), sn = std::sin(g.fault_dip_rad);
  // The footwall in this line: below the fault line left of the tip, its flat top right of it.
  double footwall = g.basement_top_y;
  if (x < g.tip_x)
    footwall = c > 0 ? std::min(g.basement_top_y, g.tip_y + (x - g.tip_x) * sn / c)
                     : -std::numeric_limits<double>::infinity();
  const double moved_tip_x = g.tip_x + slip * c;
  if (x >= moved_tip_x) return footwall;
  return std::max(g.basement_top_y + slip * sn, footwall);  // the hanging-wall block is here
}

SurfaceVoids surface_voids(const Eigen::Matrix2Xd& pos, const Eigen::VectorXd& radius,
                           const Geometry& g, double slip, const MeasureOptions& o) {
  SurfaceVoids v;
  std::vector<Eigen::Index> discs;
  double r_min = INFINITY, r_max = 0;
  for (Eigen::Index i = 0; i < pos.cols() && i < radius.size(); ++i) {
    if (!std::isfinite(pos(0, i)) || !std::isfinite(pos(1, i)) || !(radius[i] > 0)) continue;
    discs.push_back(i);  // a growth disc not yet deposited has NaN coordinates
    r_min = std::min(r_min, radius[i]);
    r_max = std::max(r_max, radius[i]);
  }
  if (discs.empty() || !(o.void_column_fraction > 0)) return v;
  const double h = o.void_column_fraction * r_min;
  v.spacing = h;
  v.grain_radius = r_max;

  // The side walls: the left one moves with the hanging-wall block (dem/src/basement.cpp).
  const double c = std::cos(g.fault_dip_rad), sn = std::sin(g.fault_dip_rad);
  const double left_wall = slip * c, right_wall = g.width;
  const double x0 = std::min(0.0, left_wall);
  const int n = std::max(0, static_cast<int>(std::ceil((right_wall - x0) / h)));
  auto line_x = [&](int j) { return x0 + (j + 0.5) * h; };
  const double margin = o.void_wall_margin * r_max;

  std::vector<std::vector<Chord>> lines(static_cast<std::size_t>(n));
  for (Eigen::Index i : discs) {
    const double xi = pos(0, i), yi = pos(1, i), ri = radius[i];
    const int lo = static_cast<int>(std::clamp(std::ceil((xi - ri - x0) / h - 0.5), 0.0, 1.0 * n));
    const int hi =
        static_cast<int>(std::clamp(std::floor((xi + ri - x0) / h - 0.5), -1.0, n - 1.0));
    for (int j = lo; j <= hi; ++j) {
      const double u = line_x(j) - xi, half = std::sqrt(std::max(0.0, ri * ri - u * u));
      lines[static_cast<std::size_t>(j)].emplace_back(yi - half, yi + half);
    }
  }

  // Clearance of a point: to the nearest disc, side wall or basement surface, capped at 2 r_max.
  const double cap = 2.0 * r_max;
  const DiscCells cells(pos, discs, cap + r_max);
  const Eigen::Vector2d tip(g.tip_x, g.tip_y), moved = tip + slip * Eigen::Vector2d(c, sn);
  const Eigen::Vector2d hw_left(left_wall, g.basement_top_y + slip * sn);
  const Eigen::Vector2d fw_right(g.width, g.basement_top_y);
  auto clearance = [&](const Eigen::Vector2d& p) {
    double d = std::min({cells.clearance(p, radius, cap), p.x() - left_wall, right_wall - p.x()});
    d = std::min({d, point_segment_distance(p, hw_left, moved),
                  point_segment_distance(p, tip, moved), point_segment_distance(p, tip, fw_right)});
    return d;
  };
  const double threshold = o.overhang_clearance * r_max;

  std::vector<double> top(static_cast<std::size_t>(n), NAN);
  double tallest = 0, widest_clearance = 0;
  for (int j = 0; j < n; ++j) {
    const double x = line_x(j);
    if (x < left_wall + margin || x > right_wall - margin) continue;
    std::vector<Chord>& chords = lines[static_cast<std::size_t>(j)];
    const double floor_y = basement_top_at(g, slip, x);
    std::erase_if(chords, [&](const Chord& ch) { return !(ch.second > floor_y); });
    if (chords.empty()) continue;
    std::sort(chords.begin(), chords.end());
    ++v.lines;
    double reach = chords.front().second, line_clearance = 0;
    for (std::size_t k = 1; k < chords.size(); ++k) {
      const auto [lo, hi] = chords[k];
      if (lo > reach) {
        const double gap = lo - reach;
        if (gap > tallest) tallest = gap, v.max_void_x = x, v.max_void_y = 0.5 * (lo + reach);
        // A point in the gap is at most gap / 2 from a chord end: search only where that could
        // make the line an overhang line or beat the widest clearance found (samples h apart: the
        // clearance is 1-Lipschitz, so the sampled maximum is within h / 2 of the true one).
        const double bound = 0.5 * gap;
        if (bound > line_clearance &&
            ((bound >= threshold && line_clearance < threshold) || bound > widest_clearance)) {
          const int samples = std::max(1, static_cast<int>(std::ceil(gap / h)));
          for (int s = 0; s < samples; ++s) {
            const double y = reach + (s + 0.5) * gap / samples;
            line_clearance = std::max(line_clearance, clearance(Eigen::Vector2d(x, y)));
          }
        }
      }
      reach = std::max(reach, hi);
    }
    top[static_cast<std::size_t>(j)] = reach;
    widest_clearance = std::max(widest_clearance, line_clearance);
    if (line_clearance >= threshold) {
      ++v.overhang_lines;
      if (!std::isfinite(v.overhang_x_first)) v.overhang_x_first = x;
      v.overhang_x_last = x;
    }
  }
  if (v.lines == 0) return v;
  v.max_void_height = tallest;
  v.max_void_clearance = widest_clearance;
  v.overhang_width = v.overhang_lines * h;

  const std::vector<double> smooth =
      nan_moving_average(top, static_cast<int>(std::lround(r_max / h)));
  const int chord = static_cast<int>(std::lround(o.scarp_window / h));
  double steepest = -1;
  for (int j = 0; chord > 0 && j + chord < n; ++j) {
    const double a = smooth[static_cast<std::size_t>(j)],
                 b = smooth[static_cast<std::size_t>(j + chord)];
    if (!std::isfinite(a) || !std::isfinite(b)) continue;
    if (std::abs(b - a) > steepest) {
      steepest = std::abs(b - a);
      v.scarp_rise = b - a;
      v.scarp_x = 0.5 * (line_x(j) + line_x(j + chord));
    }
  }
  if (steepest >= 0) v.scarp_dip_deg = std::atan(steepest / (chord * h)) * kDegPerRad;
  return v;
}

}  // namespace tridem::dem
