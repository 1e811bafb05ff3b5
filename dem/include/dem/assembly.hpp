#pragma once
// Deposition of the cover: random non-overlapping placement, settling under gravity with
// repulsion only and damping, trimming to the particle count (thickness ~ cover_thickness),
// and a final relaxation under the run's gravity. Deterministic from (particles, seed,
// cover_thickness, density/unit_mass, K, gravity, settle parameters).
#include <Eigen/Core>
#include <cstdint>

#include "dem/params.hpp"

namespace tridem::dem {

struct Assembly {                     // a settled, trimmed, not-yet-bonded packing
  Eigen::Matrix2Xd position;          // [length], basement top at y = 0, x in [0, width]
  Eigen::VectorXd radius;             // [length]
  double width = 0, thickness = 0;    // [length]; thickness = highest disc top
  std::uint64_t seed = 0;
};

struct AssemblyStats {                // measured while building (for reports and docs)
  long settle_steps = 0;              // steps under settle_gravity
  long relax_steps = 0;               // steps under the run's gravity
  double max_speed = 0;               // at the end [length/time]
  double packing_fraction = 0;        // disc area / (width * thickness)
};

Assembly build_assembly(const Params&);
Assembly build_assembly(const Params&, AssemblyStats* stats);

// Uniform random placement without overlap in [0,width] x [0,height] (no settling); for tests.
Assembly random_placement(const Params&, double width, double height, int count);

}  // namespace tridem::dem
