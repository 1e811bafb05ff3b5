#pragma once
// Observers that run during a simulation: they read its state and never change it (dem::run calls
// them; the measures of a finished run are in dem/measures.hpp).
#include <Eigen/Core>
#include <vector>

#include "dem/measures.hpp"
#include "dem/simulation.hpp"

namespace tridem::dem {

struct TipSample {
  long step;
  double slip, x, y;
};

// Upper end of the localised broken-bond zone rooted at the basement tip (docs/dem.md): broken
// bonds whose midpoint lies within Params::tip_band of the fault line extended from the moved
// hanging-wall tip (normal sense: from the footwall's corner at the initial tip,
// Geometry::fault_corner) into the cover at the basement dip, chained upward from that corner
// with gaps of at most Params::tip_link along the line (the first gap counted from the top of
// the welded layer); the tip is the chain's farthest point projected on the line (the corner
// itself when no bond has broken there).
class FaultTipTracker {
 public:
  explicit FaultTipTracker(const Simulation&);
  TipSample sample(const Simulation&);

 private:
  double band_, link_;
};

// dem::surface_profile of the simulation's discs, without the bins within one disc diameter (2)
// of a side wall (the left one at its current, slipped position): their top is an edge artefact.
SurfaceProfile surface_profile(const Simulation&, double dx = 1.0);

Eigen::Matrix2Xd displacement(const Eigen::Matrix2Xd& a, const Eigen::Matrix2Xd& b);  // b - a

}  // namespace tridem::dem
