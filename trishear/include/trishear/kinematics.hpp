#pragma once
// Forward and backward trishear kinematics of single points, templated on the scalar type
// (double or ceres::Jet) so that positions are smooth, differentiable functions of the
// parameters.
//
// Scheme (docs/trishear.md): work in the tip frame, where the tip is fixed and the field is
// v(P) - (p/s, 0) per unit slip magnitude t. Rigid blocks move exactly (a straight line at a
// constant speed), and a rigid point's entry into the zone is the root of a linear equation in
// t. Inside the zone the slip is cut into `increments` equal parts and each part is one RK4
// step of the zone formula (smoothly continued past |u| = 1, so a step never straddles a kink).
// When a step ends outside the zone, the exit time within the step is found by a fixed, small
// number of Newton iterations on the boundary function of the RK4 step, and the rest of the
// step is rigid. Every branch decision compares values only, so Jets carry exact derivatives
// of the discrete scheme.
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "trishear/field.hpp"

namespace tridem::trishear {

namespace detail {

template <class T>
double value_of(const T& x) {
  if constexpr (std::is_arithmetic_v<T>) {
    return static_cast<double>(x);
  } else {
    return x.a;  // ceres::Jet: the value part (used only to choose a grid index)
  }
}

// Tip-frame motion per unit slip magnitude: dir = +1 forward in slip, -1 backward.
template <class T>
struct Motion {
  T m;    // tan(apex/2)
  T s;    // concentration factor
  T ps;   // tip speed along x per unit slip magnitude
  T v0;   // +1 reverse, -1 normal, 0 no slip
  T dir;  // +1 forward, -1 backward
};

// Tip-frame drift inside the zone: the zone formula for x > 0 (any u), the exact piecewise field
// if an RK4 stage steps behind the tip.
template <class T>
Vec2<T> zone_drift(const Vec2<T>& P, const Motion<T>& k) {
  Vec2<T> v = P(0) > T(0) ? zone_velocity(T(P(1) / (k.m * P(0))), k.m, k.s, k.v0)
                          : tip_frame_velocity(P, k.m, k.s, k.v0);
  v(0) -= k.ps;
  return k.dir * v;
}

template <class T>
Vec2<T> rk4_zone_step(const Vec2<T>& P, const T& h, const Motion<T>& k) {
  const Vec2<T> k1 = zone_drift(P, k);
  const Vec2<T> k2 = zone_drift(Vec2<T>(P + (h / T(2)) * k1), k);
  const Vec2<T> k3 = zone_drift(Vec2<T>(P + (h / T(2)) * k2), k);
  const Vec2<T> k4 = zone_drift(Vec2<T>(P + h * k3), k);
  return P + (h / T(6)) * (k1 + T(2) * k2 + T(2) * k3 + k4);
}

// x-speed of a rigid block in the tip frame (its y-speed is zero).
template <class T>
T rigid_drift(Region r, const Motion<T>& k) {
  return r == Region::hanging_wall ? T(k.dir * (k.v0 - k.ps)) : T(-k.dir * k.ps);
}

// Signed distance-like function of the zone boundary that a point left through:
// y - m x (hanging-wall side) or y + m x (footwall side).
template <class T>
T boundary_value(Region exit_to, const Vec2<T>& P, const T& m) {
  return exit_to == Region::hanging_wall ? T(P(1) - m * P(0)) : T(P(1) + m * P(0));
}

constexpr int kExitNewtonIterations = 8;
constexpr int kMaxRegionChanges = 16;

// Advect a tip-frame point through slip magnitude `total` with `n` increments.
template <class T>
Vec2<T> advect_tip_frame(Vec2<T> P, const T& total, const Motion<T>& k, int n) {
  using std::abs;
  using std::floor;
  if (!(total > T(0))) return P;
  const T h = total / T(n);
  T t(0);
  Region reg = region(P, k.m);
  for (int change = 0; change < kMaxRegionChanges && t < total; ++change) {
    if (reg != Region::zone) {
      const T c = rigid_drift(reg, k);
      const T remaining = total - t;
      if (c > T(0)) {
        // Moving toward +x: the block meets the zone boundary x = |y| / m (y = 0: the tip).
        const T t_enter = (abs(P(1)) / k.m - P(0)) / c;
        if (t_enter < remaining) {
          const T dt = t_enter > T(0) ? t_enter : T(0);
          P(0) += c * dt;
          t += dt;
          reg = Region::zone;
          continue;
        }
      }
      P(0) += c * remaining;
      return P;
    }
    // First grid point strictly after t (the grid is t_j = j h, j = 1..n).
    int next = static_cast<int>(std::floor(value_of(t) / value_of(h))) + 1;
    while (t < total) {
      const T step = next >= n ? T(total - t) : T(T(next) * h - t);
      ++next;
      if (!(step > T(0))) continue;  // t already at (or, by rounding, past) this grid point
      const Vec2<T> P_end = rk4_zone_step(P, step, k);
      const Region r_end = region(P_end, k.m);
      if (r_end == Region::zone) {
        P = P_end;
        t += step;
        continue;
      }
      // Left the zone within this step: Newton on b(theta) = boundary(RK4(P, theta)), whose
      // slope is grad(b) . drift at the iterate; start from linear interpolation of b.
      const T b0 = boundary_value(r_end, P, k.m);
      const T b1 = boundary_value(r_end, P_end, k.m);
      T theta = (b0 - b1) != T(0) ? T(step * b0 / (b0 - b1)) : step;
      const T grad_x = r_end == Region::hanging_wall ? T(-k.m) : k.m;
      for (int it = 0; it < kExitNewtonIterations; ++it) {
        const Vec2<T> Q = rk4_zone_step(P, theta, k);
        const T b = boundary_value(r_end, Q, k.m);
        const Vec2<T> w = zone_drift(Q, k);
        const T slope = grad_x * w(0) + w(1);
        if (!(abs(slope) > T(1e-300))) break;
        T next_theta = theta - b / slope;
        if (next_theta < T(0)) next_theta = T(0);
        if (next_theta > step) next_theta = step;
        const double change_size = std::abs(value_of(next_theta) - value_of(theta));
        theta = next_theta;
        if (change_size <= 1e-15 * value_of(step)) break;
      }
      P = rk4_zone_step(P, theta, k);
      t += theta;
      reg = r_end;
      break;
    }
  }
  // Only reached if a point kept bouncing on a boundary (grazing, ill-conditioned cases):
  // finish the remaining slip with the rigid motion of wherever it now is.
  if (t < total) {
    const Region r = region(P, k.m);
    if (r != Region::zone) P(0) += rigid_drift(r, k) * (total - t);
  }
  return P;
}

template <class T>
Motion<T> motion(const Params<T>& p, const T& slip, double dir) {
  using std::tan;
  return Motion<T>{T(tan(p.apex_angle / T(2))), p.s, p.ps, detail::sign0(slip), T(dir)};
}

inline void check_increments(const Integration& in) {
  if (in.increments < 1)
    throw std::invalid_argument("increments = " + std::to_string(in.increments) +
                                ": must be at least 1");
}

}  // namespace detail

// Position after `slip` of slip (> 0 reverse, < 0 normal) of the point initially at X0.
template <class T>
Vec2<T> forward(const Params<T>& p, const T& slip, const Vec2<T>& X0,
                const Integration& in = {}) {
  using std::abs;
  detail::check_increments(in);
  const T total = abs(slip);
  const Vec2<T> P0 = to_tip_frame(p, T(0), X0);
  const Vec2<T> P = detail::advect_tip_frame(P0, total, detail::motion(p, slip, 1.0), in.increments);
  return from_tip_frame(p, total, P);
}

// Restored (pre-slip) position of a point found at X after `slip` of slip.
template <class T>
Vec2<T> backward(const Params<T>& p, const T& slip, const Vec2<T>& X,
                 const Integration& in = {}) {
  using std::abs;
  detail::check_increments(in);
  const T total = abs(slip);
  const Vec2<T> P0 = to_tip_frame(p, total, X);
  const Vec2<T> P = detail::advect_tip_frame(P0, total, detail::motion(p, slip, -1.0), in.increments);
  return from_tip_frame(p, T(0), P);
}

// Many points (columns of xy), OpenMP-parallel over points; thread-safe.
Eigen::Matrix2Xd forward(const Params<double>& p, double slip, const Eigen::Matrix2Xd& xy,
                         const Integration& in = {});
Eigen::Matrix2Xd backward(const Params<double>& p, double slip, const Eigen::Matrix2Xd& xy,
                          const Integration& in = {});

}  // namespace tridem::trishear
