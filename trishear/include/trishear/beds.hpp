#pragma once
// Bed interfaces of a layered cover and their forward-modelled shape: the lines a trishear model
// draws through the cover (the fit figures, docs/fit.md "Figures").
#include <vector>

#include <Eigen/Core>

#include "trishear/params.hpp"

namespace tridem::trishear {

// Initial bed interfaces of a layered point set [length]: for consecutive beds k, k+1 (in bed
// order, by the beds present) the height midway between the highest point of bed k and the
// lowest of bed k+1. `cover_top` (if finite) is appended as the last line.
std::vector<double> bed_interfaces(const Eigen::Matrix2Xd& initial, const std::vector<int>& bed,
                                   double cover_top);

// Each elevation as a horizontal polyline from x_min to x_max (points `spacing` apart, ends
// included), advected by trishear::forward through `slip` (default Integration): the model's
// deformed beds. Throws std::invalid_argument unless spacing > 0 and x_max > x_min.
std::vector<Eigen::Matrix2Xd> model_beds(const Params<double>& params, double slip,
                                         const std::vector<double>& elevations, double x_min,
                                         double x_max, double spacing);

// Growth strata (docs/trishear.md "Growth strata"): a bed laid down flat at `level` [length]
// when the (signed) slip was `deposition_slip` [length], deformed only by the slip after it.
struct GrowthBed {
  double deposition_slip = 0;
  double level = 0;
};

// A bed every `every` of |slip| [length]: at signed slips sign(slip) k every, k = 1, 2, ...,
// up to |slip| (the last one at |slip| itself when |slip| is a multiple of `every`, to 1e-9
// of a step), at the level base + rate k every (rate: level rise per unit |slip| [-], the DEM's
// --growth-rate). Throws std::invalid_argument unless every > 0, rate >= 0, all finite.
std::vector<GrowthBed> growth_schedule(double slip, double base, double rate, double every);

// Growth beds sampled along x (x_min, x_min + dx, ... <= x_max) and forward-modelled to `slip`
// (trishear::forward_from). Onlap: a bed exists only where its level is at or above the surface
// of its deposition time, the highest of the earlier beds (the pre-growth polylines of `pre`, by
// bed in column order, advected to the deposition slip, and the earlier growth beds; each flat
// beyond its ends) at that x; where the fold stands above the level the bed's points are left out.
// Beds are taken in deposition order (stable sort by |deposition_slip|) and numbered first_bed,
// first_bed + 1, ...
struct GrowthStrata {
  Eigen::Matrix2Xd deposited;           // [length] flat positions at deposition
  Eigen::Matrix2Xd deformed;            // [length] positions after `slip`
  std::vector<int> bed;                 // bed id per column
  std::vector<double> deposition_slip;  // per column [length]
};
GrowthStrata growth_strata(const Params<double>& params, double slip, const PointSet& pre,
                           const std::vector<GrowthBed>& beds, double x_min, double x_max,
                           double dx, const Integration& integration, int first_bed);

}  // namespace tridem::trishear
