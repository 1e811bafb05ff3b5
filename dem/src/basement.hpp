#pragma once
// Rigid basement blocks and side walls (docs/ARCHITECTURE.md, Conventions: X right, Y up, the fault
// rising to the right through the tip, hanging wall on the left moving by the signed slip s (cos d,
// sin d): up-dip when s > 0 (reverse), down-dip when s < 0 (normal)). Internal to dem/src; the
// outlines and heights of the public API are in basement.cpp.
#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "dem/force_law.hpp"
#include "state.hpp"

namespace tridem::dem {

struct Segment {
  Eigen::Vector2d a, b;
  bool include_end = true;
};
inline constexpr int kWallSegments = 5;  // most segments wall_segments returns

// Basement surfaces and side walls at signed slip s: footwall top, hanging-wall top, exposed
// fault face (when s != 0: the hanging wall's face above the footwall top when s > 0, the
// footwall's face above the hanging-wall top when s < 0; both lie on the fault line between the
// tip and the moved tip), left side wall (moves with the hanging wall), right side wall (fixed).
// Returns the number written to `out`.
int wall_segments(const Geometry& g, double s, double wall_height, Segment out[kWallSegments]);

// The walls at the state's step; none when SetupOptions::walls is off.
int segments_now(const Simulation::State& s, Segment out[kWallSegments]);

// Height of the side walls: far above the cover [length].
inline double wall_height(const Simulation::State& s) {
  return 10.0 * s.thickness + 100.0;
}

// Closest point of segment to p; returns false when the closest point is an excluded end.
inline bool closest_on_segment(const Segment& sg, double px, double py, double& qx, double& qy) {
  const double ex = sg.b.x() - sg.a.x(), ey = sg.b.y() - sg.a.y();
  const double len2 = ex * ex + ey * ey;
  double t = len2 > 0 ? ((px - sg.a.x()) * ex + (py - sg.a.y()) * ey) / len2 : 0.0;
  if (t >= 1.0) {
    if (!sg.include_end) return false;
    t = 1.0;
  }
  if (t < 0.0) t = 0.0;
  qx = sg.a.x() + t * ex;
  qy = sg.a.y() + t * ey;
  return true;
}

// Force of the walls on a disc of radius ri at (xi, yi): a wall acts as a contact (pair_law,
// repulsion only) whose equilibrium separation is the disc's radius, along the normal:
// K (r_i - d) at distance d < r_i.
inline Eigen::Vector2d wall_force(double xi, double yi, double ri, double K, const Segment* seg,
                                  int nseg) {
  double fx = 0, fy = 0;
  for (int w = 0; w < nseg; ++w) {
    double qx, qy;
    if (!closest_on_segment(seg[w], xi, yi, qx, qy)) continue;
    const double dx = xi - qx, dy = yi - qy, d = std::sqrt(dx * dx + dy * dy);
    if (d < ri && d > 0) {
      const double f = -pair_law(d, ri, std::numeric_limits<double>::infinity(), K, 0.0).force / d;
      fx += f * dx;
      fy += f * dy;
    }
  }
  return Eigen::Vector2d(fx, fy);
}

}  // namespace tridem::dem
