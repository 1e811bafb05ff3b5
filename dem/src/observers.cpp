#include "dem/observers.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tridem::dem {

FaultTipTracker::FaultTipTracker(const Simulation& sim)
    : band_(sim.params().tip_band), link_(sim.params().tip_link) {}

TipSample FaultTipTracker::sample(const Simulation& sim) {
  const Geometry& g = sim.geometry();
  const double c = std::cos(g.fault_dip_rad), sn = std::sin(g.fault_dip_rad), s = sim.slip();
  // Root: the basement corner on the fault (the moved hanging-wall tip; normal: the footwall's).
  const Eigen::Vector2d corner = g.fault_corner(s);
  const double tx = corner.x(), ty = corner.y();
  std::vector<double> along;  // fault-parallel coordinate of broken-bond midpoints in the band
  for (int k : sim.broken_bonds()) {  // every tip_every steps: no copy of all positions and bonds
    const auto [i, j] = sim.bond(k);
    const Eigen::Vector2d xi = sim.position(i), xj = sim.position(j);
    const double mx = 0.5 * (xi.x() + xj.x()) - tx;
    const double my = 0.5 * (xi.y() + xj.y()) - ty;
    const double fx = mx * c + my * sn, fy = -mx * sn + my * c;
    if (std::abs(fy) < band_ && fx > -link_) along.push_back(fx);
  }
  std::sort(along.begin(), along.end());
  // The chain grows upward from the root while gaps stay <= link. The welded layer (no bonds
  // between welded discs) spans the first weld_distance / sin(dip) of the fault line above the
  // tip, so the first link may start from its top.
  const double root = sim.params().weld_distance / std::max(sn, 1e-6);
  double reach = 0;
  for (double fx : along) {
    if (fx > std::max(reach, root) + link_) break;
    reach = std::max(reach, fx);
  }
  return TipSample{sim.step(), s, tx + reach * c, ty + reach * sn};
}

SurfaceProfile surface_profile(const Simulation& sim, double dx) {
  SurfaceProfile full = surface_profile(sim.positions(), sim.radii(), sim.geometry().width, dx);
  // Next to a side wall the top is ill-defined (the left wall moves right with the hanging wall
  // and uncovers bins spanned only by deeper discs): drop bins within one disc diameter.
  const Geometry& g = sim.geometry();
  const double left = sim.slip() * std::cos(g.fault_dip_rad) + 2 * sim.params().max_radius();
  const double right = g.width - 2 * sim.params().max_radius();
  SurfaceProfile out;
  for (std::size_t k = 0; k < full.x.size(); ++k)
    if (full.x[k] >= left && full.x[k] <= right) {
      out.x.push_back(full.x[k]);
      out.y.push_back(full.y[k]);
    }
  return out;
}

Eigen::Matrix2Xd displacement(const Eigen::Matrix2Xd& a, const Eigen::Matrix2Xd& b) {
  if (a.cols() != b.cols())
    throw std::invalid_argument("displacement = " + std::to_string(a.cols()) + " vs " +
                                std::to_string(b.cols()) + " columns: must match");
  return b - a;
}

}  // namespace tridem::dem
