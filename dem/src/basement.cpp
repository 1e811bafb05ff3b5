// Rigid basement geometry: the walls the discs feel and the blocks' outlines and heights that
// plots and tests read (DESIGN section 3 conventions).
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
  // The moved tip is a convex corner shared with the hanging-wall top: count it once.
  if (s > 0) out[k++] = {tip, moved, false};
  out[k++] = {hw_left, hw_left + Vec2(0.0, wall_height), true};
  out[k++] = {Vec2(g.width, g.basement_top_y), Vec2(g.width, g.basement_top_y + wall_height), true};
  return k;
}

int segments_now(const Simulation::State& s, Segment out[kWallSegments]) {
  return s.opt.walls ? wall_segments(s.geo, s.step * s.p.slip_per_step, wall_height(s), out) : 0;
}

double Simulation::basement_depth() const { return std::max(10.0, 0.25 * s_->thickness); }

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
  // The block left of the fault, translated up-dip by the slip; below, it is drawn down to
  // y = -depth along the fault line (which passes through (tip_x - run, -depth) for any slip).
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
  if (fy > 0) {
    // hanging-wall side: the block's top is at y = s sin(dip) up to the moved tip (fx <= s)
    if (fx <= s) return p.y() - (g.basement_top_y + s * sn);
    return std::hypot(fx - s, fy);   // above/beyond the moved tip, outside the block
  }
  // footwall side: footwall top at y = 0, exposed hanging-wall fault face for 0 < fx < s
  const double above_fw = p.y() - g.basement_top_y;
  if (fx > 0 && fx < s) return std::min(above_fw, -fy);
  return above_fw;
}

}  // namespace tridem::dem
