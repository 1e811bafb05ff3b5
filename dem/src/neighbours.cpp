// Neighbours: cell grid, counting-sort binning, spatial renumbering, pair-list build; and the
// all-pairs contact search the tests check the list against (DESIGN section 2, "keep an
// all-pairs twin for tests").
#include "neighbours.hpp"

#include <limits>
#include <numeric>

#include "basement.hpp"

namespace tridem::dem {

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

void index_kinds(Simulation::State& s) {
  s.free_idx.clear();
  s.welded_idx.clear();
  for (int k = 0; k < s.n; ++k)
    (s.kind[k] == static_cast<std::int8_t>(Kind::free) ? s.free_idx : s.welded_idx).push_back(k);
}

namespace {

template <class T>
void permute(std::vector<T>& v, const std::vector<int>& new_to_old) {
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < new_to_old.size(); ++k) out[k] = v[new_to_old[k]];
  v.swap(out);
}
void permute(Eigen::Matrix2Xd& m, const std::vector<int>& new_to_old) { m = Eigen::Matrix2Xd(m(Eigen::all, new_to_old)); }
void permute(Eigen::VectorXd& m, const std::vector<int>& new_to_old) { m = Eigen::VectorXd(m(new_to_old)); }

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
  index_kinds(s);
}

}  // namespace

// Pairs (each once): every bond and, per free disc in index order, the unbonded discs within
// r_i + r_j + skin (free j > i, or any welded j). Welded-welded pairs are skipped (both
// prescribed). Each free disc then gets its entries (pair, sign) in pair order.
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
  // wall candidates: free discs within r + skin of a wall at the build
  s.wall_candidates.clear();
  if (s.opt.walls) {
    Segment seg[kWallSegments];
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

// ---- the all-pairs twin of the list (tests) --------------------------------------------------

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

}  // namespace tridem::dem
