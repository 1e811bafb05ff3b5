// The incremental displacement ("velocity") field of a window: gridded means, the hanging-wall
// boundary of the deforming zone and the zone's shape (dem/measures.hpp; docs/sweep.md).
#include <algorithm>
#include <stdexcept>
#include <string>

#include "dem/measures.hpp"
#include "units.hpp"

namespace tridem::dem {

GriddedField grid_displacement(const Eigen::Matrix2Xd& pos, const Eigen::Matrix2Xd& disp,
                               double dx) {
  if (!(dx > 0)) throw std::invalid_argument("dx = " + std::to_string(dx) + ": must be > 0");
  if (pos.cols() != disp.cols() || pos.cols() == 0)
    throw std::invalid_argument("grid_displacement = " + std::to_string(pos.cols()) +
                                " positions / " + std::to_string(disp.cols()) +
                                " displacements: need equal, > 0");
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

namespace {

// The fault-parallel displacement of the free discs over a window as a fraction of the slip
// increment, averaged on transition_cell cells at the window-start positions; `vector` holds the
// cells' mean displacement itself. Empty (nx = 0) when the inputs cannot be measured.
struct TransitionGrid {
  GriddedField fraction, vector;
  Eigen::Matrix2Xd position, displacement;  // the free discs
  Eigen::Vector2d corner =
      Eigen::Vector2d::Constant(NAN);  // Geometry::fault_corner at the window start
};

TransitionGrid transition_grid(const Eigen::Matrix2Xd& start_position, double start_slip,
                               const Eigen::Matrix2Xd& disp, double increment,
                               const std::vector<std::int8_t>& kind, const Geometry& geo,
                               const MeasureOptions& o) {
  TransitionGrid t;
  t.fraction.nx = 0;
  if (disp.cols() != start_position.cols() || !(std::abs(increment) > 0)) return t;
  const Eigen::Vector2d up_dip = geo.up_dip();
  t.corner = geo.fault_corner(start_slip);
  std::vector<Eigen::Index> free;
  for (Eigen::Index i = 0; i < disp.cols(); ++i)
    if (static_cast<std::size_t>(i) < kind.size() && kind[static_cast<std::size_t>(i)] == 0)
      free.push_back(i);
  if (free.size() < 10) return t;
  const auto n = static_cast<Eigen::Index>(free.size());
  Eigen::Matrix2Xd pos(2, n), frac(2, n), vec(2, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    pos.col(k) = start_position.col(free[static_cast<std::size_t>(k)]);
    frac.col(k) << disp.col(free[static_cast<std::size_t>(k)]).dot(up_dip) / increment, 0.0;
    vec.col(k) = disp.col(free[static_cast<std::size_t>(k)]);
  }
  t.fraction = grid_displacement(pos, frac, o.transition_cell);
  t.vector = grid_displacement(pos, vec, o.transition_cell);
  t.position = std::move(pos);
  t.displacement = std::move(vec);
  return t;
}

// One cell row above the corner: from the hanging wall (left), the first cell whose fraction
// drops below transition_fraction after cells at or above it (`boundary`), and the first
// footwall-like cell (< 1 - transition_fraction) further right (`footwall`); -1 where absent.
struct TransitionRow {
  int r = 0;     // row index in the grid
  double y = 0;  // row centre
  int boundary = -1, footwall = -1;
};

std::vector<TransitionRow> transition_rows(const TransitionGrid& t, const MeasureOptions& o) {
  std::vector<TransitionRow> rows;
  const GriddedField& g = t.fraction;
  for (int r = 0; r < g.ny; ++r) {
    TransitionRow row;
    row.r = r;
    row.y = g.y0 + (r + 0.5) * g.dx;
    if (row.y < t.corner.y() + g.dx) continue;
    bool seen_hanging_wall = false;
    for (int c = 0; c < g.nx; ++c) {
      if (g.count(r, c) == 0) continue;
      const double f = g.ux(r, c);
      if (row.boundary < 0) {
        if (f >= o.transition_fraction)
          seen_hanging_wall = true;
        else if (seen_hanging_wall)
          row.boundary = c;
      } else if (f < 1.0 - o.transition_fraction) {
        row.footwall = c;
        break;
      }
    }
    rows.push_back(row);
  }
  return rows;
}

// Hanging-wall cells counted as rigid lie at least this many cells, and at least the row's
// transition width, left of their row's boundary: nearer cells may hold discs of the zone (the
// 0.85 contour lies inside it, and its edge crosses a row obliquely).
constexpr int kRigidMargin = 5;

}  // namespace

HangingWallBoundary hanging_wall_boundary(const Eigen::Matrix2Xd& start_position, double start_slip,
                                          const Eigen::Matrix2Xd& disp, double increment,
                                          const std::vector<std::int8_t>& kind, const Geometry& geo,
                                          const MeasureOptions& o) {
  HangingWallBoundary v;
  const TransitionGrid t =
      transition_grid(start_position, start_slip, disp, increment, kind, geo, o);
  if (t.fraction.nx == 0) return v;
  std::vector<double> xs, ys;
  for (const TransitionRow& row : transition_rows(t, o))
    if (row.boundary >= 0 && row.footwall >= 0) {
      xs.push_back(t.fraction.x0 +
                   row.boundary * t.fraction.dx);  // left edge of the first transition cell
      ys.push_back(row.y);
    }
  v.rows = static_cast<int>(xs.size());
  if (xs.size() < 3) return v;
  const double dxdy =
      least_squares_slope(ys, xs);  // the boundary moves dxdy to the right per unit of height
  if (!std::isfinite(dxdy)) return v;
  v.dip_deg = std::atan2(1.0, std::abs(dxdy)) * kDegPerRad;
  // Rising to the left means dipping to the right: against the fault, which dips left.
  v.antithetic = dxdy < 0;
  return v;
}

TransitionZone transition_zone(const Eigen::Matrix2Xd& start_position, double start_slip,
                               const Eigen::Matrix2Xd& disp, double increment,
                               const std::vector<std::int8_t>& kind, const Geometry& geo,
                               const MeasureOptions& o) {
  TransitionZone z;
  const TransitionGrid t =
      transition_grid(start_position, start_slip, disp, increment, kind, geo, o);
  if (t.fraction.nx == 0) return z;
  const GriddedField& g = t.fraction;
  std::vector<double> ys, widths, centres;
  int monotonic = 0;
  Eigen::Vector2d hanging_wall_sum = Eigen::Vector2d::Zero();
  Eigen::MatrixXi hanging_wall_cell = Eigen::MatrixXi::Zero(g.ny, g.nx);
  for (const TransitionRow& row : transition_rows(t, o)) {
    const int r = row.r;
    const int margin =
        row.footwall >= 0 ? std::max(kRigidMargin, row.footwall - row.boundary) : kRigidMargin;
    const int hanging_wall_end = row.boundary >= 0 ? row.boundary - margin + 1 : g.nx;
    for (int c = 0; c < hanging_wall_end; ++c)
      if (g.count(r, c) > 0 && g.ux(r, c) >= o.transition_fraction) {
        hanging_wall_sum += g.count(r, c) * Eigen::Vector2d(t.vector.ux(r, c), t.vector.uy(r, c));
        hanging_wall_cell(r, c) = 1;
      }
    if (row.boundary < 0 || row.footwall < 0) continue;
    const double left = g.x0 + row.boundary * g.dx, right = g.x0 + row.footwall * g.dx;
    ys.push_back(row.y);
    widths.push_back(right - left);
    centres.push_back(0.5 * (left + right));
    // The row's fractions from its last hanging-wall cell to its first footwall-like cell.
    std::vector<double> f;
    for (int c = row.boundary - 1; c >= 0; --c)
      if (g.count(r, c) > 0) {
        f.push_back(g.ux(r, c));
        break;
      }
    for (int c = row.boundary; c <= row.footwall; ++c)
      if (g.count(r, c) > 0) f.push_back(g.ux(r, c));
    const std::vector<double> smooth = moving_average(f, 1);
    bool rises = false;
    for (std::size_t k = 1; k < smooth.size(); ++k)
      rises = rises || smooth[k] - smooth[k - 1] > o.monotonic_tolerance;
    monotonic += !rises;
  }
  if (hanging_wall_sum.squaredNorm() > 0) {
    z.hanging_wall_angle_deg = std::atan2(hanging_wall_sum.y(), hanging_wall_sum.x()) * kDegPerRad;
    // The same cells' discs (grid_displacement's cell of each disc) about their mean.
    const Eigen::Vector2d mean = hanging_wall_sum / hanging_wall_cell.cwiseProduct(g.count).sum();
    double ss = 0;
    int n = 0;
    for (Eigen::Index i = 0; i < t.position.cols(); ++i) {
      const int c = std::clamp(static_cast<int>((t.position(0, i) - g.x0) / g.dx), 0, g.nx - 1);
      const int r = std::clamp(static_cast<int>((t.position(1, i) - g.y0) / g.dx), 0, g.ny - 1);
      if (hanging_wall_cell(r, c) == 0) continue;
      ss += (t.displacement.col(i) - mean).squaredNorm();
      ++n;
    }
    z.hanging_wall_scatter = std::sqrt(ss / n) / std::abs(increment);
  }
  z.rows = static_cast<int>(ys.size());
  if (z.rows == 0) return z;
  z.monotonic_fraction = static_cast<double>(monotonic) / z.rows;
  if (z.rows < 3) return z;
  z.width_height_slope = least_squares_slope(ys, widths);
  if (!(z.width_height_slope > 0)) return z;
  double my = 0, mw = 0, mc = 0;
  for (int k = 0; k < z.rows; ++k) my += ys[k], mw += widths[k], mc += centres[k];
  my /= z.rows, mw /= z.rows, mc /= z.rows;
  z.apex_y = my - mw / z.width_height_slope;
  const double centre_slope = least_squares_slope(ys, centres);
  z.apex_x = mc + (std::isfinite(centre_slope) ? centre_slope : 0.0) * (z.apex_y - my);
  return z;
}

}  // namespace tridem::dem
