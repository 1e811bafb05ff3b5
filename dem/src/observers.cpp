#include "dem/observers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace tridem::dem {

FaultTipTracker::FaultTipTracker(const Simulation& sim)
    : band_(sim.params().tip_band), link_(sim.params().tip_link) {}

TipSample FaultTipTracker::sample(const Simulation& sim) {
  const Geometry& g = sim.geometry();
  const double c = std::cos(g.fault_dip_rad), sn = std::sin(g.fault_dip_rad), s = sim.slip();
  // Root: the hanging-wall basement tip, moved up-dip by the slip.
  const double tx = g.tip_x + s * c, ty = g.tip_y + s * sn;
  const Bonds b = sim.bonds();
  const Eigen::Matrix2Xd x = sim.positions();
  std::vector<double> along;   // fault-parallel coordinate of broken-bond midpoints in the band
  for (std::size_t k = 0; k < b.i.size(); ++k) {
    if (b.break_step[k] < 0) continue;
    const double mx = 0.5 * (x(0, b.i[k]) + x(0, b.j[k])) - tx;
    const double my = 0.5 * (x(1, b.i[k]) + x(1, b.j[k])) - ty;
    const double fx = mx * c + my * sn, fy = -mx * sn + my * c;
    if (std::abs(fy) < band_ && fx > -link_) along.push_back(fx);
  }
  std::sort(along.begin(), along.end());
  // The chain grows upward from the root while gaps stay <= link. The welded layer (no bonds
  // between welded discs) spans the first weld_distance / sin(dip) of the fault line above the
  // tip, so the first link may start from its top.
  const double root = sim.params().weld_distance / std::max(sn, 1e-6);
  double reach = 0;
  for (double fx : along) {
    if (fx > std::max(reach, root) + link_) break;
    reach = std::max(reach, fx);
  }
  return TipSample{sim.step(), s, tx + reach * c, ty + reach * sn};
}

SurfaceProfile surface_profile(const Eigen::Matrix2Xd& pos, const Eigen::VectorXd& radius,
                               double width, double dx) {
  if (!(dx > 0)) throw std::invalid_argument("dx = " + std::to_string(dx) + ": must be > 0");
  const int nb = std::max(1, static_cast<int>(std::ceil(width / dx)));
  std::vector<double> top(nb, -std::numeric_limits<double>::infinity());
  // Height of the disc envelope above each bin centre xc: y + sqrt(r^2 - (xc - x)^2) over the
  // discs that span xc (a disc whose centre lies in a neighbouring bin may still form the top).
  for (Eigen::Index i = 0; i < pos.cols(); ++i) {
    const double xi = pos(0, i), yi = pos(1, i), ri = radius[i];
    const int lo = std::max(0, static_cast<int>(std::ceil((xi - ri) / dx - 0.5)));
    const int hi = std::min(nb - 1, static_cast<int>(std::floor((xi + ri) / dx - 0.5)));
    for (int b = lo; b <= hi; ++b) {
      const double u = (b + 0.5) * dx - xi;
      top[b] = std::max(top[b], yi + std::sqrt(std::max(0.0, ri * ri - u * u)));
    }
  }
  SurfaceProfile out;
  for (int b = 0; b < nb; ++b)
    if (std::isfinite(top[b])) {
      out.x.push_back((b + 0.5) * dx);
      out.y.push_back(top[b]);
    }
  return out;
}

SurfaceProfile surface_profile(const Simulation& sim, double dx) {
  SurfaceProfile full = surface_profile(sim.positions(), sim.radii(), sim.geometry().width, dx);
  // Next to a side wall the top is ill-defined (the left wall moves right with the hanging wall
  // and uncovers bins spanned only by deeper discs): drop bins within one disc diameter.
  const Geometry& g = sim.geometry();
  const double left = sim.slip() * std::cos(g.fault_dip_rad) + 2 * kMaxRadius;
  const double right = g.width - 2 * kMaxRadius;
  SurfaceProfile out;
  for (std::size_t k = 0; k < full.x.size(); ++k)
    if (full.x[k] >= left && full.x[k] <= right) {
      out.x.push_back(full.x[k]);
      out.y.push_back(full.y[k]);
    }
  return out;
}

std::vector<double> moving_average(const std::vector<double>& y, int half_window) {
  if (half_window < 0)
    throw std::invalid_argument("half_window = " + std::to_string(half_window) + ": must be >= 0");
  const int n = static_cast<int>(y.size());
  std::vector<double> out(y.size());
  for (int k = 0; k < n; ++k) {
    double s = 0;
    int c = 0;
    for (int q = std::max(0, k - half_window); q <= std::min(n - 1, k + half_window); ++q, ++c) s += y[q];
    out[k] = s / c;
  }
  return out;
}

namespace {
constexpr int kSurfaceHalfWindow = 4;  // 9-bin moving average: wider than the disc-scale roughness
constexpr int kSlopeHalfBase = 2;      // local slope over +-2 bins of the smoothed profile
constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

double local_slope(const SurfaceProfile& p, const std::vector<double>& smooth, int k) {
  return (smooth[k + kSlopeHalfBase] - smooth[k - kSlopeHalfBase]) / (p.x[k + kSlopeHalfBase] - p.x[k - kSlopeHalfBase]);
}
}  // namespace

double forelimb_dip_deg(const SurfaceProfile& p) {
  const int n = static_cast<int>(p.x.size());
  if (n < 2 * kSlopeHalfBase + 1) return 0.0;
  const std::vector<double> smooth = moving_average(p.y, kSurfaceHalfWindow);
  double steepest = 0;
  for (int k = kSlopeHalfBase; k + kSlopeHalfBase < n; ++k) steepest = std::max(steepest, std::abs(local_slope(p, smooth, k)));
  return std::atan(steepest) * kDegPerRad;
}

double forelimb_mean_dip_deg(const SurfaceProfile& p, double footwall_level, double hanging_wall_level) {
  return forelimb_limb(p, footwall_level, hanging_wall_level).dip_deg;
}

LimbDip forelimb_limb(const SurfaceProfile& p, double footwall_level, double hanging_wall_level) {
  if (!std::isfinite(footwall_level))
    throw std::invalid_argument("footwall_level = " + std::to_string(footwall_level) + ": must be finite");
  if (!std::isfinite(hanging_wall_level))
    throw std::invalid_argument("hanging_wall_level = " + std::to_string(hanging_wall_level) + ": must be finite");
  const double relief = hanging_wall_level - footwall_level;
  if (relief == 0)
    throw std::invalid_argument("hanging_wall_level - footwall_level = 0: the structural relief must be non-zero");
  if (p.x.size() != p.y.size())
    throw std::invalid_argument("surface profile = " + std::to_string(p.x.size()) + " x vs " +
                                std::to_string(p.y.size()) + " y values: must match");
  const int n = static_cast<int>(p.x.size());
  if (n < 2 * kSlopeHalfBase + 1) return {};
  const std::vector<double> smooth = moving_average(p.y, kSurfaceHalfWindow);
  // The middle half of the relief; R < 0 (a hanging wall below the footwall) flips the band.
  const double a = footwall_level + 0.25 * relief, b = footwall_level + 0.75 * relief;
  const double lo = std::min(a, b), hi = std::max(a, b);
  auto in_band = [&](int k) { return smooth[k] >= lo && smooth[k] <= hi; };
  int anchor = -1;
  double steepest = -1;
  for (int k = kSlopeHalfBase; k + kSlopeHalfBase < n; ++k) {
    if (!in_band(k)) continue;
    const double s = std::abs(local_slope(p, smooth, k));
    if (s > steepest) steepest = s, anchor = k;
  }
  if (anchor < 0) return {};
  int first = anchor, last = anchor;
  while (first > 0 && in_band(first - 1)) --first;
  while (last + 1 < n && in_band(last + 1)) ++last;
  if (last - first + 1 < 3) return {};
  // Ordinary least squares of y on x over the limb's bins.
  double mx = 0, my = 0;
  for (int k = first; k <= last; ++k) mx += p.x[k], my += p.y[k];
  const double m = last - first + 1;
  mx /= m, my /= m;
  double sxx = 0, sxy = 0;
  for (int k = first; k <= last; ++k) sxx += (p.x[k] - mx) * (p.x[k] - mx), sxy += (p.x[k] - mx) * (p.y[k] - my);
  if (!(sxx > 0)) return {};
  return LimbDip{std::atan(std::abs(sxy / sxx)) * kDegPerRad, p.x[first], p.x[last], last - first + 1};
}

Eigen::Matrix2Xd displacement(const Eigen::Matrix2Xd& a, const Eigen::Matrix2Xd& b) {
  if (a.cols() != b.cols())
    throw std::invalid_argument("displacement = " + std::to_string(a.cols()) + " vs " +
                                std::to_string(b.cols()) + " columns: must match");
  return b - a;
}

GriddedField grid_displacement(const Eigen::Matrix2Xd& pos, const Eigen::Matrix2Xd& disp, double dx) {
  if (!(dx > 0)) throw std::invalid_argument("dx = " + std::to_string(dx) + ": must be > 0");
  if (pos.cols() != disp.cols() || pos.cols() == 0)
    throw std::invalid_argument("grid_displacement = " + std::to_string(pos.cols()) + " positions / " +
                                std::to_string(disp.cols()) + " displacements: need equal, > 0");
  GriddedField f;
  f.dx = dx;
  f.x0 = std::floor(pos.row(0).minCoeff() / dx) * dx;
  f.y0 = std::floor(pos.row(1).minCoeff() / dx) * dx;
  f.nx = static_cast<int>(std::floor((pos.row(0).maxCoeff() - f.x0) / dx)) + 1;
  f.ny = static_cast<int>(std::floor((pos.row(1).maxCoeff() - f.y0) / dx)) + 1;
  f.ux = Eigen::MatrixXd::Zero(f.ny, f.nx);
  f.uy = Eigen::MatrixXd::Zero(f.ny, f.nx);
  f.count = Eigen::MatrixXi::Zero(f.ny, f.nx);
  for (Eigen::Index i = 0; i < pos.cols(); ++i) {
    const int c = std::clamp(static_cast<int>((pos(0, i) - f.x0) / dx), 0, f.nx - 1);
    const int r = std::clamp(static_cast<int>((pos(1, i) - f.y0) / dx), 0, f.ny - 1);
    f.ux(r, c) += disp(0, i);
    f.uy(r, c) += disp(1, i);
    ++f.count(r, c);
  }
  for (int r = 0; r < f.ny; ++r)
    for (int c = 0; c < f.nx; ++c)
      if (f.count(r, c) > 0) {
        f.ux(r, c) /= f.count(r, c);
        f.uy(r, c) /= f.count(r, c);
      }
  return f;
}

}  // namespace tridem::dem
