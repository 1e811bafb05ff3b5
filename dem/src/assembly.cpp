// Deposition of the cover (Finch et al. 2003, section 2.1: "positioned at random in an enclosed
// rectangular box and allowed to settle under gravity until the void space is minimised").
#include "dem/assembly.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

#include "dem/measures.hpp"
#include "dem/simulation.hpp"

namespace tridem::dem {
namespace {

// std::mt19937_64's output sequence is fixed by the standard; the distributions are not, so
// uniform variates are made here to keep assemblies identical across standard libraries.
struct Rng {
  std::mt19937_64 engine;
  explicit Rng(std::uint64_t seed) : engine(seed) {}
  double uniform() { return static_cast<double>(engine() >> 11) * 0x1.0p-53; }  // [0, 1)
  std::uint64_t below(std::uint64_t n) { return static_cast<std::uint64_t>(uniform() * n); }
};

Params deposition_params(const Params& p, double gravity, double viscosity) {
  Params q = p;
  q.gravity = gravity;
  q.viscosity = viscosity;
  q.slip_per_step = 0;
  q.frame_steps.clear();
  q.displacement_windows.clear();
  return q;
}

// Advances until the rms disc speed is below v_tol (checked every `chunk` steps).
long settle_until_rest(Simulation& sim, double v_tol, long max_steps) {
  const long chunk = 500;
  long done = 0;
  while (done < max_steps) {
    sim.advance(chunk);
    done += chunk;
    // rms speed: a few unbonded surface discs may creep along the frictionless surface for long
    const double mass = sim.masses().sum();
    if (std::sqrt(2.0 * sim.kinetic_energy() / mass) < v_tol) break;
  }
  return done;
}

}  // namespace

Assembly random_placement(const Params& p, double width, double height, int count) {
  if (count <= 0) throw std::invalid_argument("count = " + std::to_string(count) + ": must be > 0");
  if (!(width > 2 * p.max_radius()) || !(height > 2 * p.max_radius()))
    throw std::invalid_argument("placement box = " + std::to_string(width) + " x " +
                                std::to_string(height) + ": must exceed one disc diameter");
  Rng rng(p.seed);
  // Equal numbers of the four sizes, in random order (Fisher-Yates).
  std::vector<double> radius(count);
  for (int i = 0; i < count; ++i) radius[i] = p.disc_radius(i % 4);
  for (int i = count - 1; i > 0; --i) std::swap(radius[i], radius[rng.below(i + 1)]);

  const double cell = 2.0 * p.max_radius();
  const int nx = static_cast<int>(width / cell) + 1;
  std::vector<std::vector<int>> grid;
  int ny = static_cast<int>(height / cell) + 1;
  grid.resize(static_cast<std::size_t>(nx) * ny);
  Eigen::Matrix2Xd pos(2, count);
  double h = height;
  for (int i = 0; i < count; ++i) {
    const double r = radius[i];
    for (int attempt = 0;; ++attempt) {
      if (attempt > 0 && attempt % 2000 == 0) {  // box full: extend it upward
        h *= 1.05;
        ny = static_cast<int>(h / cell) + 1;
        grid.resize(static_cast<std::size_t>(nx) * ny);
      }
      const double x = r + rng.uniform() * (width - 2 * r);
      const double y = r + rng.uniform() * (h - 2 * r);
      const int cx = static_cast<int>(x / cell), cy = static_cast<int>(y / cell);
      bool overlap = false;
      for (int yy = std::max(0, cy - 1); yy <= std::min(ny - 1, cy + 1) && !overlap; ++yy)
        for (int xx = std::max(0, cx - 1); xx <= std::min(nx - 1, cx + 1) && !overlap; ++xx)
          for (int j : grid[static_cast<std::size_t>(yy) * nx + xx]) {
            const double dx = pos(0, j) - x, dy = pos(1, j) - y, s = radius[j] + r;
            if (dx * dx + dy * dy < s * s) {
              overlap = true;
              break;
            }
          }
      if (overlap) continue;
      pos(0, i) = x;
      pos(1, i) = y;
      grid[static_cast<std::size_t>(cy) * nx + cx].push_back(i);
      break;
    }
  }
  Assembly a;
  a.position = pos;
  a.radius = Eigen::Map<Eigen::VectorXd>(radius.data(), count);
  a.width = width;
  a.thickness = h;
  a.seed = p.seed;
  return a;
}

namespace {

// One deposition at a given width: random placement of n + n/15 discs, settling under
// settle_gravity, trim to the n lowest centres, relaxation under the run's gravity.
Assembly deposit(const Params& p, double width, AssemblyStats* stats) {
  const int n = p.particles;
  const int extra = n + std::max(8, n / 15);  // deposit a little more, then trim
  const double loose_height = extra * p.mean_disc_area() / (0.45 * width);
  Assembly loose = random_placement(p, width, loose_height, extra);

  const SetupOptions bare{false, false, true};
  // 1. Deposit under a stronger gravity with light damping (fast), until at rest.
  Simulation settle(deposition_params(p, p.settle_gravity, p.settle_viscosity), loose, bare);
  // The rest criteria are speeds in length/time and the step budgets physical times, both held at
  // any resolution (kMaxRadius, not the refined radius; dt scales as 1/k, so steps as k).
  const double v_settle = 1e-3 * std::sqrt(std::max(p.settle_gravity, 1e-12) * kMaxRadius);
  const long settle_steps = settle_until_rest(settle, v_settle, std::lround(400000 * p.resolution));

  // 2. Trim: keep the n lowest disc centres (ties by id), in their original order. One common
  // cut keeps the top flat; the sizes, drawn in equal numbers, stay equal to within a few %.
  const Eigen::Matrix2Xd x = settle.positions();
  std::vector<int> order(extra);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return x(1, a) < x(1, b); });
  order.resize(n);
  std::sort(order.begin(), order.end());
  Assembly trimmed;
  trimmed.position.resize(2, n);
  trimmed.radius.resize(n);
  for (int k = 0; k < n; ++k) {
    trimmed.position.col(k) = x.col(order[k]);
    trimmed.radius[k] = loose.radius[order[k]];
  }
  trimmed.width = width;
  trimmed.seed = p.seed;
  trimmed.thickness = (trimmed.position.row(1).transpose() + trimmed.radius).maxCoeff();

  // 3. Relax under the run's gravity and damping (the contacts unload to their final overlap).
  Simulation relax(deposition_params(p, p.gravity, std::max(p.viscosity, p.settle_viscosity)),
                   trimmed, bare);
  const double v_relax =
      1e-2 * std::sqrt(std::max(p.gravity, p.settle_gravity * 1e-2) * kMaxRadius);
  const long relax_steps = settle_until_rest(relax, v_relax, std::lround(30000 * p.resolution));

  Assembly out;
  out.position = relax.positions();
  out.radius = trimmed.radius;
  out.width = width;
  out.seed = p.seed;
  out.thickness = (out.position.row(1).transpose() + out.radius).maxCoeff();
  if (stats) {
    stats->settle_steps += settle_steps;
    stats->relax_steps += relax_steps;
    stats->max_speed = relax.max_free_speed();
    stats->packing_fraction =
        3.14159265358979323846 * out.radius.squaredNorm() / (width * out.thickness);
  }
  return out;
}

}  // namespace

double cover_level(const Assembly& a) {
  const SurfaceProfile top = surface_profile(a.position, a.radius, a.width, 1.0);
  std::vector<double> inner;
  for (std::size_t k = 0; k < top.x.size(); ++k)
    if (top.x[k] > 0.1 * a.width && top.x[k] < 0.9 * a.width) inner.push_back(top.y[k]);
  return median(inner);
}

Assembly tiled_assembly(const Assembly& a, int copies) {
  if (copies < 1)
    throw std::invalid_argument("copies = " + std::to_string(copies) + ": must be >= 1");
  const Eigen::Index n = a.radius.size();
  Assembly out;
  out.position.resize(2, n * copies);
  out.radius.resize(n * copies);
  for (int c = 0; c < copies; ++c) {
    out.position.middleCols(c * n, n) = a.position;
    out.position.row(0).segment(c * n, n).array() += c * a.width;
    out.radius.segment(c * n, n) = a.radius;
  }
  out.width = copies * a.width;
  out.thickness = a.thickness;
  out.seed = a.seed;
  return out;
}

Assembly build_assembly(const Params& p) {
  return build_assembly(p, nullptr);
}

Assembly build_assembly(const Params& p, AssemblyStats* stats) {
  p.validate();
  // Width from the count: n discs of mean area A fill width * thickness at packing fraction phi.
  const double min_width = p.min_cover_width();
  const double first_width =
      std::max(min_width, p.particles * p.mean_disc_area() /
                              (p.packing_fraction_estimate * p.cover_thickness));
  if (stats) *stats = AssemblyStats{};
  const Assembly first = deposit(p, first_width, stats);
  // The packing fraction depends on the run's gravity (the contacts' overlap under the
  // overburden) and on the packing: one correction of the width, at the same count, brings the
  // relaxed cover's level to cover_thickness (paper: 5,925 discs, "ca. 40 units thick").
  const double first_level = cover_level(first);
  const double width = std::max(min_width, first_width * first_level / p.cover_thickness);
  Assembly out = deposit(p, width, stats);
  if (stats) {
    stats->first_width = first_width;
    stats->first_level = first_level;
    stats->level = cover_level(out);
  }
  return out;
}

}  // namespace tridem::dem
