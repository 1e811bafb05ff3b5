// The incremental displacement ("velocity") field of a window: gridded means and the hanging-wall
// boundary of the deforming zone (dem/measures.hpp; docs/sweep.md).
#include <algorithm>
#include <stdexcept>
#include <string>

#include "dem/measures.hpp"
#include "units.hpp"

namespace tridem::dem {

GriddedField grid_displacement(const Eigen::Matrix2Xd& pos, const Eigen::Matrix2Xd& disp, double dx) {
  if (!(dx > 0)) throw std::invalid_argument("dx = " + std::to_string(dx) + ": must be > 0");
  if (pos.cols() != disp.cols() || pos.cols() == 0)
    throw std::invalid_argument("grid_displacement = " + std::to_string(pos.cols()) + " positions / " +
                                std::to_string(disp.cols()) + " displacements: need equal, > 0");
  GriddedField f;
  f.dx = dx;
  f.x0 = std::floor(pos.row(0).minCoeff() / dx) * dx;
  f.y0 = std::floor(pos.row(1).minCoeff() / dx) * dx;
  f.nx = static_cast<int>(std::floor((pos.row(0).maxCoeff() - f.x0) / dx)) + 1;
  f.ny = static_cast<int>(std::floor((pos.row(1).maxCoeff() - f.y0) / dx)) + 1;
  f.ux = Eigen::MatrixXd::Zero(f.ny, f.nx);
  f.uy = Eigen::MatrixXd::Zero(f.ny, f.nx);
  f.count = Eigen::MatrixXi::Zero(f.ny, f.nx);
  for (Eigen::Index i = 0; i < pos.cols(); ++i) {
    const int c = std::clamp(static_cast<int>((pos(0, i) - f.x0) / dx), 0, f.nx - 1);
    const int r = std::clamp(static_cast<int>((pos(1, i) - f.y0) / dx), 0, f.ny - 1);
    f.ux(r, c) += disp(0, i);
    f.uy(r, c) += disp(1, i);
    ++f.count(r, c);
  }
  for (int r = 0; r < f.ny; ++r)
    for (int c = 0; c < f.nx; ++c)
      if (f.count(r, c) > 0) {
        f.ux(r, c) /= f.count(r, c);
        f.uy(r, c) /= f.count(r, c);
      }
  return f;
}

HangingWallBoundary hanging_wall_boundary(const Eigen::Matrix2Xd& start_position, double start_slip,
                                          const Eigen::Matrix2Xd& disp, double increment,
                                          const std::vector<std::int8_t>& kind, const Geometry& geo,
                                          const MeasureOptions& o) {
  HangingWallBoundary v;
  if (disp.cols() != start_position.cols() || !(increment > 0)) return v;
  const Eigen::Vector2d up_dip = geo.up_dip();
  const Eigen::Vector2d corner = Eigen::Vector2d(geo.tip_x, geo.tip_y) + start_slip * up_dip;
  std::vector<Eigen::Index> free;
  for (Eigen::Index i = 0; i < disp.cols(); ++i)
    if (static_cast<std::size_t>(i) < kind.size() && kind[static_cast<std::size_t>(i)] == 0) free.push_back(i);
  if (free.size() < 10) return v;
  Eigen::Matrix2Xd pos(2, static_cast<Eigen::Index>(free.size())), frac(2, static_cast<Eigen::Index>(free.size()));
  for (std::size_t k = 0; k < free.size(); ++k) {
    pos.col(static_cast<Eigen::Index>(k)) = start_position.col(free[k]);
    frac.col(static_cast<Eigen::Index>(k)) << disp.col(free[k]).dot(up_dip) / increment, 0.0;
  }
  const GriddedField g = grid_displacement(pos, frac, o.transition_cell);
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
  v.rows = static_cast<int>(xs.size());
  if (xs.size() < 3) return v;
  const double dxdy = least_squares_slope(ys, xs);  // the boundary moves dxdy to the right per unit of height
  if (!std::isfinite(dxdy)) return v;
  v.dip_deg = std::atan2(1.0, std::abs(dxdy)) * kDegPerRad;
  // Rising to the left means dipping to the right: against the fault, which dips left.
  v.antithetic = dxdy < 0;
  return v;
}

}  // namespace tridem::dem
