#pragma once
// Observers read the simulation state and never change it.
#include <Eigen/Core>
#include <vector>

#include "dem/simulation.hpp"

namespace tridem::dem {

struct TipSample { long step; double slip, x, y; };

// Upper end of the localised broken-bond zone rooted at the basement tip (docs/dem.md): broken
// bonds whose midpoint lies within Params::tip_band of the fault line extended from the moved
// hanging-wall tip into the cover at the basement dip, chained upward from that tip with gaps of
// at most Params::tip_link along the line (the first gap counted from the top of the welded
// layer); the tip is the chain's farthest point projected on the line (the moved basement tip
// itself when no bond has broken there).
class FaultTipTracker {
 public:
  explicit FaultTipTracker(const Simulation&);
  TipSample sample(const Simulation&);
 private:
  double band_, link_;
};

// Top of the cover: at each bin centre x_c (bins of width dx from x = 0), the highest point of
// the discs spanning x_c, y + sqrt(r^2 - (x_c - x)^2); bins no disc spans are left out.
struct SurfaceProfile { std::vector<double> x, y; };
// From a simulation: bins within one disc diameter (2) of a side wall (the left one at its
// current, slipped position) are left out, their top being an edge artefact.
SurfaceProfile surface_profile(const Simulation&, double dx = 1.0);
SurfaceProfile surface_profile(const Eigen::Matrix2Xd& pos, const Eigen::VectorXd& radius,
                               double width, double dx = 1.0);
// Steepest dip [deg] of the profile after a 9-bin moving average (slopes over +-2 bins).
double forelimb_dip_deg(const SurfaceProfile&);

Eigen::Matrix2Xd displacement(const Eigen::Matrix2Xd& a, const Eigen::Matrix2Xd& b);  // b - a

struct GriddedField { double x0, y0, dx; int nx, ny; Eigen::MatrixXd ux, uy; Eigen::MatrixXi count; };
// Mean displacement of the particles whose position falls in each dx x dx cell (ny rows, nx
// columns; cell (r, c) spans [x0 + c dx, x0 + (c+1) dx) x [y0 + r dx, ...)); empty cells 0.
GriddedField grid_displacement(const Eigen::Matrix2Xd& pos, const Eigen::Matrix2Xd& disp, double dx);

}  // namespace tridem::dem
