#pragma once
// Growth strata (issue 13; Finch et al. 2003, section 5: "the addition of growth strata ... is a
// straightforward task"), base-level mode as the trishear model's flat growth beds: the
// depositional level starts at the cover's initial level and rises by Params::growth_rate per
// unit |slip|, in steps of Params::growth_layer. Deposition event k (k = 1, 2, ...) happens
// when |slip| first reaches k growth_layer / growth_rate and fills the space between the surface
// and the level  initial level + k growth_layer  with new discs (docs/dem.md "Growth strata").
#include <limits>

#include "dem/params.hpp"

namespace tridem::dem {

// The step of deposition event k >= 1: the first step at which |slip| = step slip_per_step
// reaches k growth_layer / growth_rate; never (the largest long) without growth or slip.
long growth_event_step(const Params& p, long k);
// The step at which event k's discs are bonded: growth_event_step + growth_settle_steps.
long growth_bond_step(const Params& p, long k);
// The first deposition or bonding step after `step` (the largest long if none).
long next_growth_step(const Params& p, long step);

// One growth bed: the discs of one deposition event (a marker bed).
struct GrowthBed {
  int bed;       // marker-bed number: Params::beds + k - 1 (after the pre-growth beds)
  long step;     // deposition step
  double slip;   // signed slip at deposition [length]
  double level;  // the depositional level it filled to [length]
  int discs;     // discs deposited
};

inline constexpr long kNever = std::numeric_limits<long>::max();

}  // namespace tridem::dem
