// The integrator: velocity Verlet (paper eq. 4) as named half steps in one OpenMP region per
// advance(n); neighbour-list rebuilds, pair forces, the per-disc gather and the half kicks.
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

}  // namespace

// n velocity-Verlet steps (paper eq. 4) as named half steps: half kick, drift, move rigid
// boundaries, forces, half kick. Damping -nu v is explicit in the first half kick and
// semi-implicit in the second: v(t+dt) = (v' + dt/2 a) / (1 + dt nu / 2m). The final half kick
// of one step and the half kick + drift of the next are fused per disc (positions are no longer
// read once the pair forces are done). One parallel region for all n steps; every loop gives the
// threads fixed slabs and every disc sums its own forces in a fixed order, so the result does
// not depend on the thread count.
void advance_steps(Simulation::State& s, long n) {
  if (n <= 0) return;
  const double dt = s.p.dt, h = 0.5 * dt, half_skin2 = 0.25 * s.p.skin * s.p.skin;
  double max_disp2 = 0;
  int any_broke = 0;
  Segment seg[kWallSegments];
  int nseg = 0;
  auto kick_drift = [&](int i, double& d2) {
    double* v = s.v.data();
    double* x = s.x.data();
    const double* a = s.a.data();
    const double* xr = s.xref.data();
    const double de = s.damp_explicit[i];
    for (int c = 0; c < 2; ++c) {
      half_kick_drift(v[2 * i + c], x[2 * i + c], a[2 * i + c], de, h, dt);
      const double d = x[2 * i + c] - xr[2 * i + c];
      d2 += d * d;
    }
  };
#pragma omp parallel num_threads(s.p.threads)
  {
    {
      const int nf = static_cast<int>(s.free_idx.size());
#pragma omp for schedule(static) reduction(max : max_disp2)
      for (int q = 0; q < nf; ++q) {   // first half kick + drift
        double d2 = 0;
        kick_drift(s.free_idx[q], d2);
        max_disp2 = std::max(max_disp2, d2);
      }
    }
    for (long step = 0; step < n; ++step) {
#pragma omp single
      {
        ++s.step;
        place_welded(s);   // move rigid boundaries
        const double wall_move = s.step * s.p.slip_per_step - s.slip_ref;
        for (int i : s.welded_idx) max_disp2 = std::max(max_disp2, (s.x.col(i) - s.xref.col(i)).squaredNorm());
        if (max_disp2 > half_skin2 || wall_move * wall_move > half_skin2) rebuild(s);
        max_disp2 = 0;
        any_broke = 0;
        nseg = segments_now(s, seg);
      }
      {
        const int np = static_cast<int>(s.pi.size());
        const int nt = omp_get_num_threads(), t = omp_get_thread_num();
        // fixed slab per thread (the pair results do not depend on the slab boundaries)
        const int q0 = static_cast<int>(static_cast<long>(np) * t / nt);
        const int q1 = static_cast<int>(static_cast<long>(np) * (t + 1) / nt);
        const int broke = pair_forces(s, q0, q1);
#pragma omp atomic
        any_broke |= broke;
      }
#pragma omp barrier
      if (any_broke) {
#pragma omp single nowait
        record_breaks(s);
      }
      {
        const bool last = step + 1 == n;
        const int nf = static_cast<int>(s.free_idx.size());
        const int* __restrict free_idx = s.free_idx.data();
        const double* __restrict inv_m = s.inv_m.data();
        const double* __restrict di = s.damp_implicit.data();
        const double* __restrict de = s.damp_explicit.data();
        const double* __restrict xr = s.xref.data();
        double* __restrict x = s.x.data();
        double* __restrict v = s.v.data();
        double* __restrict a = s.a.data();
        const double g = s.p.gravity;
#pragma omp for schedule(static) reduction(max : max_disp2)
        for (int q = 0; q < nf; ++q) {   // forces, final half kick (+ next half kick and drift)
          const int i = free_idx[q];
          const Eigen::Vector2d f = disc_force(s, i, seg, nseg);
          const double ax = f.x() * inv_m[i], ay = f.y() * inv_m[i] - g;   // eq. 3: gravity along -y
          a[2 * i] = ax;
          a[2 * i + 1] = ay;
          double vx = (v[2 * i] + h * ax) * di[i], vy = (v[2 * i + 1] + h * ay) * di[i];
          if (!last) {
            half_kick_drift(vx, x[2 * i], ax, de[i], h, dt);
            half_kick_drift(vy, x[2 * i + 1], ay, de[i], h, dt);
            const double dx = x[2 * i] - xr[2 * i], dy = x[2 * i + 1] - xr[2 * i + 1];
            max_disp2 = std::max(max_disp2, dx * dx + dy * dy);
          }
          v[2 * i] = vx;
          v[2 * i + 1] = vy;
        }
      }
    }
  }
}

void Simulation::advance(long n) {
  if (n < 0) throw std::invalid_argument("advance n = " + std::to_string(n) + ": must be >= 0");
  advance_steps(*s_, n);
}

}  // namespace tridem::dem
