#pragma once
// The Zehnder & Allmendinger (2000) trishear velocity field, templated on the scalar type so
// that ceres::Jet flows through it. Pure functions, no NaN anywhere:
//  - sign(0) = 0 (never y/|y|), so points on the fault line ahead of the tip are defined;
//  - |u|^e is evaluated only for u != 0 (the Jet pow would take log(0));
//  - the tip itself belongs to the hanging wall, and x -> 0+ inside the zone never divides
//    by zero because the zone test (x > 0, |y| < m x) comes first.
#include <cmath>
#include <type_traits>

#include <Eigen/Core>

#include "trishear/params.hpp"

namespace tridem::trishear {

template <class T>
using Vec2 = Eigen::Matrix<T, 2, 1>;

enum class Region { hanging_wall, footwall, zone };

namespace detail {

template <class T>
T sign0(const T& v) {
  if (v > T(0)) return T(1);
  if (v < T(0)) return T(-1);
  return T(0);
}

// s == 1 with no derivative part (a double, or a Jet of a fit that holds s): the linear field
// needs no pow, which for a Jet costs a pow and a log per call (18 % of a history fit's time).
template <class T>
bool is_fixed_one(const T& s) {
  if constexpr (std::is_arithmetic_v<T>) {
    return s == 1.0;
  } else {
    return s.a == 1.0 && s.v.isZero();
  }
}

// |u|^e with 0^e = 0 (e > 0 always here: e = 1/s or (1+s)/s).
template <class T>
T pow_abs(const T& u, const T& e) {
  using std::abs;
  using std::pow;
  const T a = abs(u);
  if (!(a > T(0))) return T(0);
  return pow(a, e);
}

}  // namespace detail

// Tip-frame coordinates: x along the fault (up-dip) measured from the current tip, y normal to
// it toward the hanging wall. docs/ARCHITECTURE.md, Conventions: FX = (X-xt) cos r + (Y-yt) sin r,
// FY = -(X-xt) sin r + (Y-yt) cos r, x = FX - (p/s) S, y = FY, S = |slip| accumulated.
template <class T>
Vec2<T> to_tip_frame(const Params<T>& p, const T& slip_magnitude, const Vec2<T>& X) {
  using std::cos;
  using std::sin;
  const T c = cos(p.fault_angle), sn = sin(p.fault_angle);
  const T dx = X(0) - p.tip_x, dy = X(1) - p.tip_y;
  return Vec2<T>(dx * c + dy * sn - p.ps * slip_magnitude, -dx * sn + dy * c);
}

template <class T>
Vec2<T> from_tip_frame(const Params<T>& p, const T& slip_magnitude, const Vec2<T>& P) {
  using std::cos;
  using std::sin;
  const T c = cos(p.fault_angle), sn = sin(p.fault_angle);
  const T fx = P(0) + p.ps * slip_magnitude, fy = P(1);
  return Vec2<T>(p.tip_x + fx * c - fy * sn, p.tip_y + fx * sn + fy * c);
}

// Tip after `slip` of slip: it propagates up-dip by (p/s)|slip|, whatever the slip sign.
template <class T>
Vec2<T> tip_position(const Params<T>& p, const T& slip) {
  using std::abs;
  using std::cos;
  using std::sin;
  const T d = p.ps * abs(slip);
  return Vec2<T>(p.tip_x + d * cos(p.fault_angle), p.tip_y + d * sin(p.fault_angle));
}

// Region of a tip-frame point, m = tan(apex/2). Hanging wall: x <= 0 and y >= 0 (the tip
// included), or y >= m x; footwall: x <= 0 and y < 0, or y <= -m x; zone: x > 0, |y| < m x.
template <class T>
Region region(const Vec2<T>& P, const T& m) {
  const T& x = P(0);
  const T& y = P(1);
  if (!(x > T(0))) return y >= T(0) ? Region::hanging_wall : Region::footwall;
  if (y >= m * x) return Region::hanging_wall;
  if (y <= -m * x) return Region::footwall;
  return Region::zone;
}

// Zone velocity per unit slip in fault-frame components as a function of u = y / (m x),
// Zehnder & Allmendinger (2000), the trishear field with concentration factor s
// (s = 1 is Erslev's linear field as written by Allmendinger 1998):
//   vx = v0/2 (sign(u) |u|^(1/s) + 1),   vy = v0/2 m/(1+s) (|u|^((1+s)/s) - 1).
// Defined for any u (|u| > 1 is its smooth continuation, used by the integrator's stages).
// Inlined into the integrator's RK4 stages, its hottest path.
template <class T>
[[gnu::always_inline]] inline Vec2<T> zone_velocity(const T& u, const T& m, const T& s,
                                                    const T& v0) {
  if (detail::is_fixed_one(s)) return Vec2<T>(0.5 * v0 * (u + 1.0), 0.25 * v0 * m * (u * u - 1.0));
  const T vx = v0 / T(2) * (detail::sign0(u) * detail::pow_abs(u, T(1) / s) + T(1));
  const T vy = v0 / T(2) * m / (T(1) + s) * (detail::pow_abs(u, (T(1) + s) / s) - T(1));
  return Vec2<T>(vx, vy);
}

// Fault-frame velocity per unit slip at tip-frame point P (the footwall is fixed, the hanging
// wall translates at v0 along the fault).
template <class T>
Vec2<T> tip_frame_velocity(const Vec2<T>& P, const T& m, const T& s, const T& v0) {
  switch (region(P, m)) {
    case Region::hanging_wall:
      return Vec2<T>(v0, T(0));
    case Region::footwall:
      return Vec2<T>(T(0), T(0));
    case Region::zone:
    default:
      return zone_velocity(P(1) / (m * P(0)), m, s, v0);
  }
}

// Global-frame velocity per unit slip at X once `slip_done` of slip has accumulated
// (v0 = +1 reverse, -1 normal); the tip is then at tip_position(p, |slip_done|).
template <class T>
Vec2<T> velocity(const Params<T>& p, const T& slip_done, const Vec2<T>& X, const T& v0) {
  using std::abs;
  using std::cos;
  using std::sin;
  using std::tan;
  const T m = tan(p.apex_angle / T(2));
  const Vec2<T> P = to_tip_frame(p, T(abs(slip_done)), X);
  const Vec2<T> v = tip_frame_velocity(P, m, p.s, v0);
  const T c = cos(p.fault_angle), sn = sin(p.fault_angle);
  return Vec2<T>(v(0) * c - v(1) * sn, v(0) * sn + v(1) * c);
}

}  // namespace tridem::trishear
