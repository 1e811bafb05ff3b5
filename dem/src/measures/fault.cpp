// The fault in the cover: propagation of the tracked tip and of the broken-bond front, the
// fault's angle, the main fault of the front cluster and the localisation of the broken bonds
// about it (dem/measures.hpp; docs/sweep.md).
#include <algorithm>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "dem/measures.hpp"
#include "units.hpp"

namespace tridem::dem {

namespace {

// Top of the cover above x when no surface of that step is stored: the lower of the initial and
// the final surface.
double lower_surface_at(const SurfaceProfile& initial, const SurfaceProfile& final, double x) {
  return std::min(profile_at(initial.x, initial.y, x), profile_at(final.x, final.y, x));
}

// Angle [deg] of the localised fault in the cover: see TipPropagation::fault_angle_deg.
double fault_angle_deg(const Eigen::Matrix2Xd& position, const Bonds& bonds,
                       const Eigen::Vector2d& corner, double reach, double dip_rad) {
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  int used = 0;
  for (std::size_t k = 0; k < bonds.break_step.size(); ++k) {
    if (bonds.break_step[k] < 0) continue;
    const Eigen::Vector2d mid = 0.5 * (position.col(bonds.i[k]) + position.col(bonds.j[k]));
    const Eigen::Vector2d r = mid - corner;
    const double len = r.norm();
    if (len < 0.5 || len > reach + 1.0 || r.y() <= 0) continue;
    const double angle = std::atan2(r.y(), r.x());
    if (std::abs(angle - dip_rad) > 40.0 / kDegPerRad) continue;
    scatter += r * r.transpose();
    ++used;
  }
  if (used < 5) return NAN;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
  Eigen::Vector2d axis = eig.eigenvectors().col(1);
  if (axis.y() < 0) axis = -axis;
  return std::atan2(axis.y(), axis.x()) * kDegPerRad;
}

}  // namespace

TipPropagation tip_propagation(const TipTrackView& tip, const Geometry& g,
                               const SurfaceProfile& initial_surface,
                               const SurfaceProfile& final_surface,
                               const Eigen::Matrix2Xd* final_position, const Bonds& bonds,
                               const MeasureOptions& o) {
  TipPropagation m;
  const Eigen::Vector2d up = g.up_dip();
  const Eigen::Vector2d tip0(g.tip_x, g.tip_y);
  std::vector<double> s, dist;
  for (std::size_t k = 0; k < tip.slip.size(); ++k) {
    if (!(std::abs(tip.slip[k]) > 0)) continue;
    const double x = tip.x[k], y = tip.y[k];
    // "In the cover": below both the initial and the final surface by the margin.
    if (!(y < lower_surface_at(initial_surface, final_surface, x) - o.breach_margin)) continue;
    s.push_back(std::abs(tip.slip[k]));
    dist.push_back((Eigen::Vector2d(x, y) - tip0).dot(up));
  }
  m.samples = static_cast<int>(s.size());
  if (s.size() >= 3) m.ps = least_squares_slope(s, dist);
  if (tip.x.empty()) return m;
  m.final_x = tip.x.back();
  m.final_y = tip.y.back();
  const Eigen::Vector2d corner = g.fault_corner(tip.slip.back());
  const double surface_above = profile_at(final_surface.x, final_surface.y, m.final_x);
  if (surface_above - corner.y() > 0)
    m.height_fraction = (m.final_y - corner.y()) / (surface_above - corner.y());
  m.breached = m.final_y >= surface_above - o.breach_margin;
  const double reach = (Eigen::Vector2d(m.final_x, m.final_y) - corner).norm();
  if (reach < 1.0 || final_position == nullptr) return m;
  m.fault_angle_deg = fault_angle_deg(*final_position, bonds, corner, reach, g.fault_dip_rad);
  return m;
}

FaultFront fault_front(const Eigen::Matrix2Xd& midpoints, const Eigen::Vector2d& corner,
                       const Eigen::Vector2d& up_dip, double link) {
  if (!(link > 0))
    throw std::invalid_argument("front link = " + std::to_string(link) + ": must be > 0");
  const Eigen::Index n = midpoints.cols();
  const double link2 = link * link;
  std::vector<char> member(static_cast<std::size_t>(n), 0);
  std::vector<Eigen::Index> queue;
  for (Eigen::Index k = 0; k < n; ++k)
    if ((midpoints.col(k) - corner).squaredNorm() <= link2)
      member[static_cast<std::size_t>(k)] = 1, queue.push_back(k);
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
  front.members = queue;
  double best = -INFINITY;
  for (Eigen::Index k : queue) {
    const double along = (midpoints.col(k) - corner).dot(up_dip);
    if (along > best) best = along, front.point = midpoints.col(k);
  }
  return front;
}

FaultSegment principal_segment(const Eigen::Matrix2Xd& points,
                               std::span<const Eigen::Index> members) {
  FaultSegment seg;
  if (members.size() < 3) return seg;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (Eigen::Index k : members) centroid += points.col(k);
  centroid /= static_cast<double>(members.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (Eigen::Index k : members)
    scatter += (points.col(k) - centroid) * (points.col(k) - centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
  if (!(eig.eigenvalues()[1] > 0)) return seg;
  Eigen::Vector2d axis = eig.eigenvectors().col(1);
  if (axis.y() < 0) axis = -axis;
  double lo = INFINITY, hi = -INFINITY;
  for (Eigen::Index k : members) {
    const double t = (points.col(k) - centroid).dot(axis);
    lo = std::min(lo, t), hi = std::max(hi, t);
  }
  seg.a = centroid + lo * axis;
  seg.b = centroid + hi * axis;
  return seg;
}

double segment_angle_deg(const FaultSegment& s) {
  if (!s.valid()) return NAN;
  const Eigen::Vector2d d = s.b - s.a;
  return std::atan2(d.y(), d.x()) * kDegPerRad;
}

double localisation_index(const Eigen::Matrix2Xd& points, const FaultSegment& s, double distance) {
  if (points.cols() == 0 || !s.valid()) return NAN;
  const Eigen::Vector2d d = s.b - s.a;
  const double len2 = d.squaredNorm();
  Eigen::Index near = 0;
  for (Eigen::Index k = 0; k < points.cols(); ++k) {
    const double t = std::clamp((points.col(k) - s.a).dot(d) / len2, 0.0, 1.0);
    near += (points.col(k) - (s.a + t * d)).norm() <= distance;
  }
  return static_cast<double>(near) / static_cast<double>(points.cols());
}

Eigen::Matrix2Xd broken_bond_midpoints(const Eigen::Matrix2Xd& position, long step,
                                       const Bonds& bonds) {
  const Eigen::Index n = position.cols();
  std::vector<std::size_t> broken;
  for (std::size_t k = 0; k < bonds.break_step.size(); ++k)
    if (bonds.break_step[k] >= 0 && bonds.break_step[k] <= step) broken.push_back(k);
  Eigen::Matrix2Xd mid(2, static_cast<Eigen::Index>(broken.size()));
  for (std::size_t c = 0; c < broken.size(); ++c) {
    const std::size_t k = broken[c];
    if (k >= bonds.i.size() || k >= bonds.j.size())
      throw std::invalid_argument("bonds = " + std::to_string(bonds.i.size()) +
                                  " pairs: fewer than the " +
                                  std::to_string(bonds.break_step.size()) + " break steps");
    const int i = bonds.i[k], j = bonds.j[k];
    if (i < 0 || j < 0 || i >= n || j >= n)
      throw std::invalid_argument("bond " + std::to_string(k) + " = (" + std::to_string(i) + ", " +
                                  std::to_string(j) + "): particle index outside the frame's " +
                                  std::to_string(n) + " positions");
    mid.col(static_cast<Eigen::Index>(c)) = 0.5 * (position.col(i) + position.col(j));
  }
  return mid;
}

FrontPropagation front_propagation(const std::vector<FrameView>& frames, const Bonds& bonds,
                                   const Geometry& g, const SurfaceProfile& initial_surface,
                                   const SurfaceProfile& final_surface, const MeasureOptions& o) {
  FrontPropagation m;
  if (frames.empty()) return m;
  double rest_sum = 0;
  for (double r : bonds.rest_length) rest_sum += r;
  if (bonds.rest_length.empty() || !(rest_sum > 0)) return m;
  const double mean_rest = rest_sum / static_cast<double>(bonds.rest_length.size());
  m.link = o.front_link_factor * mean_rest;
  const Eigen::Vector2d up = g.up_dip();
  const Eigen::Vector2d tip0(g.tip_x, g.tip_y);
  std::vector<double> s, dist;
  for (const FrameView& frame : frames) {
    if (!(std::abs(frame.slip) > 0)) continue;
    const Eigen::Vector2d corner = g.fault_corner(frame.slip);
    const Eigen::Matrix2Xd midpoints = broken_bond_midpoints(*frame.position, frame.step, bonds);
    const FaultFront f = fault_front(midpoints, corner, up, m.link);
    FrontSample sample;
    sample.step = frame.step;
    sample.slip = frame.slip;
    sample.x = f.point.x();
    sample.y = f.point.y();
    sample.up_dip_distance = (f.point - tip0).dot(up);
    sample.bonds = f.bonds;
    sample.broken = static_cast<int>(midpoints.cols());
    sample.main_fault = principal_segment(midpoints, f.members);
    sample.localisation =
        localisation_index(midpoints, sample.main_fault, o.localisation_factor * mean_rest);
    const double top = frame.surface != nullptr
                           ? profile_at(frame.surface->x, frame.surface->y, sample.x)
                           : lower_surface_at(initial_surface, final_surface, sample.x);
    sample.in_cover = sample.y < top - o.breach_margin;
    // A front that is only the corner says nothing about propagation (its distance grows as the
    // slip by construction), so such frames stay out of the slope.
    if (sample.bonds > 0 && sample.in_cover) {
      s.push_back(std::abs(sample.slip));
      dist.push_back(sample.up_dip_distance);
    }
    m.fronts.push_back(sample);
  }
  m.samples = static_cast<int>(s.size());
  if (s.size() >= 3) m.ps = least_squares_slope(s, dist);
  if (m.fronts.empty()) return m;
  const FrontSample& last = m.fronts.back();
  const double corner_y = g.fault_corner(last.slip).y();
  const double surface_above = profile_at(final_surface.x, final_surface.y, last.x);
  if (surface_above - corner_y > 0)
    m.height_fraction = (last.y - corner_y) / (surface_above - corner_y);
  m.breached = last.y >= surface_above - o.breach_margin;
  m.depth = surface_above - last.y;
  return m;
}

}  // namespace tridem::dem
