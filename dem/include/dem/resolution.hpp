#pragma once
// Disc refinement at the same physics (docs/dem.md "Resolution"): the model a user gives at the
// standard disc size (k = 1: radii 0.5-1.0, Finch et al. 2003) run with radii divided by k in
// the same geometry, beds and loading, every other parameter scaled so that the continuum
// material is the same.
#include "dem/params.hpp"

namespace tridem::dem {

// The Params of `standard` (a model given at k = 1, standard.resolution == 1) at resolution k.
// Throws std::invalid_argument "resolution = <k>: <rule>" for k outside [1, 8], for a model that
// is already refined and for unit_mass (a refined model holds the areal density).
Params refined(const Params& standard, double k);

}  // namespace tridem::dem
