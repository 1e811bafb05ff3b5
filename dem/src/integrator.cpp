// The integrator: velocity Verlet (paper eq. 4) as named half steps in one OpenMP region per
// advance(n): one pass over the blocks of discs per step (forces, half kicks, drift), neighbour-
// list rebuilds.
#include "integrator.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <omp.h>

#include "forces.hpp"
#include "neighbours.hpp"

namespace tridem::dem {

void set_damping(Simulation::State& s) {
  s.damp_explicit = s.p.viscosity * s.inv_m;
  s.damp_implicit = (1.0 + 0.5 * s.p.dt * s.damp_explicit.array()).inverse().matrix();
}

void place_welded(Simulation::State& s) {
  const Eigen::Vector2d dir = s.geo.up_dip();
  const Eigen::Vector2d hw_offset = s.step * s.p.slip_per_step * dir, hw_velocity = s.p.slip_per_step / s.p.dt * dir;
  for (int i : s.welded_idx) {
    const bool hw = s.kind[i] == static_cast<std::int8_t>(Kind::welded_hanging_wall);
    s.x.col(i) = hw ? Eigen::Vector2d(s.x0.col(i) + hw_offset) : Eigen::Vector2d(s.x0.col(i));
    s.v.col(i) = hw ? hw_velocity : Eigen::Vector2d::Zero();
    s.a.col(i).setZero();
  }
}

namespace {

// First half kick (explicit damping) and drift of one coordinate; the one code path for both
// the first step of advance() and the fused steps, so chunked and straight runs agree bitwise.
inline void half_kick_drift(double& v, double& x, double a, double damp, double h, double dt) {
  v += h * (a - damp * v);
  x += dt * v;
}

// Blocks [b0, b1) of thread t of nt: equal shares of the blocks' work (whatever the shares, the
// results are the same).
void thread_blocks(const Simulation::State& s, int t, int nt, int& b0, int& b1) {
  const std::vector<long>& end = s.block_work_end;
  const long total = end.empty() ? 0 : end.back();
  auto first_after = [&](int u) {
    const long target = total * u / nt;
    return static_cast<int>(std::upper_bound(end.begin(), end.end(), target - 1) - end.begin());
  };
  b0 = t == 0 ? 0 : first_after(t);
  b1 = t + 1 == nt ? static_cast<int>(end.size()) : first_after(t + 1);
}

// The rigid blocks' positions at a step: hanging-wall discs at x0 + slip (cos, sin) dip, footwall
// discs at x0.
struct WeldedMotion {
  double offx, offy;
  WeldedMotion(const Simulation::State& s, long step) {
    const Eigen::Vector2d off = step * s.p.slip_per_step * s.geo.up_dip();
    offx = off.x();
    offy = off.y();
  }
};

// What one step's per-disc pass reads and writes (current order, x y interleaved).
struct StepArrays {
  const double* xc;          // positions at this step (all discs)
  double* xn;                // positions at the next step (drift), own blocks only
  double* v;
  double* a;
  const double* xref;
  const double* x0;
  const double* inv_m;
  const double* damp_implicit;
  const double* damp_explicit;
  const std::int8_t* kind;
};

StepArrays step_arrays(Simulation::State& s, const double* xc, double* xn) {
  return {xc, xn, s.v.data(), s.a.data(), s.xref.data(), s.x0.data(), s.inv_m.data(), s.damp_implicit.data(),
          s.damp_explicit.data(), s.kind.data()};
}

// One step of block b (eq. 4): forces at xc, final half kick (implicit damping) to v(t); with
// kDrift also the next step's half kick and drift into xn (welded discs: their block's position
// at the next step), and raises max_d2 to the largest squared displacement of the block's discs
// since the last list build (at the next step's positions).
template <bool kDrift>
void step_block(Simulation::State& s, const StepArrays& q, int b, long step, const WeldedMotion& next,
                const Segment* seg, int nseg, Lanes::Real& max_d2) {
  using L = Lanes;
  const L::Real dt = L::broadcast(s.p.dt), h = L::broadcast(0.5 * s.p.dt), g = L::broadcast(s.p.gravity);
  const L::Real offx = L::broadcast(next.offx), offy = L::broadcast(next.offy);
  bool broke = false;
  for_lane_groups(s, b, [&](int i0, int slot0, L::Mask valid) {
    const LaneForces f = lane_forces(s, q.xc, i0, slot0, valid, seg, nseg);
    broke |= f.broke;
    const L::Mask free = L::kind_is(q.kind + i0, static_cast<std::int8_t>(Kind::free), valid);
    const L::Real inv_m = L::load(q.inv_m + i0, valid), di = L::load(q.damp_implicit + i0, valid);
    const L::Real ax = f.fx * inv_m, ay = f.fy * inv_m - g;   // eq. 3: gravity along -y
    L::store_xy(q.a + 2 * i0, ax, ay, free);
    L::Real vx, vy, px, py;
    L::load_xy(q.v + 2 * i0, valid, vx, vy);
    L::load_xy(q.xc + 2 * i0, valid, px, py);
    vx = (vx + h * ax) * di;
    vy = (vy + h * ay) * di;
    if constexpr (kDrift) {
      const L::Real de = L::load(q.damp_explicit + i0, valid);
      vx = vx + h * (ax - de * vx);   // half_kick_drift
      vy = vy + h * (ay - de * vy);
      px = px + dt * vx;
      py = py + dt * vy;
      const L::Mask hanging = L::kind_is(q.kind + i0, static_cast<std::int8_t>(Kind::welded_hanging_wall), valid);
      L::Real wx, wy, rx, ry;
      L::load_xy(q.x0 + 2 * i0, valid, wx, wy);
      px = L::select(free, px, L::select(hanging, wx + offx, wx));
      py = L::select(free, py, L::select(hanging, wy + offy, wy));
      L::store_xy(q.xn + 2 * i0, px, py, valid);
      L::load_xy(q.xref + 2 * i0, valid, rx, ry);
      const L::Real dx = px - rx, dy = py - ry;
      max_d2 = L::max(max_d2, L::select(valid, dx * dx + dy * dy, L::zero()));
    }
    L::store_xy(q.v + 2 * i0, vx, vy, free);
  });
  if (broke) [[unlikely]] record_breaks(s, b, step);
}

// The first half kick and drift of advance() (in place), and the welded discs at the next step.
double kick_drift_blocks(Simulation::State& s, int b0, int b1, const WeldedMotion& next) {
  const double dt = s.p.dt, h = 0.5 * dt;
  double* x = s.x.data();
  double* v = s.v.data();
  const double* a = s.a.data();
  const double* xr = s.xref.data();
  double max_d2 = 0;
  for (int i = b0 * kLanes; i < std::min(s.n, b1 * kLanes); ++i) {
    if (s.kind[i] == static_cast<std::int8_t>(Kind::free)) {
      for (int c = 0; c < 2; ++c) half_kick_drift(v[2 * i + c], x[2 * i + c], a[2 * i + c], s.damp_explicit[i], h, dt);
    } else {
      const bool hanging = s.kind[i] == static_cast<std::int8_t>(Kind::welded_hanging_wall);
      x[2 * i] = hanging ? s.x0(0, i) + next.offx : s.x0(0, i);
      x[2 * i + 1] = hanging ? s.x0(1, i) + next.offy : s.x0(1, i);
    }
    double d2 = 0;
    for (int c = 0; c < 2; ++c) {
      const double d = x[2 * i + c] - xr[2 * i + c];
      d2 += d * d;
    }
    max_d2 = std::max(max_d2, d2);
  }
  return max_d2;
}

int segments_at(const Simulation::State& s, long step, Segment seg[kWallSegments]) {
  return s.opt.walls ? wall_segments(s.geo, step * s.p.slip_per_step, wall_height(s), seg) : 0;
}

}  // namespace

// n velocity-Verlet steps (paper eq. 4) as named half steps: half kick, drift, move rigid
// boundaries, forces, half kick. Damping -nu v is explicit in the first half kick and
// semi-implicit in the second: v(t+dt) = (v' + dt/2 a) / (1 + dt nu / 2m). Each step is one pass
// over the blocks of discs: forces at this step's positions, the final half kick, and the next
// step's half kick and drift, written to the other position buffer (the partners' positions are
// still being read), then one barrier. One parallel region for all n steps; threads own fixed
// slabs of blocks and every disc sums its own forces in a fixed order, so the result does not
// depend on the thread count.
void advance_steps(Simulation::State& s, long n) {
  if (n <= 0) return;
  const double half_skin2 = 0.25 * s.p.skin * s.p.skin;
  const int threads = s.p.threads;
  // per thread and step parity: the largest squared displacement since the build (own cache line)
  constexpr int kPad = 8;
  std::vector<double> max_disp(2 * kPad * static_cast<std::size_t>(threads), 0.0);
  const long first = s.step;
  bool in_next = false;   // whether the current positions are in s.x_next (swapped at the end)
#pragma omp parallel num_threads(threads)
  {
    const int nt = omp_get_num_threads(), t = omp_get_thread_num();
    int b0, b1;
    thread_blocks(s, t, nt, b0, b1);
    double* xc = s.x.data();
    double* xn = s.x_next.data();
    double slip_ref = s.slip_ref;
    long step = first;
    max_disp[kPad * 2 * t] = kick_drift_blocks(s, b0, b1, WeldedMotion(s, step + 1));
    int parity = 0;
    bool swapped = false;
#pragma omp barrier
    for (long it = 0; it < n; ++it) {
      ++step;
      double moved2 = 0;
      for (int u = 0; u < nt; ++u) moved2 = std::max(moved2, max_disp[kPad * (2 * u + parity)]);
      const double wall_move = step * s.p.slip_per_step - slip_ref;
      if (moved2 > half_skin2 || wall_move * wall_move > half_skin2) {
#pragma omp single
        {
          if (swapped) s.x.swap(s.x_next);
          s.step = step;
          rebuild(s);
        }
        xc = s.x.data();
        xn = s.x_next.data();
        swapped = false;
        slip_ref = s.slip_ref;
        thread_blocks(s, t, nt, b0, b1);
      }
      Segment seg[kWallSegments];
      const int nseg = segments_at(s, step, seg);
      const StepArrays q = step_arrays(s, xc, xn);
      const bool last = it + 1 == n;
      const WeldedMotion next(s, step + 1);
      Lanes::Real d2 = Lanes::zero();
      for (int b = b0; b < b1; ++b) {
        if (last) step_block<false>(s, q, b, step, next, seg, nseg, d2);
        else step_block<true>(s, q, b, step, next, seg, nseg, d2);
      }
      parity ^= 1;
      max_disp[kPad * (2 * t + parity)] = Lanes::max_of(d2);
#pragma omp barrier
      if (!last) {
        std::swap(xc, xn);
        swapped = !swapped;
      }
    }
#pragma omp single
    in_next = swapped;
  }
  if (in_next) s.x.swap(s.x_next);
  s.step = first + n;
}

void Simulation::advance(long n) {
  if (n < 0) throw std::invalid_argument("advance n = " + std::to_string(n) + ": must be >= 0");
  advance_steps(*s_, n);
}

}  // namespace tridem::dem
