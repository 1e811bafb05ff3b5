#pragma once
// Observers read the simulation state and never change it.
#include <Eigen/Core>
#include <cmath>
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
// Steepest dip [deg] of the profile after a 9-bin moving average (slopes over +-2 bins). A
// maximum over a rough profile: it catches disc-scale scarps, so it reads high as a limb dip.
double forelimb_dip_deg(const SurfaceProfile&);

// Mean dip [deg] of the forelimb between its hinges, as a geologist measures a limb: the
// least-squares line y = a + b x through the profile bins of the limb, dip = atan|b|. The limb
// is the contiguous run of bins, around the steepest point of the 9-bin-smoothed profile inside
// the band, whose smoothed elevation lies between 25 % and 75 % of the structural relief
// R = hanging_wall_level - footwall_level above the footwall level: the middle half of the
// relief, which leaves out the hinge zones (the curvature at the top and foot of the limb).
// The line is fitted to the unsmoothed heights (smoothing only selects the bins). NaN if fewer
// than 3 bins qualify. Throws std::invalid_argument unless both levels are finite and R != 0.
double forelimb_mean_dip_deg(const SurfaceProfile&, double footwall_level, double hanging_wall_level);
// The same fit with the limb it rests on: the first and last bin centres of the run and the
// number of bins (a run of a few bins is a scarp, not a limb). dip_deg NaN, bins 0 if unmeasured.
struct LimbDip { double dip_deg = NAN, x_first = NAN, x_last = NAN; int bins = 0; };
LimbDip forelimb_limb(const SurfaceProfile&, double footwall_level, double hanging_wall_level);

// Moving average of y over 2 half_window + 1 entries, truncated at the ends (half_window >= 0).
std::vector<double> moving_average(const std::vector<double>& y, int half_window);

Eigen::Matrix2Xd displacement(const Eigen::Matrix2Xd& a, const Eigen::Matrix2Xd& b);  // b - a

struct GriddedField { double x0, y0, dx; int nx, ny; Eigen::MatrixXd ux, uy; Eigen::MatrixXi count; };
// Mean displacement of the particles whose position falls in each dx x dx cell (ny rows, nx
// columns; cell (r, c) spans [x0 + c dx, x0 + (c+1) dx) x [y0 + r dx, ...)); empty cells 0.
GriddedField grid_displacement(const Eigen::Matrix2Xd& pos, const Eigen::Matrix2Xd& disp, double dx);

}  // namespace tridem::dem
