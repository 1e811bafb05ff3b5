#pragma once
// Deposition of the cover: random non-overlapping placement, settling under gravity with
// repulsion only and damping, trimming to the particle count (thickness ~ cover_thickness),
// and a final relaxation under the run's gravity. Deterministic from (particles, seed,
// cover_thickness, density/unit_mass, K, gravity, settle parameters).
#include <Eigen/Core>
#include <cstdint>

#include "dem/params.hpp"

namespace tridem::dem {

struct Assembly {                   // a settled, trimmed, not-yet-bonded packing
  Eigen::Matrix2Xd position;        // [length], basement top at y = 0, x in [0, width]
  Eigen::VectorXd radius;           // [length]
  double width = 0, thickness = 0;  // [length]; thickness = highest disc top
  std::uint64_t seed = 0;
};

struct AssemblyStats {          // measured while building (for reports and docs)
  long settle_steps = 0;        // steps under settle_gravity (both depositions)
  long relax_steps = 0;         // steps under the run's gravity (both depositions)
  double first_width = 0;       // width of the first deposition (packing_fraction_estimate)
  double first_level = 0;       // its cover level [length]
  double level = 0;             // the final cover level (cover_level) [length]
  double max_speed = 0;         // at the end [length/time]
  double packing_fraction = 0;  // disc area / (width * thickness)
};

// Two depositions: the first at the width packing_fraction_estimate gives, the second at that
// width scaled by (first cover level / cover_thickness), so the relaxed cover is cover_thickness
// thick whatever the gravity.
Assembly build_assembly(const Params&);
Assembly build_assembly(const Params&, AssemblyStats* stats);

// The cover's level: the median top-surface height (1-unit bins) over the middle 80 % of the
// width [length].
double cover_level(const Assembly&);

// `copies` copies of an assembly side by side in x (width copies * a.width): a large cover of the
// same geometry without a new deposition, for scaling benchmarks. The seams are two faces that
// settled against side walls, so the packing is looser there; not a settled packing for science.
Assembly tiled_assembly(const Assembly& a, int copies);

// Uniform random placement without overlap in [0,width] x [0,height] (no settling); for tests.
Assembly random_placement(const Params&, double width, double height, int count);

}  // namespace tridem::dem
