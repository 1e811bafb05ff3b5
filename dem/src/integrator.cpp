// The integrator: velocity Verlet (paper eq. 4) as named half steps in one OpenMP region per
// advance(n): one pass over the blocks of discs per step (forces, half kicks, drift), neighbour-
// list rebuilds.
#include "integrator.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <exception>
#include <map>
#include <stdexcept>
#include <string>

#include <omp.h>

#include "forces.hpp"
#include "growth.hpp"
#include "neighbours.hpp"

namespace tridem::dem {

void set_damping(Simulation::State& s) {
  s.damp_explicit = s.p.viscosity * s.inv_m;
  s.damp_implicit = (1.0 + 0.5 * s.p.dt * s.damp_explicit.array()).inverse().matrix();
  index_mass_classes(s);
}

void index_mass_classes(Simulation::State& s) {
  // keyed by the three factors' bits: a class's table entries are its discs' own values, exactly
  std::map<std::array<std::uint64_t, 3>, int> classes;
  const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  s.mass_class.resize(static_cast<std::size_t>(s.n));
  s.class_inv_m.clear();
  s.class_damp_explicit.clear();
  s.class_damp_implicit.clear();
  for (int i = 0; i < s.n; ++i) {
    const auto [it, added] =
        classes.try_emplace({bits(s.inv_m[i]), bits(s.damp_explicit[i]), bits(s.damp_implicit[i])},
                            static_cast<int>(classes.size()));
    if (added) {
      s.class_inv_m.push_back(s.inv_m[i]);
      s.class_damp_explicit.push_back(s.damp_explicit[i]);
      s.class_damp_implicit.push_back(s.damp_implicit[i]);
    }
    s.mass_class[i] = it->second;
  }
  s.mass_classes = static_cast<int>(classes.size());
  const auto padded = static_cast<std::size_t>(std::max(s.mass_classes, kMassTableMin));
  for (auto* t : {&s.class_inv_m, &s.class_damp_explicit, &s.class_damp_implicit})
    t->resize(padded, 0.0);
}

void place_welded(Simulation::State& s) {
  const Eigen::Vector2d dir = block_direction(s);
  const Eigen::Vector2d hw_offset = slip_at(s, s.step) * dir,
                        hw_velocity = slip_sign(s.p.sense) * s.p.slip_per_step / s.p.dt * dir;
  for (int i : s.welded_idx) {
    const bool hw = s.kind[i] == static_cast<std::int8_t>(Kind::welded_hanging_wall);
    s.x.col(i) = hw ? Eigen::Vector2d(s.x0.col(i) + hw_offset) : Eigen::Vector2d(s.x0.col(i));
    s.v.col(i) = hw ? hw_velocity : Eigen::Vector2d::Zero();
    s.a.col(i).setZero();
  }
}

namespace {

// First half kick (explicit damping) and drift, v += dt/2 (a - nu v / m), x += dt v, of one
// coordinate of a disc or of a vector of lanes.
template <class Real>
[[gnu::always_inline]] inline void half_kick_drift(Real& v, Real& x, Real a, Real damp, Real h,
                                                   Real dt) {
  v = v + h * (a - damp * v);
  x = x + dt * v;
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

// The rigid blocks' positions at a step: hanging-wall discs at x0 + signed slip (cos, sin) dip,
// footwall discs at x0.
struct WeldedMotion {
  double offx, offy;
  WeldedMotion(const Simulation::State& s, long step) {
    const Eigen::Vector2d off = slip_at(s, step) * block_direction(s);
    offx = off.x();
    offy = off.y();
  }
};

// What one step's per-disc pass reads and writes (current order, x y interleaved).
struct StepArrays {
  const double* xc;  // positions at this step (all discs)
  double* xn;        // positions at the next step (drift), own blocks only
  double* v;
  double* a;
  const double* xref;
  const double* x0;
  const std::int32_t* mass_class;  // State::mass_class (the tables: StepConstants)
  const std::int8_t* kind;
};

StepArrays step_arrays(Simulation::State& s, const double* xc, double* xn) {
  return {xc,           xn, s.v.data(), s.a.data(), s.xref.data(), s.x0.data(), s.mass_class.data(),
          s.kind.data()};
}

// Squared displacement (px, py) - (rx, ry): the one expression of the list's displacement test,
// whether it runs in the step's pass or after it (exact_displacement2). Its largest value is
// taken with Lanes::max_nonnegative, in which a NaN (a position that is not a number) is larger
// than any number and stays, and Lanes::largest reports it as +inf: the list is then rebuilt,
// and the rebuild's state check stops the run (docs/dem.md "Blow-up"). An infinite position gives
// +inf or NaN, so it rebuilds too.
[[gnu::always_inline]] inline Lanes::Real displacement2(Lanes::Real px, Lanes::Real py,
                                                        Lanes::Real rx, Lanes::Real ry) {
  const Lanes::Real dx = px - rx, dy = py - ry;
  return dx * dx + dy * dy;
}

// The numbers of one step, broadcast to the lanes: dt, dt/2, g, and the hanging wall's offset at
// the next step (WeldedMotion); the mass classes' tables of 1/m and the damping factors, held in
// registers for the step.
struct StepConstants {
  Lanes::Real dt, h, g, offx, offy;
  Lanes::Table inv_m, damp_explicit, damp_implicit;
  StepConstants(const Simulation::State& s, const WeldedMotion& next)
      : dt(Lanes::broadcast(s.p.dt)),
        h(Lanes::broadcast(0.5 * s.p.dt)),
        g(Lanes::broadcast(s.p.gravity)),
        offx(Lanes::broadcast(next.offx)),
        offy(Lanes::broadcast(next.offy)),
        inv_m(Lanes::table(s.class_inv_m.data(), s.mass_classes)),
        damp_explicit(Lanes::table(s.class_damp_explicit.data(), s.mass_classes)),
        damp_implicit(Lanes::table(s.class_damp_implicit.data(), s.mass_classes)) {}
};

// The next step's half kick and drift of the lane group's free discs (from q.xc to q.xn, which
// may be the same array), the welded discs at their block's position at the next step. Raises
// max_d2 to the largest squared displacement: with kExact since the last list build (reading
// the reference positions), otherwise in this drift only (advance_steps sums those into a bound).
// The one code path of both the first step of advance() and the fused steps, so chunked and
// straight runs agree bitwise.
template <bool kExact>
[[gnu::always_inline]] inline void kick_drift(const StepArrays& q, const StepConstants& c, int i0,
                                              Lanes::Mask valid, Lanes::Mask free, Lanes::Real ax,
                                              Lanes::Real ay, Lanes::Real& vx, Lanes::Real& vy,
                                              Lanes::Real& max_d2) {
  using L = Lanes;
  const L::Real de = L::lookup(c.damp_explicit, q.mass_class + i0, valid);
  L::Real px, py, rx, ry;
  L::load_xy(q.xc + 2 * i0, valid, px, py);
  const L::Real px0 = px, py0 = py;
  half_kick_drift(vx, px, ax, de, c.h, c.dt);
  half_kick_drift(vy, py, ay, de, c.h, c.dt);
  if (free != valid) [[unlikely]] {  // welded discs sort last in their column: few groups hold any
    const L::Mask hanging =
        L::kind_is(q.kind + i0, static_cast<std::int8_t>(Kind::welded_hanging_wall), valid);
    L::Real wx, wy;
    L::load_xy(q.x0 + 2 * i0, valid, wx, wy);
    px = L::select(free, px, L::select(hanging, wx + c.offx, wx));
    py = L::select(free, py, L::select(hanging, wy + c.offy, wy));
  }
  L::store_xy(q.xn + 2 * i0, px, py, valid);
  if constexpr (kExact) {
    L::load_xy(q.xref + 2 * i0, valid, rx, ry);
  } else {
    rx = px0;
    ry = py0;
  }
  max_d2 = L::max_nonnegative(max_d2, L::select(valid, displacement2(px, py, rx, ry), L::zero()));
}

// One step of block b (eq. 4): forces at q.xc, the final half kick (implicit damping) to v(t);
// with kDrift also the next step's half kick and drift into q.xn (kick_drift<kExact>).
// kPerPair, kExternal: lane_forces' per-pair K and eps_b (State::per_pair) and external forces.
template <bool kDrift, bool kPerPair, bool kExact, bool kExternal>
void step_block(Simulation::State& s, const StepArrays& q, const StepConstants& c, int b, long step,
                const Segment* seg, int nseg, Lanes::Real& max_d2) {
  using L = Lanes;
  bool broke = false;
  for_lane_groups(s, b, [&](int i0, int slot0, L::Mask valid) {
    const LaneForces f = lane_forces<kPerPair, kExternal>(s, q.xc, i0, slot0, valid, seg, nseg);
    broke |= f.broke;
    const L::Mask free = L::kind_is(q.kind + i0, static_cast<std::int8_t>(Kind::free), valid);
    const L::Real inv_m = L::lookup(c.inv_m, q.mass_class + i0, valid),
                  di = L::lookup(c.damp_implicit, q.mass_class + i0, valid);
    const L::Real ax = f.fx * inv_m, ay = f.fy * inv_m - c.g;  // eq. 3: gravity along -y
    // a is read only after advance() returns (the next advance's first half kick, forces(),
    // checkpoints): the fused steps hand it on in registers, so only the last step stores it
    if constexpr (!kDrift) L::store_xy(q.a + 2 * i0, ax, ay, free);
    L::Real vx, vy;
    L::load_xy(q.v + 2 * i0, valid, vx, vy);
    vx = (vx + c.h * ax) * di;
    vy = (vy + c.h * ay) * di;
    if constexpr (kDrift) kick_drift<kExact>(q, c, i0, valid, free, ax, ay, vx, vy, max_d2);
    L::store_xy(q.v + 2 * i0, vx, vy, free);
  });
  if (broke) [[unlikely]]
    record_breaks(s, b, step);
}

// Software prefetch of block b's streams (its slots, positions, velocities, mass classes; the
// reference positions when the step reads them; the initial positions when it holds welded
// discs, whose drift places them from x0), kPrefetchBlocks blocks ahead of the block being
// stepped. Beyond the caches the step otherwise waits on memory: measured (docs/dem.md
// "Benchmark", "Software prefetch", 1 thread) 379,200 discs 0.96-1.06e8 -> 1.20-1.28e8
// particle-steps/s, 1,516,800 discs 6.0-6.5e7 -> 8.6-9.2e7; at 5,925 discs it cost 6 % (1 and
// 2 threads), at 23,700 nothing, so only models of at least kPrefetchMinDiscs discs prefetch. Every
// stream counts: without x0, its load held a fifth of the 1.5M-disc step's time (perf), 1.17e8
// against 1.29e8 with it (docs/dem.md "Benchmark"). A hint only: the numbers are the same (tested
// bitwise).
constexpr int kPrefetchBlocks = 8;  // 4: +10 %, 8: +25 %, 16: +20 % at 379,200 discs
constexpr int kPrefetchMinDiscs = 50000;
[[gnu::always_inline]] inline void prefetch_block(const Simulation::State& s, const StepArrays& q,
                                                  int b, bool exact) {
  constexpr std::size_t kLine = 64;
  auto read = [](const void* p, std::size_t bytes) {
    for (std::size_t o = 0; o < bytes; o += kLine)
      __builtin_prefetch(static_cast<const char*>(p) + o, 0, 0);
  };
  auto write = [](const void* p, std::size_t bytes) {
    for (std::size_t o = 0; o < bytes; o += kLine)
      __builtin_prefetch(static_cast<const char*>(p) + o, 1, 0);
  };
  const int s0 = s.block_offset[b], s1 = s.block_offset[b + 1], i0 = b * kLanes;
  const auto slots = static_cast<std::size_t>(s1 - s0);
  read(s.slot_j.data() + s0, sizeof(int) * slots);
  read(s.slot_R.data() + s0, sizeof(double) * slots);
  read(q.xc + 2 * i0, 2 * sizeof(double) * kLanes);
  write(q.v + 2 * i0, 2 * sizeof(double) * kLanes);
  write(q.xn + 2 * i0, 2 * sizeof(double) * kLanes);
  if (exact) read(q.xref + 2 * i0, 2 * sizeof(double) * kLanes);
  if (s.block_welded[b]) read(q.x0 + 2 * i0, 2 * sizeof(double) * kLanes);
  read(q.mass_class + i0, sizeof(std::int32_t) * kLanes);
}

// Step of blocks [b0, b1); the last step of advance() leaves the next drift to the next call.
// exact: the displacement test of this step's drift reads the reference positions (kick_drift).
template <bool kPerPair, bool kExternal>
void step_blocks(Simulation::State& s, const StepArrays& q, const StepConstants& c, int b0, int b1,
                 long step, const Segment* seg, int nseg, bool last, bool exact,
                 Lanes::Real& max_d2) {
  const bool prefetch = s.n >= kPrefetchMinDiscs;
  for (int b = b0; b < b1; ++b) {
    if (prefetch && b + kPrefetchBlocks < b1) prefetch_block(s, q, b + kPrefetchBlocks, exact);
    if (last)
      step_block<false, kPerPair, true, kExternal>(s, q, c, b, step, seg, nseg, max_d2);
    else if (exact)
      step_block<true, kPerPair, true, kExternal>(s, q, c, b, step, seg, nseg, max_d2);
    else
      step_block<true, kPerPair, false, kExternal>(s, q, c, b, step, seg, nseg, max_d2);
  }
}

// The largest squared displacement since the last list build of the discs of blocks [b0, b1)
// at positions q.xn (the displacement test after a pass that did not read the reference positions).
double exact_displacement2(const Simulation::State& s, const StepArrays& q, int b0, int b1) {
  using L = Lanes;
  L::Real max_d2 = L::zero();
  for (int b = b0; b < b1; ++b)
    for_lane_groups(s, b, [&](int i0, int, L::Mask valid) {
      L::Real px, py, rx, ry;
      L::load_xy(q.xn + 2 * i0, valid, px, py);
      L::load_xy(q.xref + 2 * i0, valid, rx, ry);
      max_d2 =
          L::max_nonnegative(max_d2, L::select(valid, displacement2(px, py, rx, ry), L::zero()));
    });
  return L::largest(max_d2);
}

// The first half kick and drift of advance(), in place, over blocks [b0, b1); returns the largest
// squared displacement since the last list build.
double first_kick_drift(Simulation::State& s, int b0, int b1, const StepConstants& c) {
  using L = Lanes;
  const StepArrays q = step_arrays(s, s.x.data(), s.x.data());
  L::Real max_d2 = L::zero();
  for (int b = b0; b < b1; ++b)
    for_lane_groups(s, b, [&](int i0, int, L::Mask valid) {
      const L::Mask free = L::kind_is(q.kind + i0, static_cast<std::int8_t>(Kind::free), valid);
      L::Real ax, ay, vx, vy;
      L::load_xy(q.a + 2 * i0, valid, ax, ay);
      L::load_xy(q.v + 2 * i0, valid, vx, vy);
      kick_drift<true>(q, c, i0, valid, free, ax, ay, vx, vy, max_d2);
      L::store_xy(q.v + 2 * i0, vx, vy, free);
    });
  return L::largest(max_d2);
}

// rebuild(s), whose exception (NonFiniteState) goes to `failure` instead: an exception must not
// leave an OpenMP region. Out of line and noexcept, so that the step loop holds no handler and
// compiles as it did before the guard.
[[gnu::noinline]] void rebuild_keeping_failure(Simulation::State& s,
                                               std::exception_ptr& failure) noexcept {
  try {
    rebuild(s);
  } catch (...) {
    failure = std::current_exception();
  }
}

int segments_at(const Simulation::State& s, long step, Segment seg[kWallSegments]) {
  return s.opt.walls ? wall_segments(s.geo, slip_at(s, step), wall_height(s), seg) : 0;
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
//
// The list is rebuilt when a disc has moved more than skin/2 since the last build (or the
// hanging wall has). Each thread keeps an upper bound on its discs' displacement since the
// build: the exact largest displacement when a pass measured it, plus the largest displacement
// of each drift since (the triangle inequality). While the bound stays below
// kExactFrom skin/2, the thread's discs cannot have moved skin/2, so its passes skip the
// reference positions (16 bytes a disc-step) and it reports 0; near that, it measures exactly.
// The rebuild steps, hence the results, are those of the exact test on every step.
void advance_steps(Simulation::State& s, long n) {
  if (n <= 0) return;
  const double half_skin2 = 0.25 * s.p.skin * s.p.skin;
  // far below 1: the bound's rounding (a few ulps a step) never reaches the margin
  constexpr double kExactFrom = 0.9;
  const double exact_from = kExactFrom * 0.5 * s.p.skin;
  const int threads = s.p.threads;
  // per thread and step parity: the largest squared displacement since the build (own cache line)
  constexpr int kPad = 8;
  std::vector<double> max_disp(2 * kPad * static_cast<std::size_t>(threads), 0.0);
  const long first = s.step;
  bool in_next = false;        // whether the current positions are in s.x_next (swapped at the end)
  std::exception_ptr failure;  // what a rebuild threw (NonFiniteState), rethrown after the region
#pragma omp parallel num_threads(threads)
  {
    const int nt = omp_get_num_threads(), t = omp_get_thread_num();
    int b0, b1;
    thread_blocks(s, t, nt, b0, b1);
    double* xc = s.x.data();
    double* xn = s.x_next.data();
    double slip_ref = s.slip_ref;
    long step = first;
    max_disp[kPad * 2 * t] =
        first_kick_drift(s, b0, b1, StepConstants(s, WeldedMotion(s, step + 1)));
    double bound = std::sqrt(max_disp[kPad * 2 * t]);  // of this thread's discs' |x - xref|
    double last_drift = 0;                             // the largest displacement of the last drift
    int parity = 0;
    bool swapped = false;
#pragma omp barrier
    for (long it = 0; it < n; ++it) {
      ++step;
      double moved2 = 0;
      for (int u = 0; u < nt; ++u) moved2 = std::max(moved2, max_disp[kPad * (2 * u + parity)]);
      const double wall_move = slip_at(s, step) - slip_ref;
      // written so that a NaN would rebuild too (Lanes::largest already reports one as +inf)
      if (!(moved2 <= half_skin2) || wall_move * wall_move > half_skin2) {
#pragma omp single
        {
          if (swapped) s.x.swap(s.x_next);
          s.step = step;
          rebuild_keeping_failure(s, failure);
        }
        // after the single's barrier every thread sees the failure and leaves the loop, with s.x
        // holding this step's positions and s.step this step
        if (failure) {
          swapped = false;
          break;
        }
        xc = s.x.data();
        xn = s.x_next.data();
        swapped = false;
        slip_ref = s.slip_ref;
        thread_blocks(s, t, nt, b0, b1);
        bound = 0;
      }
      Segment seg[kWallSegments];
      const int nseg = segments_at(s, step, seg);
      const StepArrays q = step_arrays(s, xc, xn);
      const StepConstants c(s, WeldedMotion(s, step + 1));
      const bool last = it + 1 == n;
      const bool exact =
          bound + 2 * last_drift >= exact_from;  // likely to reach the margin: measure
      Lanes::Real d2 = Lanes::zero();
      with_force_flags(s, [&]<bool kPerPair, bool kExternal>() {
        step_blocks<kPerPair, kExternal>(s, q, c, b0, b1, step, seg, nseg, last, exact, d2);
      });
      double reported = Lanes::largest(d2);
      if (!last && exact) {
        bound = std::sqrt(reported);
      } else if (!last) {
        last_drift = std::sqrt(reported);
        bound += last_drift;
        reported = 0;
        if (bound >= exact_from) {
          reported = exact_displacement2(s, q, b0, b1);
          bound = std::sqrt(reported);
        }
      }
      parity ^= 1;
      max_disp[kPad * (2 * t + parity)] = reported;
#pragma omp barrier
      if (!last) {
        std::swap(xc, xn);
        swapped = !swapped;
      }
    }
#pragma omp single
    in_next = swapped;
  }
  if (failure) std::rethrow_exception(failure);
  if (in_next) s.x.swap(s.x_next);
  s.step = first + n;
}

void Simulation::advance(long n) {
  if (n < 0) throw std::invalid_argument("advance n = " + std::to_string(n) + ": must be >= 0");
  if (grows(s_->p))
    advance_growing(*s_, n);
  else
    advance_steps(*s_, n);
}

}  // namespace tridem::dem
