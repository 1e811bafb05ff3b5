#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "trishear/angles.hpp"
#include "trishear/trishear.hpp"

namespace tridem::trishear {

namespace {

[[noreturn]] void fail(const std::string& field, double value, const std::string& rule) {
  std::ostringstream msg;
  msg << field << " = " << value << ": " << rule;
  throw std::invalid_argument(msg.str());
}

void require_finite(const std::string& field, double value) {
  if (!std::isfinite(value)) fail(field, value, "must be a finite number");
}

}  // namespace

void validate(const Params<double>& p) {
  require_finite("fault_angle [deg]", degrees_from_radians(p.fault_angle));
  require_finite("apex_angle [deg]", degrees_from_radians(p.apex_angle));
  require_finite("ps", p.ps);
  require_finite("s", p.s);
  require_finite("tip_x", p.tip_x);
  require_finite("tip_y", p.tip_y);
  if (!(p.fault_angle > 0.0 && p.fault_angle <= std::numbers::pi / 2))
    fail("fault_angle [deg]", degrees_from_radians(p.fault_angle), "must lie in (0, 90] degrees");
  if (!(p.apex_angle > 0.0 && p.apex_angle < std::numbers::pi))
    fail("apex_angle [deg]", degrees_from_radians(p.apex_angle), "must lie in (0, 180) degrees");
  if (!(p.ps >= 0.0)) fail("ps", p.ps, "the propagation-to-slip ratio must be >= 0");
  if (!(p.s > 0.0)) fail("s", p.s, "the concentration factor must be > 0");
}

void validate(const Integration& in) {
  detail::check_increments(in);
}

PointSet flat_beds(const std::vector<double>& elevations, double x_min, double x_max, double dx) {
  if (elevations.empty())
    throw std::invalid_argument("elevations = (none): at least one bed elevation is required");
  for (double e : elevations) require_finite("bed elevation", e);
  require_finite("x_min", x_min);
  require_finite("x_max", x_max);
  require_finite("dx", dx);
  if (!(dx > 0.0)) fail("dx", dx, "must be > 0");
  if (!(x_max >= x_min)) fail("x_max", x_max, "must be >= x_min = " + std::to_string(x_min));
  // A tolerance of 1e-9 steps keeps x_max itself when the range is a multiple of dx.
  const double steps = std::floor((x_max - x_min) / dx + 1e-9);
  if (steps > 1e8) fail("dx", dx, "gives more than 1e8 points per bed");
  const auto per_bed = static_cast<Eigen::Index>(steps) + 1;
  PointSet out;
  out.xy.resize(2, per_bed * static_cast<Eigen::Index>(elevations.size()));
  out.bed.reserve(static_cast<std::size_t>(out.xy.cols()));
  Eigen::Index col = 0;
  for (std::size_t b = 0; b < elevations.size(); ++b) {
    for (Eigen::Index i = 0; i < per_bed; ++i, ++col) {
      out.xy(0, col) = x_min + static_cast<double>(i) * dx;
      out.xy(1, col) = elevations[b];
      out.bed.push_back(static_cast<int>(b));
    }
  }
  return out;
}

namespace {

template <bool kForward>
Eigen::Matrix2Xd advect_all(const Params<double>& p, double slip, const Eigen::Matrix2Xd& xy,
                            const Integration& in) {
  validate(p);
  validate(in);
  if (!std::isfinite(slip)) fail("slip", slip, "must be a finite number");
  Eigen::Matrix2Xd out(2, xy.cols());
  const Eigen::Index n = xy.cols();
#pragma omp parallel for schedule(dynamic, 256)
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector2d X = xy.col(i);
    out.col(i) = kForward ? forward(p, slip, X, in) : backward(p, slip, X, in);
  }
  return out;
}

}  // namespace

Eigen::Matrix2Xd forward(const Params<double>& p, double slip, const Eigen::Matrix2Xd& xy,
                         const Integration& in) {
  return advect_all<true>(p, slip, xy, in);
}

Eigen::Matrix2Xd backward(const Params<double>& p, double slip, const Eigen::Matrix2Xd& xy,
                          const Integration& in) {
  return advect_all<false>(p, slip, xy, in);
}

}  // namespace tridem::trishear
