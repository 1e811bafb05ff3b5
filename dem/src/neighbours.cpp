// Neighbours: cell grid, counting-sort binning, spatial renumbering, pair-list build; and the
// all-pairs contact search the tests check the list against (docs/dem.md, "keep an
// all-pairs twin for tests").
#include "neighbours.hpp"

#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "basement.hpp"
#include "finite.hpp"

namespace tridem::dem {

CellGrid make_grid(const Eigen::Matrix2Xd& x, double size) {
  if (!x.allFinite()) [[unlikely]] {
    Eigen::Index k = 0;
    while (x.col(k).allFinite()) ++k;
    throw std::invalid_argument("cell grid position[" + std::to_string(k) + "] = (" +
                                std::to_string(x(0, k)) + ", " + std::to_string(x(1, k)) +
                                "): must be finite");
  }
  CellGrid g;
  g.size = size;
  const Eigen::Vector2d lo = x.rowwise().minCoeff(), hi = x.rowwise().maxCoeff();
  g.x0 = lo.x();
  g.y0 = lo.y();
  // counted in double: the extent of far points (or their difference, which may overflow to
  // inf) would not fit an int
  double nx = std::floor((hi.x() - lo.x()) / size) + 1,
         ny = std::floor((hi.y() - lo.y()) / size) + 1;
  const double most = std::max(kMaxCellsFloor, kMaxCellsPerPoint * static_cast<double>(x.cols()));
  if (nx * ny > most) [[unlikely]] {
    double& longer = nx >= ny ? nx : ny;
    double& shorter = nx >= ny ? ny : nx;
    shorter = std::min(shorter, std::floor(std::sqrt(most)));
    longer = std::max(1.0, std::floor(most / shorter));
  }
  g.nx = static_cast<int>(nx);
  g.ny = static_cast<int>(ny);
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
void permute(Eigen::Matrix2Xd& m, const std::vector<int>& new_to_old) {
  m = Eigen::Matrix2Xd(m(Eigen::all, new_to_old));
}
void permute(Eigen::VectorXd& m, const std::vector<int>& new_to_old) {
  m = Eigen::VectorXd(m(new_to_old));
}

// Renumbers the discs column of cells by column of cells, so that neighbours are near in memory;
// within a column, by their partner count at the last build (most first), so that the eight
// discs of a block have about as many slots and little padding. Any order gives the same physics;
// this one is a function of the state only (the counts come from the last build, which a
// checkpoint's list restores), so a resumed run renumbers as the uninterrupted one.
void renumber(Simulation::State& s) {
  const CellGrid g = make_grid(s.x, 2.0 * s.p.max_radius() + s.p.skin);
  const CellBins bins = bin_discs(g, s.x);
  std::vector<int> new_to_old = bins.members;
  for (int cx = 0; cx < g.nx; ++cx)  // a column's discs are one run of the cell order
    std::stable_sort(new_to_old.begin() + bins.start[g.index(cx, 0)],
                     new_to_old.begin() + bins.start[g.index(cx + 1, 0)],
                     [&](int a, int b) { return s.partners[a] > s.partners[b]; });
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
  permute(s.layer, new_to_old);
  permute(s.disc_K, new_to_old);
  permute(s.orig, new_to_old);
  permute(s.partners, new_to_old);
  permute(s.mass_class, new_to_old);
  for (int k = 0; k < s.n; ++k) s.cur[s.orig[k]] = k;
  index_kinds(s);
}

}  // namespace

// Pairs (each once): every bond, then, per free disc in index order, the unbonded discs within
// r_i + r_j + skin (free j > i, or any welded j). Welded-welded pairs are skipped (both
// prescribed). Each free disc then gets a slot per pair it is in, in pair order, so that its force
// sum runs in a fixed order whatever the thread count.
void build_list(Simulation::State& s) {
  const int n = s.n;
  const double skin = s.p.skin;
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
  // the pairs: i, j (current ids), signed R as in slot_R, bond id or -1
  std::vector<int> pi, pj, pbond;
  std::vector<double> pR;
  for (auto* v : {&pi, &pj, &pbond}) v->reserve(nb + n);
  pR.reserve(nb + n);
  auto add_pair = [&](int i, int j, double signed_R, int bond) {
    pi.push_back(i);
    pj.push_back(j);
    pR.push_back(signed_R);
    pbond.push_back(bond);
  };
  // per_pair: a pair's K (the bond's, or the discs' series constant) and break extension eps_b R
  const auto K_of = [&](int q) {
    return pbond[q] >= 0 ? s.bK[pbond[q]] : pair_K(s.disc_K[pi[q]], s.disc_K[pj[q]]);
  };
  const auto break_of = [&](int q) {
    return pbond[q] >= 0 ? s.bstrain[pbond[q]] * s.brest[pbond[q]] : 0.0;
  };
  for (int b = 0; b < nb; ++b)
    add_pair(s.cur[s.bi[b]], s.cur[s.bj[b]], s.bbreak[b] < 0 ? s.brest[b] : -s.brest[b], b);

  const CellGrid g = make_grid(s.xref, 2.0 * s.p.max_radius() + skin);
  const CellBins bins = bin_discs(g, s.xref);
  const double* xr = s.xref.data();
  const double* rad = s.r.data();
  for (int i = 0; i < n; ++i) {
    if (!is_free(i)) continue;
    const double xi = xr[2 * i], yi = xr[2 * i + 1];
    for_each_near(g, bins, bins.cell[i], [&](int j) {
      if (j == i || (is_free(j) && j < i)) return;
      const double ddx = xr[2 * j] - xi, ddy = xr[2 * j + 1] - yi, cut = rad[i] + rad[j] + skin;
      if (ddx * ddx + ddy * ddy >= cut * cut) return;
      bool bonded = false;
      for (int k = bstart[i]; k < bstart[i + 1]; ++k) bonded |= (bpartner[k] == j);
      if (!bonded) add_pair(i, j, -(rad[i] + rad[j]), -1);
    });
  }
  const int np = static_cast<int>(pi.size());

  // slots: each free disc's pairs in pair order, lanes of a block padded to its longest list
  const int nblocks = (n + kLanes - 1) / kLanes;
  std::vector<int> count(static_cast<std::size_t>(nblocks) * kLanes, 0);
  for (int q = 0; q < np; ++q) {
    if (is_free(pi[q])) ++count[pi[q]];
    if (is_free(pj[q])) ++count[pj[q]];
  }
  s.block_offset.assign(nblocks + 1, 0);
  s.block_work_end.assign(nblocks, 0);
  long work = 0;
  for (int b = 0; b < nblocks; ++b) {
    const int longest =
        *std::max_element(count.begin() + b * kLanes, count.begin() + (b + 1) * kLanes);
    s.block_offset[b + 1] = s.block_offset[b] + longest * kLanes;
    work += longest + 1;  // slots, plus the lanes' own update
    s.block_work_end[b] = work;
  }
  const int nslots = s.block_offset[nblocks];
  s.slot_j.resize(nslots);
  s.slot_R.assign(nslots, 0.0);
  s.slot_bond.assign(nslots, -2);
  s.slot_K.assign(s.per_pair ? nslots : 0, 0.0);
  s.slot_break.assign(s.per_pair ? nslots : 0, 0.0);
  for (int b = 0; b < nblocks; ++b)
    for (int k = s.block_offset[b]; k < s.block_offset[b + 1]; ++k)
      s.slot_j[k] = std::min(b * kLanes + (k - s.block_offset[b]) % kLanes, n - 1);
  std::fill(count.begin(), count.end(), 0);
  auto add_slot = [&](int i, int j, int q) {
    const int b = i / kLanes, k = s.block_offset[b] + count[i]++ * kLanes + i % kLanes;
    s.slot_j[k] = j;
    s.slot_R[k] = pR[q];
    s.slot_bond[k] = pbond[q];
    if (s.per_pair) {
      s.slot_K[k] = K_of(q);
      s.slot_break[k] = break_of(q);
    }
  };
  for (int q = 0; q < np; ++q) {
    if (is_free(pi[q])) add_slot(pi[q], pj[q], q);
    if (is_free(pj[q])) add_slot(pj[q], pi[q], q);
  }
  s.partners.assign(count.begin(), count.begin() + n);
  s.block_welded.assign(nblocks, 0);
  for (int i : s.welded_idx) s.block_welded[i / kLanes] = 1;
  s.x_next.resize(2, n);
  // wall candidates: free discs within r + skin of a wall at the build
  s.near_wall.assign(n, 0);
  s.block_near_wall.assign(nblocks, 0);
  if (s.opt.walls) {
    Segment seg[kWallSegments];
    const int ns = wall_segments(s.geo, s.slip_ref, wall_height(s), seg);
    for (int i : s.free_idx) {
      const double px = xr[2 * i], py = xr[2 * i + 1], reach = rad[i] + skin;
      for (int w = 0; w < ns; ++w) {
        Segment sw = seg[w];
        sw.include_end = true;
        double qx, qy;
        closest_on_segment(sw, px, py, qx, qy);
        if ((px - qx) * (px - qx) + (py - qy) * (py - qy) < reach * reach) {
          s.near_wall[i] = s.block_near_wall[i / kLanes] = 1;
          break;
        }
      }
    }
  }
  ++s.rebuilds;
}

void rebuild(Simulation::State& s) {
  require_finite(s);
  renumber(s);
  s.xref = s.x;
  s.slip_ref = slip_at(s, s.step);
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
  for (int b = 0; b + 1 < static_cast<int>(s.block_offset.size()); ++b)
    for (int k = s.block_offset[b]; k < s.block_offset[b + 1]; ++k) {
      const int i = b * kLanes + (k - s.block_offset[b]) % kLanes, j = s.slot_j[k];
      if (s.slot_bond[k] == -1 && owns_pair(s, i, j) &&
          (s.x.col(j) - s.x.col(i)).norm() < -s.slot_R[k]) {
        const int a = s.orig[i], c = s.orig[j];
        out.emplace_back(std::min(a, c), std::max(a, c));
      }
    }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace tridem::dem
