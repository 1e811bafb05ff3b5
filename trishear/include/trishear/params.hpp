#pragma once
// Parameters of one trishear fault-propagation fold (DESIGN section 3 conventions): X right,
// Y up, the fault rises to the right through the initial tip, hanging wall on the left.
// Angles are radians here; every interface outside the library (CLI, files) uses degrees.
#include <vector>

#include <Eigen/Core>

namespace tridem::trishear {

template <class T>
struct Params {
  T fault_angle;   // ramp angle r [rad], in (0, pi/2]; the fault rises to the right
  T apex_angle;    // full apical angle of the trishear zone [rad], in (0, pi)
  T ps;            // propagation-to-slip ratio p/s [-], >= 0
  T s;             // concentration factor [-], > 0 (1 = linear field)
  T tip_x, tip_y;  // initial fault tip [length]
};

// Forward and backward advection cut the slip into `increments` equal parts and take one RK4
// step per part inside the trishear zone (rigid blocks are moved exactly). 1000 increments keep
// the error below 1e-6 length units for |slip| <= 30 on the analytic case (docs/trishear.md).
struct Integration {
  int increments = 1000;
};

// Throw std::invalid_argument "<field> = <value>: <rule>" (angles quoted in degrees).
void validate(const Params<double>& params);
void validate(const Integration& integration);

// A set of marker points with the bed (horizon) index of each.
struct PointSet {
  Eigen::Matrix2Xd xy;
  std::vector<int> bed;
};

// Flat horizons at `elevations` [length], each sampled at x = x_min, x_min + dx, ... <= x_max;
// bed index = position in `elevations`. Throws std::invalid_argument for a bad range or step.
PointSet flat_beds(const std::vector<double>& elevations, double x_min, double x_max, double dx);

}  // namespace tridem::trishear
