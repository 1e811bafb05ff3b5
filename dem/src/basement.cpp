// Rigid basement geometry: the walls the discs feel and the blocks' outlines and heights that
// plots and tests read (the conventions of docs/ARCHITECTURE.md).
#include "basement.hpp"

#include <algorithm>

namespace tridem::dem {

using Vec2 = Eigen::Vector2d;

int wall_segments(const Geometry& g, double s, double wall_height, Segment out[kWallSegments]) {
  const Vec2 moved_by = s * g.up_dip();
  const Vec2 tip(g.tip_x, g.tip_y);
  const Vec2 moved = tip + moved_by;
  const Vec2 hw_left = Vec2(0.0, g.basement_top_y) + moved_by;
  int k = 0;
  out[k++] = {tip, Vec2(g.width, g.basement_top_y), true};
  out[k++] = {hw_left, moved, true};
  // The convex corner is shared with a top and counted once, by the top: reverse, the moved tip
  // (hanging-wall top); normal, the tip (footwall top). A segment's start is always included.
  if (s > 0) out[k++] = {tip, moved, false};
  if (s < 0) out[k++] = {moved, tip, false};
  out[k++] = {hw_left, hw_left + Vec2(0.0, wall_height), true};
  out[k++] = {Vec2(g.width, g.basement_top_y), Vec2(g.width, g.basement_top_y + wall_height), true};
  return k;
}

int segments_now(const Simulation::State& s, Segment out[kWallSegments]) {
  return s.opt.walls ? wall_segments(s.geo, slip_at(s, s.step), wall_height(s), out) : 0;
}

double Simulation::basement_depth() const {
  const double depth = std::max(10.0, 0.25 * s_->thickness);
  if (s_->p.sense == Sense::reverse) return depth;
  // normal: as far below the hanging-wall top at the run's last step, steps x slip_per_step
  // sin(dip) down
  return depth + s_->p.steps * s_->p.slip_per_step * std::sin(s_->geo.fault_dip_rad);
}

std::vector<Eigen::Vector2d> Simulation::footwall_outline() const {
  const Geometry& g = s_->geo;
  const double depth = basement_depth();
  const double run = (g.tip_y - (g.basement_top_y - depth)) / std::tan(g.fault_dip_rad);
  return {Vec2(g.tip_x - run, g.basement_top_y - depth), Vec2(g.width, g.basement_top_y - depth),
          Vec2(g.width, g.basement_top_y), Vec2(g.tip_x, g.tip_y)};
}

std::vector<Eigen::Vector2d> Simulation::hanging_wall_outline() const {
  const Geometry& g = s_->geo;
  const double depth = basement_depth();
  const double run = (g.tip_y - (g.basement_top_y - depth)) / std::tan(g.fault_dip_rad);
  // The block left of the fault, translated along the fault by the signed slip; below, it is drawn
  // down to y = -depth along the fault line (which passes through (tip_x - run, -depth) for any
  // slip).
  const Vec2 off = slip() * g.up_dip();
  return {Vec2(off.x(), g.basement_top_y - depth), Vec2(g.tip_x - run, g.basement_top_y - depth),
          Vec2(g.tip_x, g.tip_y) + off, Vec2(0.0, g.basement_top_y) + off};
}

double Simulation::height_above_basement(const Eigen::Vector2d& p) const {
  const Geometry& g = s_->geo;
  const double c = std::cos(g.fault_dip_rad), sn = std::sin(g.fault_dip_rad), s = slip();
  // Fault-normal coordinate: > 0 on the hanging-wall side of the (fixed) fault line.
  const double fy = -(p.x() - g.tip_x) * sn + (p.y() - g.tip_y) * c;
  const double fx = (p.x() - g.tip_x) * c + (p.y() - g.tip_y) * sn;
  if (s < 0) {
    // normal: the hanging-wall top dropped to y = s sin(dip) up to the moved tip (fx = s); the
    // footwall's face is exposed for s < fx < 0, its top and corner stay
    const double above_hw = p.y() - (g.basement_top_y + s * sn);
    if (fy <= 0) return p.y() - g.basement_top_y;
    if (fx <= s) return above_hw;
    if (fx < 0) return std::min(above_hw, fy);
    return p.x() >= g.tip_x ? p.y() - g.basement_top_y
                            : std::hypot(p.x() - g.tip_x, p.y() - g.tip_y);
  }
  if (fy > 0) {
    // hanging-wall side: the block's top is at y = s sin(dip) up to the moved tip (fx <= s)
    if (fx <= s) return p.y() - (g.basement_top_y + s * sn);
    return std::hypot(fx - s, fy);  // above/beyond the moved tip, outside the block
  }
  // footwall side: footwall top at y = 0, exposed hanging-wall fault face for 0 < fx < s
  const double above_fw = p.y() - g.basement_top_y;
  if (fx > 0 && fx < s) return std::min(above_fw, -fy);
  return above_fw;
}

}  // namespace tridem::dem
