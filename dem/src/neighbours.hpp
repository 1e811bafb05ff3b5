#pragma once
// Neighbours (DESIGN section 6): a cell grid with counting-sort binning, spatial renumbering of
// the discs at every list build, and the half pair list with a skin. Internal to dem/src.
#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "state.hpp"

namespace tridem::dem {

struct CellGrid {
  double x0 = 0, y0 = 0, size = 1;
  int nx = 1, ny = 1;
  int cell_of(double x, double y) const {
    int cx = static_cast<int>((x - x0) / size), cy = static_cast<int>((y - y0) / size);
    cx = std::clamp(cx, 0, nx - 1);
    cy = std::clamp(cy, 0, ny - 1);
    return cy * nx + cx;
  }
};

// Square cells of `size` covering the points x.
CellGrid make_grid(const Eigen::Matrix2Xd& x, double size);

// Counting sort of discs into the cells of g: members[start[c] .. start[c+1]) are the discs of
// cell c, in index order; cell[i] is disc i's cell.
struct CellBins {
  std::vector<int> cell, start, members;
};
CellBins bin_discs(const CellGrid& g, const Eigen::Matrix2Xd& x);

// free_idx and welded_idx from kind, in index order.
void index_kinds(Simulation::State& s);

// The pair list from xref / slip_ref only (so that a loaded checkpoint rebuilds it exactly):
// every bond (fixed for the run) and every unbonded pair within r_i + r_j + skin, each once,
// ordered by the lower disc index; each free disc's entries (pair, sign); the wall candidates.
void build_list(Simulation::State& s);

// Renumbers the discs by cell, then builds the list at the current positions and slip.
void rebuild(Simulation::State& s);

}  // namespace tridem::dem
