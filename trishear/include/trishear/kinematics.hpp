#pragma once
// Forward and backward trishear kinematics of single points, templated on the scalar type
// (double or ceres::Jet) so that positions are smooth, differentiable functions of the
// parameters.
//
// Scheme (docs/trishear.md): work in the tip frame, where the tip is fixed and the field is
// v(P) - (p/s, 0) per unit slip magnitude t. Rigid blocks move exactly (a straight line at a
// constant speed), and a rigid point's entry into the zone is the root of a linear equation in
// t. Inside the zone the slip is cut into `increments` equal parts, each one RK4 step of the
// zone formula (smoothly continued past |u| = 1, so no step straddles a kink), subdivided so
// that no substep exceeds 0.02 x: the field is homogeneous of degree 0 about the tip, so x is
// its length scale, and points passing near the tip (the separatrix for p/s > v0) stay
// accurate. For s != 1 steps are also graded toward and away from the cusp of |u|^(1/s) on
// y = 0 and stop on it. Exits through a zone boundary (and the y = 0 crossing) are located
// within the step by a few Newton iterations on the RK4 step; the rest of the step is rigid.
// Branches compare values only, so Jets carry the derivatives of the discrete scheme.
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
  // s = 1 held fixed (detail::is_fixed_one): the zone drift of the linear field (Allmendinger
  // 1998; zone_velocity), dir (v0 (u + 1)/2 - ps, v0 m (u^2 - 1)/4) with u = y / (m x), is
  // (vx_slope u + vx_at_fault, vy_scale (u^2 - 1)) per unit slip; its constants folded once
  // per point make the integration a third faster.
  bool linear;
  T vx_slope;     // dir v0 / 2
  T vx_at_fault;  // dir (v0 / 2 - ps)
  T vy_scale;     // dir v0 m / 4
};

// Tip-frame drift inside the zone: the zone formula for x > 0 (any u), the exact piecewise field
// if an RK4 stage steps behind the tip. Inlined with the RK4 step below: called ~100 times per
// zone point, the calls and their returned vectors cost a fifth of the integration.
template <class T>
[[gnu::always_inline]] inline Vec2<T> zone_drift(const Vec2<T>& P, const Motion<T>& k) {
  if (k.linear && P(0) > T(0)) {
    const T u = P(1) / (k.m * P(0));
    return Vec2<T>(k.vx_slope * u + k.vx_at_fault, k.vy_scale * (u * u - T(1)));
  }
  Vec2<T> v = P(0) > T(0) ? zone_velocity(T(P(1) / (k.m * P(0))), k.m, k.s, k.v0)
                          : tip_frame_velocity(P, k.m, k.s, k.v0);
  v(0) -= k.ps;
  return k.dir * v;
}

template <class T>
[[gnu::always_inline]] inline Vec2<T> rk4_zone_step(const Vec2<T>& P, const T& h,
                                                    const Motion<T>& k) {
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

constexpr int kEventNewtonIterations = 8;
constexpr int kMaxRegionChanges = 16;
constexpr double kRelativeStep = 0.02;     // substep <= 0.02 x (x = distance from the tip)
constexpr int kMaxSubsteps = 4096;         // per increment; then the rest in one step
constexpr double kCuspRelativeStep = 0.2;  // step <= 0.2 * (time to reach y = 0), for s != 1
constexpr double kCuspFloor = 1e-7;        // ... but >= 1e-7 x (its own scale)

// Time theta in [0, dt] at which the RK4 step from P reaches the line b(Q) = grad_x Q.x + Q.y
// - (its value at the line) = 0, i.e. y - m x = 0, y + m x = 0 or y = 0 (grad_x = -m, m, 0).
// Newton on b(RK4(P, theta)) with slope grad(b) . drift, from linear interpolation of b.
template <class T>
T locate_event(const Vec2<T>& P, const Vec2<T>& P_end, const T& dt, const T& grad_x,
               const Motion<T>& k) {
  using std::abs;
  const T b0 = grad_x * P(0) + P(1);
  const T b1 = grad_x * P_end(0) + P_end(1);
  T theta = (b0 - b1) != T(0) ? T(dt * b0 / (b0 - b1)) : dt;
  for (int it = 0; it < kEventNewtonIterations; ++it) {
    const Vec2<T> Q = rk4_zone_step(P, theta, k);
    const T b = grad_x * Q(0) + Q(1);
    const Vec2<T> w = zone_drift(Q, k);
    const T slope = grad_x * w(0) + w(1);
    if (!(abs(slope) > T(1e-300))) break;
    T next_theta = theta - b / slope;
    if (next_theta < T(0)) next_theta = T(0);
    if (next_theta > dt) next_theta = dt;
    const double change = std::abs(value_of(next_theta) - value_of(theta));
    theta = next_theta;
    if (change <= 1e-15 * value_of(dt)) break;
  }
  return theta;
}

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
    bool left_zone = false;
    while (t < total && !left_zone) {
      const T t_stop = next >= n ? total : T(T(next) * h);
      ++next;
      // Substeps: the field is homogeneous of degree 0 about the tip, so its length scale at a
      // point is the point's distance x from the tip; steps are capped at kRelativeStep * x so
      // that points passing close to the tip (along the separatrix when p/s > v0) stay
      // accurate. Far from the tip one substep per increment is the rule.
      for (int sub = 0; t < t_stop && !left_zone; ++sub) {
        T dt = t_stop - t;
        T limit = T(kRelativeStep) * P(0);
        if (k.s != T(1)) {
          // |u|^(1/s) has a cusp on the fault line y = 0: near it, steps are graded with the
          // time to reach it, |y| / |dy/dt|, down to a floor of kCuspFloor x (then the event
          // below lands on y = 0 exactly), and graded up again on the far side.
          const T wy = abs(zone_drift(P, k)(1));
          T cusp = T(kCuspRelativeStep) * abs(P(1));
          if (cusp < T(kCuspFloor) * P(0) * wy) cusp = T(kCuspFloor) * P(0) * wy;
          if (cusp < limit * wy) limit = cusp / wy;
        }
        if (sub < kMaxSubsteps && limit > T(0) && dt > limit) dt = limit;
        const Vec2<T> P_end = rk4_zone_step(P, dt, k);
        const Region r_end = region(P_end, k.m);
        if (r_end != Region::zone) {
          const T grad_x = r_end == Region::hanging_wall ? T(-k.m) : k.m;
          const T theta = locate_event(P, P_end, dt, grad_x, k);
          P = rk4_zone_step(P, theta, k);
          t += theta;
          reg = r_end;
          left_zone = true;
          break;
        }
        // For s != 1 the field has a cusp on the fault line y = 0 (|u|^(1/s)); stop on it.
        const bool crosses_fault_line =
            k.s != T(1) && ((P(1) > T(0) && P_end(1) < T(0)) || (P(1) < T(0) && P_end(1) > T(0)));
        if (crosses_fault_line) {
          const T theta = locate_event(P, P_end, dt, T(0), k);
          P = rk4_zone_step(P, theta, k);
          P(1) = T(0);  // on the event y(theta(params)) == 0 identically: value and derivative 0
          t += theta;
          continue;
        }
        P = P_end;
        t += dt;
      }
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
  const T m = tan(p.apex_angle / T(2));
  const T v0 = detail::sign0(slip);
  return Motion<T>{m,
                   p.s,
                   p.ps,
                   v0,
                   T(dir),
                   detail::is_fixed_one(p.s),
                   T(dir * v0 / T(2)),
                   T(dir * (v0 / T(2) - p.ps)),
                   T(dir * v0 * m / T(4))};
}

inline void check_increments(const Integration& in) {
  if (in.increments < 1)
    throw std::invalid_argument("increments = " + std::to_string(in.increments) +
                                ": must be at least 1");
}

}  // namespace detail

// Position after `slip` of slip (> 0 reverse, < 0 normal) of the point initially at X0.
template <class T>
Vec2<T> forward(const Params<T>& p, const T& slip, const Vec2<T>& X0, const Integration& in = {}) {
  using std::abs;
  detail::check_increments(in);
  const T total = abs(slip);
  if (!(total > T(0))) return X0;
  const Vec2<T> P0 = to_tip_frame(p, T(0), X0);
  const detail::Motion<T> k = detail::motion(p, slip, 1.0);
  // The footwall never moves, and forward in slip a footwall point never meets the zone.
  if (region(P0, k.m) == Region::footwall) return X0;
  const Vec2<T> P = detail::advect_tip_frame(P0, total, k, in.increments);
  return from_tip_frame(p, total, P);
}

// Restored (pre-slip) position of a point found at X after `slip` of slip.
template <class T>
Vec2<T> backward(const Params<T>& p, const T& slip, const Vec2<T>& X, const Integration& in = {}) {
  using std::abs;
  detail::check_increments(in);
  const T total = abs(slip);
  if (!(total > T(0))) return X;
  const Vec2<T> P0 = to_tip_frame(p, total, X);
  const Vec2<T> P =
      detail::advect_tip_frame(P0, total, detail::motion(p, slip, -1.0), in.increments);
  return from_tip_frame(p, T(0), P);
}

// The fold once `slip_done` of slip has accumulated, as a fold of its own: the same fault and
// zone with the tip at tip_position(p, slip_done). The field depends on the slip done only
// through the tip (field.hpp: velocity), so the slip from s_d to s of `p` is the slip s - s_d of
// after_slip(p, s_d) (s_d, s of one sign, |s| >= |s_d|). slip_done = 0 returns p unchanged.
template <class T>
Params<T> after_slip(const Params<T>& p, const T& slip_done) {
  if (slip_done == T(0)) return p;
  Params<T> q = p;
  const Vec2<T> tip = tip_position(p, slip_done);
  q.tip_x = tip(0);
  q.tip_y = tip(1);
  return q;
}

// Growth strata (docs/trishear.md "Growth strata"): position at slip `slip` of a point laid down
// at X_d when the slip was `deposition_slip`: the kinematics from s_d to s (the tip already
// propagated by (p/s)|s_d|), not from 0 to s - s_d. If |slip| < |s_d| or their signs differ (a
// fit's trial slip below a bed's deposition) the remaining slip s - s_d changes sign and the
// bed moves by the opposite sense: continuous through s = s_d, the model's extrapolation.
template <class T>
Vec2<T> forward_from(const Params<T>& p, const T& deposition_slip, const T& slip,
                     const Vec2<T>& X_d, const Integration& in = {}) {
  return forward(after_slip(p, deposition_slip), T(slip - deposition_slip), X_d, in);
}

// Restored (deposition-time) position of a point laid down when the slip was `deposition_slip`
// and found at X after `slip`: restored by the slip after its deposition only.
template <class T>
Vec2<T> backward_to(const Params<T>& p, const T& deposition_slip, const T& slip, const Vec2<T>& X,
                    const Integration& in = {}) {
  return backward(after_slip(p, deposition_slip), T(slip - deposition_slip), X, in);
}

// Many points (columns of xy), OpenMP-parallel over points; thread-safe.
Eigen::Matrix2Xd forward(const Params<double>& p, double slip, const Eigen::Matrix2Xd& xy,
                         const Integration& in = {});
Eigen::Matrix2Xd backward(const Params<double>& p, double slip, const Eigen::Matrix2Xd& xy,
                          const Integration& in = {});

}  // namespace tridem::trishear
