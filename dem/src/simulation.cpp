// Bonded-disc DEM engine. Physics: Finch, Hardy & Gawthorpe (2003) section 2, eqs. 1-4, one file
// per concept: force_law.hpp (eq. 1), forces.cpp (eq. 3), integrator.cpp (eq. 4), basement.cpp,
// neighbours.cpp, setup.cpp, checkpoint.cpp. Here: copies, accessors and observer state.
// Speed (docs/dem.md, Speed): struct of arrays, spatial renumbering at every neighbour-list build,
// a per-particle (gather) list with a skin so that each disc sums its own forces in a fixed
// order: results are bitwise independent of the thread count, with no atomics.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dem/force_law.hpp"
#include "dem/simulation.hpp"
#include "finite.hpp"
#include "state.hpp"

namespace tridem::dem {

namespace {

// Current-order columns back in original id order.
Eigen::Matrix2Xd to_original(const Simulation::State& s, const Eigen::Matrix2Xd& m) {
  Eigen::Matrix2Xd out(2, s.n);
  for (int k = 0; k < s.n; ++k) out.col(s.orig[k]) = m.col(k);
  return out;
}

}  // namespace

Simulation::Simulation(const Simulation& o) : s_(std::make_unique<State>(*o.s_)) {}
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(const Simulation& o) {
  if (this != &o) s_ = std::make_unique<State>(*o.s_);
  return *this;
}
Simulation& Simulation::operator=(Simulation&&) noexcept = default;
Simulation::~Simulation() = default;

const Params& Simulation::params() const {
  return s_->p;
}
const Geometry& Simulation::geometry() const {
  return s_->geo;
}
long Simulation::step() const {
  return s_->step;
}
double Simulation::slip() const {
  return slip_at(*s_, s_->step);
}
double Simulation::time() const {
  return s_->step * s_->p.dt;
}
int Simulation::particle_count() const {
  return s_->n;
}
Eigen::Matrix2Xd Simulation::positions() const {
  return to_original(*s_, s_->x);
}
Eigen::Matrix2Xd Simulation::velocities() const {
  return to_original(*s_, s_->v);
}
Eigen::Matrix2Xd Simulation::initial_positions() const {
  return to_original(*s_, s_->x0);
}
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
std::vector<int> Simulation::layers() const {
  std::vector<int> out(s_->n);
  for (int k = 0; k < s_->n; ++k) out[s_->orig[k]] = s_->layer[k];
  return out;
}
double Simulation::cover_top() const {
  return s_->thickness;
}
Bonds Simulation::bonds() const {
  return Bonds{s_->bi, s_->bj, s_->brest, s_->bbreak, s_->bstrain, s_->bK};
}
Eigen::Vector2d Simulation::position(int id) const {
  return s_->x.col(s_->cur.at(id));
}
std::vector<int> Simulation::broken_bonds() const {
  std::vector<int> out;
  for (std::size_t b = 0; b < s_->bbreak.size(); ++b)
    if (s_->bbreak[b] >= 0) out.push_back(static_cast<int>(b));
  return out;
}
std::pair<int, int> Simulation::bond(int b) const {
  return {s_->bi.at(b), s_->bj.at(b)};
}
std::size_t Simulation::broken_bond_count() const {
  return static_cast<std::size_t>(s_->nbroken);
}
std::size_t Simulation::bond_count() const {
  return s_->bi.size();
}
double Simulation::mean_bonds_per_particle() const {
  return 2.0 * s_->bi.size() / s_->n;
}
double Simulation::gravity_number() const {
  const Params& p = s_->p;
  if (p.layers.empty())
    return s_->m.sum() * p.gravity / s_->geo.width / (p.spring_constant * p.breaking_strain);
  const double per_width = p.gravity / s_->geo.width;
  // Layered: each layer's base carries the discs of that layer and those above it, against its
  // own K eps_b; the cover's number is the largest (the homogeneous one when all layers agree).
  std::vector<double> mass(p.layers.size(), 0.0);
  for (int i = 0; i < s_->n; ++i) mass[static_cast<std::size_t>(s_->layer[i])] += s_->m[i];
  double above = 0, largest = 0;
  for (std::size_t l = p.layers.size(); l-- > 0;) {
    above += mass[l];
    largest = std::max(
        largest, above * per_width / (p.layers[l].spring_constant * p.layers[l].breaking_strain));
  }
  return largest;
}
int Simulation::max_coordination() const {
  return s_->max_bonds;
}
// The stiffest disc: the lightest one with the most bonds, plus one wall or contact, all of the
// largest K.
double Simulation::critical_dt() const {
  return dem::critical_dt(s_->max_bonds + 1, s_->disc_K.maxCoeff(), s_->m.minCoeff());
}
long Simulation::neighbour_rebuilds() const {
  return s_->rebuilds;
}
void Simulation::check_finite() const {
  require_finite(*s_);
}
void Simulation::set_threads(int threads) {
  if (threads < 1)
    throw std::invalid_argument("threads = " + std::to_string(threads) + ": must be >= 1");
  s_->p.threads = threads;
}

double Simulation::max_free_speed() const {
  double v2 = 0;
  for (int i : s_->free_idx) v2 = std::max(v2, s_->v.col(i).squaredNorm());
  return std::sqrt(v2);
}

void Simulation::set_velocities(const Eigen::Matrix2Xd& vel) {
  if (vel.cols() != s_->n)
    throw std::invalid_argument("velocities = " + std::to_string(vel.cols()) +
                                " columns: must equal the particle count " + std::to_string(s_->n));
  for (int k = 0; k < s_->n; ++k)
    if (s_->kind[k] == 0) s_->v.col(k) = vel.col(s_->orig[k]);
}

void Simulation::record_window_start(long start_step) {
  s_->window_starts[start_step] = positions();
}
const Eigen::Matrix2Xd* Simulation::window_start(long start_step) const {
  auto it = s_->window_starts.find(start_step);
  return it == s_->window_starts.end() ? nullptr : &it->second;
}
void Simulation::forget_window_start(long start_step) {
  s_->window_starts.erase(start_step);
}

}  // namespace tridem::dem
