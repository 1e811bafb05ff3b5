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
std::vector<double> bed_interfaces(const Eigen::Matrix2Xd& initial, const std::vector<int>& bed, double cover_top);

// Each elevation as a horizontal polyline from x_min to x_max (points `spacing` apart, ends
// included), advected by trishear::forward through `slip` (default Integration): the model's
// deformed beds. Throws std::invalid_argument unless spacing > 0 and x_max > x_min.
std::vector<Eigen::Matrix2Xd> model_beds(const Params<double>& params, double slip, const std::vector<double>& elevations,
                                         double x_min, double x_max, double spacing);

}  // namespace tridem::trishear
