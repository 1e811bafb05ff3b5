// Bonded-disc DEM engine. Physics: Finch, Hardy & Gawthorpe (2003) section 2, eqs. 1-4.
// Speed (DESIGN section 6): struct of arrays, spatial renumbering at every neighbour-list build,
// a per-particle (gather) list with a skin so that each disc sums its own forces in a fixed
// order: results are bitwise independent of the thread count, with no atomics.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <istream>
#include <limits>
#include <numeric>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <omp.h>

#include "dem/simulation.hpp"
#include "state.hpp"

namespace tridem::dem {
namespace {

using Vec2 = Eigen::Vector2d;

struct Segment { Vec2 a, b; bool include_end = true; };

// Rigid basement surfaces at slip s (DESIGN section 3: hanging wall left of the tip, moving
// up-dip by s (cos d, sin d)). Returns footwall top, hanging-wall top, exposed fault face,
// left side wall (moves with the hanging wall), right side wall (fixed).
int wall_segments(const Geometry& g, double s, double wall_height, Segment out[5]) {
  const double c = std::cos(g.fault_dip_rad), sn = std::sin(g.fault_dip_rad);
  const Vec2 tip(g.tip_x, g.tip_y);
  const Vec2 moved = tip + s * Vec2(c, sn);
  const Vec2 hw_left = Vec2(0.0, g.basement_top_y) + s * Vec2(c, sn);
  int k = 0;
  out[k++] = {tip, Vec2(g.width, g.basement_top_y), true};
  out[k++] = {hw_left, moved, true};
  // The moved tip is a convex corner shared with the hanging-wall top: count it once.
  if (s > 0) out[k++] = {tip, moved, false};
  out[k++] = {hw_left, hw_left + Vec2(0.0, wall_height), true};
  out[k++] = {Vec2(g.width, g.basement_top_y), Vec2(g.width, g.basement_top_y + wall_height), true};
  return k;
}

// Closest point of segment to p; returns false when the closest point is an excluded end.
inline bool closest_on_segment(const Segment& sg, double px, double py, double& qx, double& qy) {
  const double ex = sg.b.x() - sg.a.x(), ey = sg.b.y() - sg.a.y();
  const double len2 = ex * ex + ey * ey;
  double t = len2 > 0 ? ((px - sg.a.x()) * ex + (py - sg.a.y()) * ey) / len2 : 0.0;
  if (t >= 1.0) {
    if (!sg.include_end) return false;
    t = 1.0;
  }
  if (t < 0.0) t = 0.0;
  qx = sg.a.x() + t * ex;
  qy = sg.a.y() + t * ey;
  return true;
}

double wall_height(const Simulation::State& s) { return 10.0 * s.thickness + 100.0; }

// Hanging-wall motion: up-dip, (cos dip, sin dip) per unit slip.
Vec2 up_dip(const Simulation::State& s) { return Vec2(std::cos(s.geo.fault_dip_rad), std::sin(s.geo.fault_dip_rad)); }

// ---- spatial renumbering and neighbour list -------------------------------------------------

struct CellGrid {
  double x0 = 0, y0 = 0, size = 1;
  int nx = 1, ny = 1;
  int cell_of(double x, double y) const {
    int cx = static_cast<int>((x - x0) / size), cy = static_cast<int>((y - y0) / size);
    cx = std::clamp(cx, 0, nx - 1);
    cy = std::clamp(cy, 0, ny - 1);
    return cy * nx + cx;
  }
};

CellGrid make_grid(const Eigen::Matrix2Xd& x, double size) {
  CellGrid g;
  g.size = size;
  const Eigen::Vector2d lo = x.rowwise().minCoeff(), hi = x.rowwise().maxCoeff();
  g.x0 = lo.x();
  g.y0 = lo.y();
  g.nx = std::max(1, static_cast<int>((hi.x() - lo.x()) / size) + 1);
  g.ny = std::max(1, static_cast<int>((hi.y() - lo.y()) / size) + 1);
  return g;
}

// Counting sort of discs into the cells of g: members[start[c] .. start[c+1]) are the discs of
// cell c, in index order; cell[i] is disc i's cell.
struct CellBins {
  std::vector<int> cell, start, members;
};
CellBins bin_discs(const CellGrid& g, const Eigen::Matrix2Xd& x) {
  const int n = static_cast<int>(x.cols());
  CellBins b;
  b.cell.resize(n);
  b.start.assign(g.nx * g.ny + 1, 0);
  for (int i = 0; i < n; ++i) {
    b.cell[i] = g.cell_of(x(0, i), x(1, i));
    ++b.start[b.cell[i] + 1];
  }
  std::partial_sum(b.start.begin(), b.start.end(), b.start.begin());
  b.members.resize(n);
  std::vector<int> fill(b.start.begin(), b.start.end() - 1);
  for (int i = 0; i < n; ++i) b.members[fill[b.cell[i]]++] = i;
  return b;
}

template <class T>
void permute(std::vector<T>& v, const std::vector<int>& new_to_old) {
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < new_to_old.size(); ++k) out[k] = v[new_to_old[k]];
  v.swap(out);
}
void permute(Eigen::Matrix2Xd& m, const std::vector<int>& new_to_old) {
  Eigen::Matrix2Xd out(2, m.cols());
  for (std::size_t k = 0; k < new_to_old.size(); ++k) out.col(k) = m.col(new_to_old[k]);
  m.swap(out);
}
void permute(Eigen::VectorXd& m, const std::vector<int>& new_to_old) {
  Eigen::VectorXd out(m.size());
  for (std::size_t k = 0; k < new_to_old.size(); ++k) out[k] = m[new_to_old[k]];
  m.swap(out);
}

// Sort discs by cell (row-major) so that neighbours are near in memory.
void renumber(Simulation::State& s) {
  const CellGrid g = make_grid(s.x, 2.0 * kMaxRadius + s.p.skin);
  const std::vector<int> new_to_old = bin_discs(g, s.x).members;
  permute(s.x, new_to_old);
  permute(s.v, new_to_old);
  permute(s.a, new_to_old);
  permute(s.x0, new_to_old);
  permute(s.r, new_to_old);
  permute(s.m, new_to_old);
  permute(s.inv_m, new_to_old);
  permute(s.damp_explicit, new_to_old);
  permute(s.damp_implicit, new_to_old);
  permute(s.kind, new_to_old);
  permute(s.bed, new_to_old);
  permute(s.orig, new_to_old);
  for (int k = 0; k < s.n; ++k) s.cur[s.orig[k]] = k;
  s.free_idx.clear();
  s.welded_idx.clear();
  for (int k = 0; k < s.n; ++k)
    (s.kind[k] == static_cast<std::int8_t>(Kind::free) ? s.free_idx : s.welded_idx).push_back(k);
}

// Builds the pair list from xref / slip_ref only, so that a loaded checkpoint rebuilds it
// exactly. Pairs (each once): every bond (fixed for the run) and, per free disc in index order,
// the unbonded discs within r_i + r_j + skin (free j > i, or any welded j). Welded-welded pairs
// are skipped (both prescribed). Each free disc then gets its entries (pair, sign) in pair order.
void build_list(Simulation::State& s) {
  const int n = s.n;
  const double skin = s.p.skin, eps = s.p.breaking_strain;
  const auto is_free = [&](int i) { return s.kind[i] == static_cast<std::int8_t>(Kind::free); };
  // bond adjacency in current ids (to exclude bonded pairs from the contacts)
  std::vector<int> bstart(n + 1, 0);
  const int nb = static_cast<int>(s.bi.size());
  for (int b = 0; b < nb; ++b) {
    ++bstart[s.cur[s.bi[b]] + 1];
    ++bstart[s.cur[s.bj[b]] + 1];
  }
  std::partial_sum(bstart.begin(), bstart.end(), bstart.begin());
  std::vector<int> bpartner(bstart[n]);
  {
    std::vector<int> fill(bstart.begin(), bstart.end() - 1);
    for (int b = 0; b < nb; ++b) {
      const int ci = s.cur[s.bi[b]], cj = s.cur[s.bj[b]];
      bpartner[fill[ci]++] = cj;
      bpartner[fill[cj]++] = ci;
    }
  }
  s.pi.clear(); s.pj.clear(); s.pR.clear(); s.pepsR.clear(); s.ptension.clear(); s.pbond.clear();
  auto add_pair = [&](int i, int j, double R, double epsR, double tension, int bond) {
    s.pi.push_back(i); s.pj.push_back(j); s.pR.push_back(R); s.pepsR.push_back(epsR);
    s.ptension.push_back(tension); s.pbond.push_back(bond);
  };
  for (int b = 0; b < nb; ++b)
    add_pair(s.cur[s.bi[b]], s.cur[s.bj[b]], s.brest[b], eps * s.brest[b], s.bbreak[b] < 0 ? 1.0 : 0.0, b);

  const CellGrid g = make_grid(s.xref, 2.0 * kMaxRadius + skin);
  const CellBins bins = bin_discs(g, s.xref);
  const std::vector<int>& cell = bins.cell;
  const std::vector<int>& cstart = bins.start;
  const std::vector<int>& cmembers = bins.members;
  const double* xr = s.xref.data();
  const double* rad = s.r.data();
  for (int i = 0; i < n; ++i) {
    if (!is_free(i)) continue;
    const int ci = cell[i], cx = ci % g.nx, cy = ci / g.nx;
    const double xi = xr[2 * i], yi = xr[2 * i + 1];
    for (int dy = -1; dy <= 1; ++dy) {
      const int yy = cy + dy;
      if (yy < 0 || yy >= g.ny) continue;
      for (int dx = -1; dx <= 1; ++dx) {
        const int xx = cx + dx;
        if (xx < 0 || xx >= g.nx) continue;
        const int c = yy * g.nx + xx;
        for (int q = cstart[c]; q < cstart[c + 1]; ++q) {
          const int j = cmembers[q];
          if (j == i || (is_free(j) && j < i)) continue;
          const double ddx = xr[2 * j] - xi, ddy = xr[2 * j + 1] - yi, cut = rad[i] + rad[j] + skin;
          if (ddx * ddx + ddy * ddy >= cut * cut) continue;
          bool bonded = false;
          for (int k = bstart[i]; k < bstart[i + 1]; ++k) bonded |= (bpartner[k] == j);
          if (!bonded) add_pair(i, j, rad[i] + rad[j], 0.0, 0.0, -1);
        }
      }
    }
  }
  // Pair order = order of the lower disc index (stable: bonds before contacts of the same disc).
  // Threads take contiguous pair slabs and disc slabs, so with this order a thread's pair forces
  // are mostly gathered by the same thread (bond order would scatter them over every disc and
  // make the two cores trade cache lines every step).
  const int np = static_cast<int>(s.pi.size());
  {
    std::vector<int> order(np);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return std::min(s.pi[a], s.pj[a]) < std::min(s.pi[b], s.pj[b]);
    });
    const auto reorder = [&](auto& v) {
      auto w = v;
      for (int q = 0; q < np; ++q) w[q] = v[order[q]];
      v.swap(w);
    };
    reorder(s.pi); reorder(s.pj); reorder(s.pR); reorder(s.pepsR); reorder(s.ptension);
    reorder(s.pbond);
  }
  s.pfx.assign(np, 0.0);
  s.pfy.assign(np, 0.0);
  // entries per free disc, in pair order
  s.estart.assign(n + 1, 0);
  for (int q = 0; q < np; ++q) {
    if (is_free(s.pi[q])) ++s.estart[s.pi[q] + 1];
    if (is_free(s.pj[q])) ++s.estart[s.pj[q] + 1];
  }
  std::partial_sum(s.estart.begin(), s.estart.end(), s.estart.begin());
  s.epair.resize(s.estart[n]);
  s.esign.resize(s.estart[n]);
  {
    std::vector<int> fill(s.estart.begin(), s.estart.end() - 1);
    for (int q = 0; q < np; ++q) {
      if (is_free(s.pi[q])) { s.epair[fill[s.pi[q]]] = q; s.esign[fill[s.pi[q]]++] = 1.0; }
      if (is_free(s.pj[q])) { s.epair[fill[s.pj[q]]] = q; s.esign[fill[s.pj[q]]++] = -1.0; }
    }
  }
  // wall candidates
  s.wall_candidates.clear();
  if (s.opt.walls) {
    Segment seg[5];
    const int ns = wall_segments(s.geo, s.slip_ref, wall_height(s), seg);
    for (int i : s.free_idx) {
      const double px = xr[2 * i], py = xr[2 * i + 1];
      double best = std::numeric_limits<double>::infinity();
      for (int w = 0; w < ns; ++w) {
        Segment sw = seg[w];
        sw.include_end = true;
        double qx, qy;
        closest_on_segment(sw, px, py, qx, qy);
        best = std::min(best, std::hypot(px - qx, py - qy));
      }
      if (best < rad[i] + skin) s.wall_candidates.push_back(i);
    }
  }
  s.near_wall.assign(n, 0);
  for (int i : s.wall_candidates) s.near_wall[i] = 1;
  ++s.rebuilds;
}

void rebuild(Simulation::State& s) {
  renumber(s);
  s.xref = s.x;
  s.slip_ref = s.step * s.p.slip_per_step;
  build_list(s);
}

// Pair forces, paper eq. 1: F = K (r - R) along the line of centres (> 0 attracts) for an intact
// bond; repulsion only (r < R) for a broken bond or a contact. The bond breaks, irreversibly, the
// first time r - R > eps_b R: checked here, every step. Branch-free so that it vectorises;
// returns nonzero if a bond broke in [q0, q1) (the caller records the step).
inline int pair_forces(Simulation::State& s, int q0, int q1) {
  const double K = s.p.spring_constant;
  const double* __restrict x = s.x.data();
  const int* __restrict pi = s.pi.data();
  const int* __restrict pj = s.pj.data();
  const double* __restrict pR = s.pR.data();
  const double* __restrict pe = s.pepsR.data();
  double* __restrict pt = s.ptension.data();
  double* __restrict pfx = s.pfx.data();
  double* __restrict pfy = s.pfy.data();
  double any = 0;
#pragma omp simd reduction(+ : any)
  for (int q = q0; q < q1; ++q) {
    const int i = pi[q], j = pj[q];
    const double dx = x[2 * j] - x[2 * i], dy = x[2 * j + 1] - x[2 * i + 1];
    const double r = std::sqrt(dx * dx + dy * dy);
    const double ext = r - pR[q];
    const double t = pt[q];                        // 1 intact bond, 0 broken bond or contact
    const double broke = ext > pe[q] ? t : 0.0;
    const double t2 = t - broke;
    pt[q] = t2;
    any += broke;
    const double f = K * ext;
    const double fa = f < 0.0 ? f : t2 * f;         // tension only while intact
    const double over_r = fa / r;
    pfx[q] = over_r * dx;
    pfy[q] = over_r * dy;
  }
  return any > 0 ? 1 : 0;
}

// Records the step of bonds that broke this step (tension flag cleared, break step unset).
void record_breaks(Simulation::State& s) {
  for (std::size_t q = 0; q < s.pbond.size(); ++q) {
    const int b = s.pbond[q];
    if (b >= 0 && s.ptension[q] == 0.0 && s.bbreak[b] < 0) {
      s.bbreak[b] = s.step;
      ++s.nbroken;
    }
  }
}

// Repulsion K (r_i - d) of the basement surfaces and side walls on disc i (d = distance to a
// segment), along the normal.
Eigen::Vector2d wall_force(const Simulation::State& s, int i, const Segment* seg, int nseg) {
  const double xi = s.x(0, i), yi = s.x(1, i), ri = s.r[i];
  double fx = 0, fy = 0;
  for (int w = 0; w < nseg; ++w) {
    double qx, qy;
    if (!closest_on_segment(seg[w], xi, yi, qx, qy)) continue;
    const double dx = xi - qx, dy = yi - qy, d = std::sqrt(dx * dx + dy * dy);
    if (d < ri && d > 0) {
      const double f = s.p.spring_constant * (ri - d) / d;
      fx += f * dx;
      fy += f * dy;
    }
  }
  return Eigen::Vector2d(fx, fy);
}

// Sum of a free disc's pair forces (in entry order: fixed, whatever the thread count) and wall
// forces; returns a = F/m + g (eq. 3, gravity along -y).
inline Eigen::Vector2d disc_acceleration(const Simulation::State& s, int i, const Segment* seg, int nseg) {
  const int* __restrict ep = s.epair.data();
  const double* __restrict es = s.esign.data();
  const double* __restrict pfx = s.pfx.data();
  const double* __restrict pfy = s.pfy.data();
  double fx = 0, fy = 0;
  for (int e = s.estart[i]; e < s.estart[i + 1]; ++e) {
    fx += es[e] * pfx[ep[e]];
    fy += es[e] * pfy[ep[e]];
  }
  if (s.near_wall[i]) [[unlikely]] {
    const Eigen::Vector2d w = wall_force(s, i, seg, nseg);
    fx += w.x();
    fy += w.y();
  }
  return Eigen::Vector2d(fx * s.inv_m[i], fy * s.inv_m[i] - s.p.gravity);
}

int segments_now(const Simulation::State& s, Segment* seg) {
  return s.opt.walls ? wall_segments(s.geo, s.step * s.p.slip_per_step, wall_height(s), seg) : 0;
}

// a at the current positions, for every free disc (construction).
void compute_forces(Simulation::State& s) {
  Segment seg[5];
  const int nseg = segments_now(s, seg);
  if (pair_forces(s, 0, static_cast<int>(s.pi.size()))) record_breaks(s);
  for (int i : s.free_idx) s.a.col(i) = disc_acceleration(s, i, seg, nseg);
}

void place_welded(Simulation::State& s) {
  const Vec2 dir = up_dip(s);
  const Vec2 hw_offset = s.step * s.p.slip_per_step * dir, hw_velocity = s.p.slip_per_step / s.p.dt * dir;
  for (int i : s.welded_idx) {
    const bool hw = s.kind[i] == static_cast<std::int8_t>(Kind::welded_hanging_wall);
    s.x.col(i) = hw ? Vec2(s.x0.col(i) + hw_offset) : Vec2(s.x0.col(i));
    s.v.col(i) = hw ? hw_velocity : Vec2::Zero();
    s.a.col(i).setZero();
  }
}

// First half kick (explicit damping) and drift of one coordinate; the one code path for both
// the first step of advance() and the fused steps, so chunked and straight runs agree bitwise.
inline void half_kick_drift(double& v, double& x, double a, double damp, double h, double dt) {
  v += h * (a - damp * v);
  x += dt * v;
}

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
  Segment seg[5];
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
        const int* __restrict estart = s.estart.data();
        const int* __restrict ep = s.epair.data();
        const double* __restrict es = s.esign.data();
        const double* __restrict pfx = s.pfx.data();
        const double* __restrict pfy = s.pfy.data();
        const double* __restrict inv_m = s.inv_m.data();
        const double* __restrict di = s.damp_implicit.data();
        const double* __restrict de = s.damp_explicit.data();
        const double* __restrict xr = s.xref.data();
        const std::uint8_t* __restrict near_wall = s.near_wall.data();
        double* __restrict x = s.x.data();
        double* __restrict v = s.v.data();
        double* __restrict a = s.a.data();
        const double g = s.p.gravity;
#pragma omp for schedule(static) reduction(max : max_disp2)
        for (int q = 0; q < nf; ++q) {   // forces, final half kick (+ next half kick and drift)
          const int i = free_idx[q];
          double fx = 0, fy = 0;
          for (int e = estart[i]; e < estart[i + 1]; ++e) {   // fixed order: deterministic
            fx += es[e] * pfx[ep[e]];
            fy += es[e] * pfy[ep[e]];
          }
          if (near_wall[i]) [[unlikely]] {
            const Eigen::Vector2d w = wall_force(s, i, seg, nseg);
            fx += w.x();
            fy += w.y();
          }
          const double ax = fx * inv_m[i], ay = fy * inv_m[i] - g;   // eq. 3: gravity along -y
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

template <class F>
Eigen::Matrix2Xd to_original(const Simulation::State& s, const Eigen::Matrix2Xd& m, F&&) {
  Eigen::Matrix2Xd out(2, s.n);
  for (int k = 0; k < s.n; ++k) out.col(s.orig[k]) = m.col(k);
  return out;
}
Eigen::Matrix2Xd to_original(const Simulation::State& s, const Eigen::Matrix2Xd& m) {
  return to_original(s, m, 0);
}

void check_dt(const Simulation::State& s) {
  const double limit = s.p.dt_safety * 2.0 /
                       std::sqrt((s.max_bonds + 1) * s.p.spring_constant / s.m.minCoeff());
  if (s.p.dt > limit) {
    std::ostringstream msg;
    msg.precision(6);
    msg << "dt = " << s.p.dt << ": unstable for this assembly: must be <= dt_safety * "
        << "2/sqrt(z K/m_min) = " << limit << " (z = " << s.max_bonds + 1
        << " = most bonds on one disc + 1, m_min = " << s.m.minCoeff() << ")";
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

// ---- construction ------------------------------------------------------------------------------

Simulation::Simulation() : s_(std::make_unique<State>()) {}
Simulation::Simulation(const Params& p, const Assembly& a) : Simulation(p, a, SetupOptions{}) {}

Simulation::Simulation(const Params& p, const Assembly& asmb, const SetupOptions& opt)
    : s_(std::make_unique<State>()) {
  p.validate();
  const int n = static_cast<int>(asmb.radius.size());
  if (n <= 0 || asmb.position.cols() != n)
    throw std::invalid_argument("assembly = " + std::to_string(asmb.position.cols()) +
                                " positions / " + std::to_string(n) +
                                " radii: needs the same number (> 0) of each");
  if (!(asmb.width > 0)) throw std::invalid_argument("assembly.width = " + std::to_string(asmb.width) + ": must be > 0");
  State& s = *s_;
  s.p = p;
  s.opt = opt;
  s.n = n;
  s.geo.width = asmb.width;
  s.geo.basement_top_y = 0.0;
  s.geo.tip_x = 0.5 * asmb.width;
  s.geo.tip_y = 0.0;
  s.geo.fault_dip_rad = p.fault_dip;
  s.thickness = asmb.thickness > 0 ? asmb.thickness
                                   : (asmb.position.row(1).transpose() + asmb.radius).maxCoeff();
  s.x = asmb.position;
  s.x0 = asmb.position;
  s.v = Eigen::Matrix2Xd::Zero(2, n);
  s.a = Eigen::Matrix2Xd::Zero(2, n);
  s.r = asmb.radius;
  s.m.resize(n);
  for (int i = 0; i < n; ++i)
    s.m[i] = p.unit_mass ? 1.0 : p.density * 3.14159265358979323846 * s.r[i] * s.r[i];
  s.inv_m = s.m.cwiseInverse();
  s.damp_explicit = p.viscosity * s.inv_m;
  s.damp_implicit = (1.0 + 0.5 * p.dt * s.damp_explicit.array()).inverse().matrix();
  s.kind.assign(n, static_cast<std::int8_t>(Kind::free));
  s.bed.assign(n, 0);
  s.orig.resize(n);
  s.cur.resize(n);
  std::iota(s.orig.begin(), s.orig.end(), 0);
  std::iota(s.cur.begin(), s.cur.end(), 0);

  const double c = std::cos(s.geo.fault_dip_rad), sn = std::sin(s.geo.fault_dip_rad);
  for (int i = 0; i < n; ++i) {
    const double xi = s.x(0, i), yi = s.x(1, i);
    const double layer = s.thickness / p.beds;
    s.bed[i] = std::clamp(static_cast<int>(std::floor(yi / layer)), 0, p.beds - 1);
    if (!opt.weld) continue;
    // Welded: centre within weld_distance of the basement top or of a side wall.
    const bool near_base = yi - s.geo.basement_top_y < p.weld_distance;
    const bool near_left = xi < p.weld_distance, near_right = xi > asmb.width - p.weld_distance;
    if (near_left) s.kind[i] = static_cast<std::int8_t>(Kind::welded_hanging_wall);
    else if (near_right) s.kind[i] = static_cast<std::int8_t>(Kind::welded_footwall);
    else if (near_base) {
      // hanging wall = left of / above the fault line through the tip (fault-normal FY > 0)
      const double fy = -(xi - s.geo.tip_x) * sn + (yi - s.geo.tip_y) * c;
      s.kind[i] = static_cast<std::int8_t>(fy > 0 ? Kind::welded_hanging_wall : Kind::welded_footwall);
    }
  }

  // Bonds between settled neighbours with gap < bond_gap (r_i + r_j); pairs of two welded
  // discs are left unbonded (both are prescribed, such a bond would never be evaluated).
  if (opt.bond) {
    const double reach = 2.0 * kMaxRadius * (1.0 + p.bond_gap);
    const CellGrid g = make_grid(s.x, reach);
    const CellBins bins = bin_discs(g, s.x);
    const std::vector<int>& cell = bins.cell;
    const std::vector<int>& cstart = bins.start;
    const std::vector<int>& members = bins.members;
    std::vector<int> nbonds(n, 0);
    for (int i = 0; i < n; ++i) {
      const int cx = cell[i] % g.nx, cy = cell[i] / g.nx;
      std::vector<int> partners;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = cx + dx, yy = cy + dy;
          if (xx < 0 || yy < 0 || xx >= g.nx || yy >= g.ny) continue;
          const int cc = yy * g.nx + xx;
          for (int q = cstart[cc]; q < cstart[cc + 1]; ++q) {
            const int j = members[q];
            if (j <= i) continue;
            if (s.kind[i] != 0 && s.kind[j] != 0) continue;
            const double d = (s.x.col(j) - s.x.col(i)).norm(), sum = s.r[i] + s.r[j];
            if (d - sum < p.bond_gap * sum) partners.push_back(j);
          }
        }
      std::sort(partners.begin(), partners.end());
      for (int j : partners) {
        const double d = (s.x.col(j) - s.x.col(i)).norm();
        s.bi.push_back(i);
        s.bj.push_back(j);
        s.brest.push_back(p.equilibrium == Equilibrium::settled ? d : s.r[i] + s.r[j]);
        s.bbreak.push_back(-1);
        ++nbonds[i];
        ++nbonds[j];
      }
    }
    s.max_bonds = n ? *std::max_element(nbonds.begin(), nbonds.end()) : 0;
  }
  check_dt(s);
  rebuild(s);
  place_welded(s);
  compute_forces(s);
}

Simulation::Simulation(const Simulation& o) : s_(std::make_unique<State>(*o.s_)) {}
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(const Simulation& o) {
  if (this != &o) s_ = std::make_unique<State>(*o.s_);
  return *this;
}
Simulation& Simulation::operator=(Simulation&&) noexcept = default;
Simulation::~Simulation() = default;

// ---- accessors ---------------------------------------------------------------------------------

const Params& Simulation::params() const { return s_->p; }
const Geometry& Simulation::geometry() const { return s_->geo; }
long Simulation::step() const { return s_->step; }
double Simulation::slip() const { return s_->step * s_->p.slip_per_step; }
double Simulation::time() const { return s_->step * s_->p.dt; }
int Simulation::particle_count() const { return s_->n; }
Eigen::Matrix2Xd Simulation::positions() const { return to_original(*s_, s_->x); }
Eigen::Matrix2Xd Simulation::velocities() const { return to_original(*s_, s_->v); }
Eigen::Matrix2Xd Simulation::initial_positions() const { return to_original(*s_, s_->x0); }
Eigen::Matrix2Xd Simulation::forces() const {
  Eigen::Matrix2Xd f(2, s_->n);
  for (int k = 0; k < s_->n; ++k) f.col(s_->orig[k]) = s_->a.col(k) * s_->m[k];
  return f;
}
Eigen::VectorXd Simulation::radii() const {
  Eigen::VectorXd out(s_->n);
  for (int k = 0; k < s_->n; ++k) out[s_->orig[k]] = s_->r[k];
  return out;
}
Eigen::VectorXd Simulation::masses() const {
  Eigen::VectorXd out(s_->n);
  for (int k = 0; k < s_->n; ++k) out[s_->orig[k]] = s_->m[k];
  return out;
}
std::vector<Kind> Simulation::kinds() const {
  std::vector<Kind> out(s_->n);
  for (int k = 0; k < s_->n; ++k) out[s_->orig[k]] = static_cast<Kind>(s_->kind[k]);
  return out;
}
std::vector<int> Simulation::beds() const {
  std::vector<int> out(s_->n);
  for (int k = 0; k < s_->n; ++k) out[s_->orig[k]] = s_->bed[k];
  return out;
}
Bonds Simulation::bonds() const { return Bonds{s_->bi, s_->bj, s_->brest, s_->bbreak}; }
std::size_t Simulation::broken_bond_count() const { return static_cast<std::size_t>(s_->nbroken); }
std::size_t Simulation::bond_count() const { return s_->bi.size(); }
double Simulation::mean_bonds_per_particle() const { return 2.0 * s_->bi.size() / s_->n; }
int Simulation::max_coordination() const { return s_->max_bonds; }
double Simulation::critical_dt() const {
  return 2.0 / std::sqrt((s_->max_bonds + 1) * s_->p.spring_constant / s_->m.minCoeff());
}
long Simulation::neighbour_rebuilds() const { return s_->rebuilds; }
void Simulation::set_threads(int threads) {
  if (threads < 1) throw std::invalid_argument("threads = " + std::to_string(threads) + ": must be >= 1");
  s_->p.threads = threads;
}

double Simulation::kinetic_energy() const {
  double e = 0;
  for (int i : s_->free_idx) e += 0.5 * s_->m[i] * s_->v.col(i).squaredNorm();
  return e;
}
double Simulation::max_free_speed() const {
  double v2 = 0;
  for (int i : s_->free_idx) v2 = std::max(v2, s_->v.col(i).squaredNorm());
  return std::sqrt(v2);
}

double Simulation::potential_energy() const {
  const State& s = *s_;
  const double K = s.p.spring_constant;
  double e = 0;
  for (std::size_t b = 0; b < s.bi.size(); ++b) {
    const int i = s.cur[s.bi[b]], j = s.cur[s.bj[b]];
    const double ext = (s.x.col(j) - s.x.col(i)).norm() - s.brest[b];
    if (s.bbreak[b] < 0 || ext < 0) e += 0.5 * K * ext * ext;
  }
  for (int i : s.free_idx) e += s.m[i] * s.p.gravity * s.x(1, i);
  for (std::size_t q = 0; q < s.pi.size(); ++q) {   // contacts
    if (s.pbond[q] >= 0) continue;
    const double ext = (s.x.col(s.pj[q]) - s.x.col(s.pi[q])).norm() - s.pR[q];
    if (ext < 0) e += 0.5 * K * ext * ext;
  }
  if (s.opt.walls) {
    Segment seg[5];
    const int ns = wall_segments(s.geo, slip(), wall_height(s), seg);
    for (int i : s.free_idx)
      for (int w = 0; w < ns; ++w) {
        double qx, qy;
        if (!closest_on_segment(seg[w], s.x(0, i), s.x(1, i), qx, qy)) continue;
        const double d = std::hypot(s.x(0, i) - qx, s.x(1, i) - qy);
        if (d < s.r[i]) e += 0.5 * K * (s.r[i] - d) * (s.r[i] - d);
      }
  }
  return e;
}

void Simulation::set_velocities(const Eigen::Matrix2Xd& vel) {
  if (vel.cols() != s_->n)
    throw std::invalid_argument("velocities = " + std::to_string(vel.cols()) +
                                " columns: must equal the particle count " + std::to_string(s_->n));
  for (int k = 0; k < s_->n; ++k)
    if (s_->kind[k] == 0) s_->v.col(k) = vel.col(s_->orig[k]);
}

void Simulation::advance(long n) {
  if (n < 0) throw std::invalid_argument("advance n = " + std::to_string(n) + ": must be >= 0");
  advance_steps(*s_, n);
}

// ---- basement geometry -------------------------------------------------------------------------

double Simulation::basement_depth() const { return std::max(10.0, 0.25 * s_->thickness); }

std::vector<Eigen::Vector2d> Simulation::footwall_outline() const {
  const Geometry& g = s_->geo;
  const double depth = basement_depth();
  const double run = (g.tip_y - (g.basement_top_y - depth)) / std::tan(g.fault_dip_rad);
  return {Vec2(g.tip_x - run, g.basement_top_y - depth), Vec2(g.width, g.basement_top_y - depth),
          Vec2(g.width, g.basement_top_y), Vec2(g.tip_x, g.tip_y)};
}

std::vector<Eigen::Vector2d> Simulation::hanging_wall_outline() const {
  const Geometry& g = s_->geo;
  const double depth = basement_depth();
  const double c = std::cos(g.fault_dip_rad), sn = std::sin(g.fault_dip_rad), s = slip();
  const double run = (g.tip_y - (g.basement_top_y - depth)) / std::tan(g.fault_dip_rad);
  // The block left of the fault, translated up-dip by the slip; below, it is drawn down to
  // y = -depth along the fault line (which passes through (tip_x - run, -depth) for any slip).
  const Vec2 off = s * Vec2(c, sn);
  (void)c;
  std::vector<Vec2> out{Vec2(off.x(), g.basement_top_y - depth), Vec2(g.tip_x - run, g.basement_top_y - depth),
                        Vec2(g.tip_x, g.tip_y) + off, Vec2(0.0, g.basement_top_y) + off};
  return out;
}

double Simulation::height_above_basement(const Eigen::Vector2d& p) const {
  const Geometry& g = s_->geo;
  const double c = std::cos(g.fault_dip_rad), sn = std::sin(g.fault_dip_rad), s = slip();
  // Fault-normal coordinate: > 0 on the hanging-wall side of the (fixed) fault line.
  const double fy = -(p.x() - g.tip_x) * sn + (p.y() - g.tip_y) * c;
  const double fx = (p.x() - g.tip_x) * c + (p.y() - g.tip_y) * sn;
  if (fy > 0) {
    // hanging-wall side: the block's top is at y = s sin(dip) up to the moved tip (fx <= s)
    if (fx <= s) return p.y() - (g.basement_top_y + s * sn);
    return std::hypot(fx - s, fy);   // above/beyond the moved tip, outside the block
  }
  // footwall side: footwall top at y = 0, exposed hanging-wall fault face for 0 < fx < s
  const double above_fw = p.y() - g.basement_top_y;
  if (fx > 0 && fx < s) return std::min(above_fw, -fy);
  return above_fw;
}

// ---- observer state ----------------------------------------------------------------------------

void Simulation::record_window_start(long start_step) { s_->window_starts[start_step] = positions(); }
const Eigen::Matrix2Xd* Simulation::window_start(long start_step) const {
  auto it = s_->window_starts.find(start_step);
  return it == s_->window_starts.end() ? nullptr : &it->second;
}
void Simulation::forget_window_start(long start_step) { s_->window_starts.erase(start_step); }

// ---- contacts for tests ------------------------------------------------------------------------

std::vector<std::pair<int, int>> Simulation::overlapping_contacts_all_pairs() const {
  const State& s = *s_;
  std::vector<std::vector<int>> bonded(s.n);
  for (std::size_t b = 0; b < s.bi.size(); ++b) {
    bonded[s.bi[b]].push_back(s.bj[b]);
    bonded[s.bj[b]].push_back(s.bi[b]);
  }
  const Eigen::Matrix2Xd x = positions();
  const Eigen::VectorXd r = radii();
  const std::vector<Kind> kind = kinds();
  std::vector<std::pair<int, int>> out;
  for (int i = 0; i < s.n; ++i)
    for (int j = i + 1; j < s.n; ++j) {
      if (kind[i] != Kind::free && kind[j] != Kind::free) continue;
      if (std::find(bonded[i].begin(), bonded[i].end(), j) != bonded[i].end()) continue;
      if ((x.col(j) - x.col(i)).norm() < r[i] + r[j]) out.emplace_back(i, j);
    }
  return out;
}

std::vector<std::pair<int, int>> Simulation::overlapping_contacts_verlet() const {
  const State& s = *s_;
  std::vector<std::pair<int, int>> out;
  for (std::size_t q = 0; q < s.pi.size(); ++q)
    if (s.pbond[q] < 0 && (s.x.col(s.pj[q]) - s.x.col(s.pi[q])).norm() < s.pR[q]) {
      const int a = s.orig[s.pi[q]], b = s.orig[s.pj[q]];
      out.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(out.begin(), out.end());
  return out;
}

// ---- checkpoint --------------------------------------------------------------------------------

namespace {

constexpr char kMagic[16] = "TRIDEM-DEM-CK01";

// The Effect::trajectory parameters (dem/params.hpp) and the set-up; observers, steps and threads
// may differ on resume.
std::vector<double> fingerprint(const Params& p, const SetupOptions& o) {
  std::vector<double> fp = trajectory_values(p);
  fp.insert(fp.end(), {double(o.bond), double(o.weld), double(o.walls)});
  return fp;
}

struct Writer {
  std::ostream& os;
  template <class T> void pod(const T& v) { os.write(reinterpret_cast<const char*>(&v), sizeof(T)); }
  template <class T> void vec(const std::vector<T>& v) {
    pod<std::uint64_t>(v.size());
    if (!v.empty()) os.write(reinterpret_cast<const char*>(v.data()), sizeof(T) * v.size());
  }
  void mat(const Eigen::Matrix2Xd& m) {
    pod<std::uint64_t>(m.cols());
    os.write(reinterpret_cast<const char*>(m.data()), sizeof(double) * m.size());
  }
  void vecd(const Eigen::VectorXd& m) {
    pod<std::uint64_t>(m.size());
    os.write(reinterpret_cast<const char*>(m.data()), sizeof(double) * m.size());
  }
};

[[noreturn]] void bad_checkpoint(const std::string& why) {
  throw std::invalid_argument("checkpoint = <stream>: " + why);
}

struct Reader {
  std::istream& is;
  std::uint64_t limit;
  template <class T> T pod() {
    T v{};
    is.read(reinterpret_cast<char*>(&v), sizeof(T));
    if (!is) bad_checkpoint("truncated");
    return v;
  }
  std::uint64_t size() {
    const auto n = pod<std::uint64_t>();
    if (n > limit) bad_checkpoint("corrupt (array size " + std::to_string(n) + ")");
    return n;
  }
  template <class T> std::vector<T> vec() {
    std::vector<T> v(size());
    if (!v.empty()) is.read(reinterpret_cast<char*>(v.data()), sizeof(T) * v.size());
    if (!is) bad_checkpoint("truncated");
    return v;
  }
  Eigen::Matrix2Xd mat() {
    Eigen::Matrix2Xd m(2, size());
    is.read(reinterpret_cast<char*>(m.data()), sizeof(double) * m.size());
    if (!is) bad_checkpoint("truncated");
    return m;
  }
  Eigen::VectorXd vecd() {
    Eigen::VectorXd m(size());
    is.read(reinterpret_cast<char*>(m.data()), sizeof(double) * m.size());
    if (!is) bad_checkpoint("truncated");
    return m;
  }
};

}  // namespace

void Simulation::save_checkpoint(std::ostream& os) const {
  const State& s = *s_;
  Writer w{os};
  os.write(kMagic, sizeof kMagic);
  w.vec(fingerprint(s.p, s.opt));
  w.pod(s.n);
  w.pod(s.step);
  w.pod(s.thickness);
  w.pod(s.geo);
  w.mat(s.x); w.mat(s.v); w.mat(s.a); w.mat(s.x0); w.mat(s.xref);
  w.vecd(s.r); w.vecd(s.m);
  w.vec(s.kind); w.vec(s.bed); w.vec(s.orig);
  w.vec(s.bi); w.vec(s.bj); w.vec(s.brest); w.vec(s.bbreak);
  w.pod(s.nbroken); w.pod(s.max_bonds); w.pod(s.slip_ref); w.pod(s.rebuilds);
  w.pod<std::uint64_t>(s.window_starts.size());
  for (const auto& [step, pos] : s.window_starts) { w.pod(step); w.mat(pos); }
  os.write(kMagic, sizeof kMagic);   // trailer: detects truncation at the very end
  if (!os) throw std::runtime_error("checkpoint: write failed");
}

Simulation Simulation::load_checkpoint(std::istream& is, const Params& p) {
  p.validate();
  char magic[sizeof kMagic];
  is.read(magic, sizeof magic);
  if (!is || std::memcmp(magic, kMagic, sizeof magic) != 0) bad_checkpoint("not a tridem DEM checkpoint");
  Reader rd{is, 1ull << 32};
  const std::vector<double> fp = rd.vec<double>();
  // SetupOptions are the last three entries of the fingerprint.
  if (fp.size() < 3) bad_checkpoint("corrupt header");
  SetupOptions opt{fp[fp.size() - 3] != 0, fp[fp.size() - 2] != 0, fp[fp.size() - 1] != 0};
  if (fp != fingerprint(p, opt)) bad_checkpoint("written with other parameters than the ones given");
  Simulation sim;
  State& s = *sim.s_;
  s.p = p;
  s.opt = opt;
  s.n = rd.pod<int>();
  s.step = rd.pod<long>();
  s.thickness = rd.pod<double>();
  s.geo = rd.pod<Geometry>();
  s.x = rd.mat(); s.v = rd.mat(); s.a = rd.mat(); s.x0 = rd.mat(); s.xref = rd.mat();
  s.r = rd.vecd(); s.m = rd.vecd();
  s.kind = rd.vec<std::int8_t>(); s.bed = rd.vec<int>(); s.orig = rd.vec<int>();
  s.bi = rd.vec<int>(); s.bj = rd.vec<int>(); s.brest = rd.vec<double>(); s.bbreak = rd.vec<long>();
  s.nbroken = rd.pod<long>(); s.max_bonds = rd.pod<int>(); s.slip_ref = rd.pod<double>();
  s.rebuilds = rd.pod<long>();
  const auto nw = rd.pod<std::uint64_t>();
  if (nw > 100000) bad_checkpoint("corrupt window count");
  for (std::uint64_t k = 0; k < nw; ++k) {
    const long step = rd.pod<long>();
    s.window_starts[step] = rd.mat();
  }
  is.read(magic, sizeof magic);
  if (!is || std::memcmp(magic, kMagic, sizeof magic) != 0) bad_checkpoint("truncated");
  const auto n = static_cast<long>(s.n);
  if (n <= 0 || s.x.cols() != n || s.v.cols() != n || s.a.cols() != n || s.x0.cols() != n ||
      s.xref.cols() != n || s.r.size() != n || s.m.size() != n || long(s.kind.size()) != n ||
      long(s.bed.size()) != n || long(s.orig.size()) != n || s.bi.size() != s.bj.size() ||
      s.bi.size() != s.brest.size() || s.bi.size() != s.bbreak.size())
    bad_checkpoint("inconsistent array sizes");
  s.cur.assign(n, -1);
  for (int k = 0; k < s.n; ++k) {
    if (s.orig[k] < 0 || s.orig[k] >= s.n || s.cur[s.orig[k]] != -1) bad_checkpoint("corrupt permutation");
    s.cur[s.orig[k]] = k;
  }
  for (std::size_t b = 0; b < s.bi.size(); ++b)
    if (s.bi[b] < 0 || s.bj[b] < 0 || s.bi[b] >= s.n || s.bj[b] >= s.n) bad_checkpoint("corrupt bond");
  s.inv_m = s.m.cwiseInverse();
  s.damp_explicit = p.viscosity * s.inv_m;
  s.damp_implicit = (1.0 + 0.5 * p.dt * s.damp_explicit.array()).inverse().matrix();
  s.free_idx.clear();
  s.welded_idx.clear();
  for (int k = 0; k < s.n; ++k) (s.kind[k] == 0 ? s.free_idx : s.welded_idx).push_back(k);
  build_list(s);
  --s.rebuilds;   // restoring the list is not a rebuild of the run
  return sim;
}

}  // namespace tridem::dem
