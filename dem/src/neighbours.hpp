#pragma once
// Neighbours (docs/dem.md, Speed): a cell grid with counting-sort binning, spatial renumbering of
// the discs at every list build, and the half pair list with a skin. Internal to dem/src.
#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "state.hpp"

namespace tridem::dem {

// Square cells numbered column by column (x slowest): the cover is wide and thin, so the discs of
// three neighbouring columns, renumbered in this order, lie within a few hundred indices of each
// other whatever the width.
struct CellGrid {
  double x0 = 0, y0 = 0, size = 1;
  int nx = 1, ny = 1;
  int index(int cx, int cy) const { return cx * ny + cy; }
  // The cell of a finite point; points beyond a capped grid (make_grid) go to its edge cells.
  // Clamped before the integer conversion, which a coordinate beyond the int range would make
  // undefined; the same cell as truncating first for every finite point.
  int cell_of(double x, double y) const {
    const double cx = std::clamp((x - x0) / size, 0.0, nx - 1.0),
                 cy = std::clamp((y - y0) / size, 0.0, ny - 1.0);
    return index(static_cast<int>(cx), static_cast<int>(cy));
  }
};

// Square cells of `size` covering the points x, at most max(kMaxCellsFloor, kMaxCellsPerPoint
// x.cols()) of them: beyond (only a disc thrown far away by a blow-up on its way to overflow;
// a healthy model has under one cell a disc) the longer axis is cut short and the far points
// share its edge cells, which keeps every pair within `size` in neighbouring cells. Throws
// std::invalid_argument for a point that is not finite (Simulation checks its state first and
// throws NonFiniteState instead: rebuild).
inline constexpr double kMaxCellsFloor = 1 << 16, kMaxCellsPerPoint = 16;
CellGrid make_grid(const Eigen::Matrix2Xd& x, double size);

// Counting sort of discs into the cells of g: members[start[c] .. start[c+1]) are the discs of
// cell c, in index order; cell[i] is disc i's cell.
struct CellBins {
  std::vector<int> cell, start, members;
};
CellBins bin_discs(const CellGrid& g, const Eigen::Matrix2Xd& x);

// Calls f(j) for every disc j of the 3 x 3 cells around cell c (the disc itself included).
template <class F>
void for_each_near(const CellGrid& g, const CellBins& bins, int c, F&& f) {
  const int cx = c / g.ny, cy = c % g.ny;
  const int y_lo = std::max(0, cy - 1), y_hi = std::min(g.ny - 1, cy + 1);
  for (int xx = std::max(0, cx - 1); xx <= std::min(g.nx - 1, cx + 1); ++xx)
    for (int q = bins.start[g.index(xx, y_lo)]; q < bins.start[g.index(xx, y_hi) + 1]; ++q)
      f(bins.members[q]);
}

// free_idx and welded_idx from kind, in index order.
void index_kinds(Simulation::State& s);

// The pair list from xref / slip_ref only (so that a loaded checkpoint rebuilds it exactly):
// every bond (fixed for the run) and every unbonded pair within r_i + r_j + skin, ordered by the
// lower disc index, as each free disc's slots (state.hpp); the wall candidates.
void build_list(Simulation::State& s);

// The slot of disc i for partner j that stands for the pair (breaks, energies): every pair has
// exactly one, on its lower free disc.
inline bool owns_pair(const Simulation::State& s, int i, int j) {
  return i < j || s.kind[j] != static_cast<std::int8_t>(Kind::free);
}

// Renumbers the discs by cell, then builds the list at the current positions and slip. First
// require_finite (finite.hpp): a position or velocity that is not finite stops the run here,
// with NonFiniteState, before any cell index is computed from it.
void rebuild(Simulation::State& s);

}  // namespace tridem::dem
