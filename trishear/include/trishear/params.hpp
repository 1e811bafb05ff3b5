#pragma once
// Parameters of one trishear fault-propagation fold (the conventions of docs/ARCHITECTURE.md): X
// right, Y up, the fault rises to the right through the initial tip, hanging wall on the left.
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

// Forward and backward advection cut the slip into `increments` equal parts; inside the
// trishear zone each part is one RK4 step, subdivided where the point is within 50 step
// lengths of the tip (rigid blocks move exactly). With the default 100 increments the error is
// below 1e-8 on the analytic case and below 1e-7 on 10,000 bed points for |slip| <= 30
// (measured, docs/trishear.md), and 10,000 points take a few hundredths of a second.
struct Integration {
  int increments = 100;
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
