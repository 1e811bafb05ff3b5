#pragma once
// Shared helpers of the trishear tests: degrees, parameter sets and the tip-frame stream
// function, derived in docs/trishear.md.
#include <cmath>
#include <numbers>

#include "trishear/trishear.hpp"

namespace tridem::trishear::testing {

inline double rad(double deg) {
  return deg * std::numbers::pi / 180.0;
}

inline Params<double> params(double dip_deg, double apex_deg, double ps, double s = 1.0,
                             double tip_x = 0.0, double tip_y = 0.0) {
  return Params<double>{rad(dip_deg), rad(apex_deg), ps, s, tip_x, tip_y};
}

// Tip-frame stream function of the drift v - (p/s, 0) (v0 = +-1): psi = (v0 - ps) y in the
// hanging wall, -ps y in the footwall, and in the zone psi = m x G(u) with
// G(u) = v0 (s/(2(1+s)) |u|^((1+s)/s) + u/2 + 1/(2(1+s))) - ps u. Continuous across both
// boundaries; conserved along every path of the fixed-tip frame.
inline double stream_function(const Vec2<double>& P, double m, double s, double ps, double v0) {
  const double x = P(0), y = P(1);
  switch (region(P, m)) {
    case Region::hanging_wall:
      return (v0 - ps) * y;
    case Region::footwall:
      return -ps * y;
    case Region::zone:
    default: {
      const double u = y / (m * x);
      const double G = v0 * (s / (2 * (1 + s)) * std::pow(std::abs(u), (1 + s) / s) + u / 2 +
                             1 / (2 * (1 + s))) -
                       ps * u;
      return m * x * G;
    }
  }
}

}  // namespace tridem::trishear::testing
