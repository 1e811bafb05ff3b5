#include "trishear/beds.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "trishear/trishear.hpp"

namespace tridem::trishear {

std::vector<double> bed_interfaces(const Eigen::Matrix2Xd& initial, const std::vector<int>& bed,
                                   double cover_top) {
  std::map<int, std::pair<double, double>> range;  // bed -> (lowest, highest) y
  for (std::size_t k = 0; k < bed.size() && k < static_cast<std::size_t>(initial.cols()); ++k) {
    const double y = initial(1, static_cast<Eigen::Index>(k));
    auto [it, fresh] = range.try_emplace(bed[k], y, y);
    if (!fresh) it->second = {std::min(it->second.first, y), std::max(it->second.second, y)};
  }
  std::vector<double> out;
  for (auto it = range.begin(); it != range.end(); ++it) {
    const auto next = std::next(it);
    if (next == range.end()) break;
    out.push_back(0.5 * (it->second.second + next->second.first));
  }
  if (std::isfinite(cover_top)) out.push_back(cover_top);
  return out;
}

std::vector<Eigen::Matrix2Xd> model_beds(const Params<double>& params, double slip,
                                         const std::vector<double>& elevations, double x_min,
                                         double x_max, double spacing) {
  if (!(spacing > 0) || !(x_max > x_min)) {
    std::ostringstream msg;
    msg << "bed line = " << spacing << ": needs spacing > 0 and x_max > x_min";
    throw std::invalid_argument(msg.str());
  }
  const auto n = static_cast<Eigen::Index>(std::ceil((x_max - x_min) / spacing)) + 1;
  Eigen::Matrix2Xd flat(2, n * static_cast<Eigen::Index>(elevations.size()));
  for (std::size_t b = 0; b < elevations.size(); ++b)
    for (Eigen::Index k = 0; k < n; ++k) {
      const double x = k + 1 == n ? x_max : x_min + spacing * static_cast<double>(k);
      flat.col(static_cast<Eigen::Index>(b) * n + k) = Eigen::Vector2d(x, elevations[b]);
    }
  const Eigen::Matrix2Xd moved = forward(params, slip, flat);
  std::vector<Eigen::Matrix2Xd> out;
  for (std::size_t b = 0; b < elevations.size(); ++b)
    out.emplace_back(moved.middleCols(static_cast<Eigen::Index>(b) * n, n));
  return out;
}

namespace {

[[noreturn]] void refuse(const std::string& field, double value, const std::string& rule) {
  std::ostringstream msg;
  msg << field << " = " << value << ": " << rule;
  throw std::invalid_argument(msg.str());
}

// Raises surface[k] (the grid x_min + k dx, n points) to the polyline's height where one of its
// segments spans x (both ends included), so folded and overturned beds give their highest y;
// beyond the polyline's ends it continues flat at the end's height (the beds are flat in the far
// field, and a sampled bed's ends move with its blocks).
void raise_surface(const Eigen::Matrix2Xd& line, double x_min, double dx,
                   std::vector<double>& surface) {
  const auto n = static_cast<long>(surface.size());
  if (line.cols() == 0) return;
  auto raise = [&](long k, double y) {
    auto& s = surface[static_cast<std::size_t>(k)];
    s = std::max(s, y);
  };
  Eigen::Index left = 0, right = 0;
  for (Eigen::Index j = 1; j < line.cols(); ++j) {
    if (line(0, j) < line(0, left)) left = j;
    if (line(0, j) > line(0, right)) right = j;
  }
  for (long k = 0; k < n; ++k) {
    const double x = x_min + dx * static_cast<double>(k);
    if (x < line(0, left)) raise(k, line(1, left));
    if (x > line(0, right)) raise(k, line(1, right));
  }
  for (Eigen::Index j = 0; j + 1 < line.cols(); ++j) {
    const Eigen::Vector2d a = line.col(j), b = line.col(j + 1);
    const double lo = std::min(a.x(), b.x()), hi = std::max(a.x(), b.x());
    const long k0 = std::max(0L, static_cast<long>(std::ceil((lo - x_min) / dx)));
    const long k1 = std::min(n - 1, static_cast<long>(std::floor((hi - x_min) / dx)));
    for (long k = k0; k <= k1; ++k) {
      const double x = x_min + dx * static_cast<double>(k);
      raise(k, hi > lo ? a.y() + (b.y() - a.y()) * (x - a.x()) / (b.x() - a.x())
                       : std::max(a.y(), b.y()));
    }
  }
}

}  // namespace

std::vector<GrowthBed> growth_schedule(double slip, double base, double rate, double every) {
  if (!std::isfinite(slip)) refuse("slip", slip, "must be a finite number");
  if (!std::isfinite(base)) refuse("growth base level", base, "must be a finite number");
  if (!(rate >= 0) || !std::isfinite(rate))
    refuse("growth rate", rate, "must be a finite number >= 0");
  if (!(every > 0) || !std::isfinite(every))
    refuse("growth every", every, "must be a finite number > 0");
  const double steps = std::floor(std::abs(slip) / every + 1e-9);
  if (steps > 1e6) refuse("growth every", every, "gives more than 1e6 growth beds");
  const double sign = slip < 0 ? -1.0 : 1.0;
  std::vector<GrowthBed> out;
  for (int k = 1; k <= static_cast<int>(steps); ++k) {
    const double done = std::min(std::abs(slip), every * k);
    out.push_back({sign * done, base + rate * done});
  }
  return out;
}

GrowthStrata growth_strata(const Params<double>& params, double slip, const PointSet& pre,
                           const std::vector<GrowthBed>& beds, double x_min, double x_max,
                           double dx, const Integration& integration, int first_bed) {
  for (const GrowthBed& g : beds) {
    if (!std::isfinite(g.deposition_slip))
      refuse("growth bed deposition_slip", g.deposition_slip, "must be a finite number");
    if (!std::isfinite(g.level)) refuse("growth bed level", g.level, "must be a finite number");
    if (g.deposition_slip * slip < 0 || std::abs(g.deposition_slip) > std::abs(slip))
      refuse("growth bed deposition_slip", g.deposition_slip,
             "must lie between 0 and the slip " + std::to_string(slip) +
                 " (the same sign, no larger)");
  }
  const PointSet grid = flat_beds({0.0}, x_min, x_max, dx);
  const Eigen::Index n = grid.xy.cols();
  std::vector<std::size_t> order(beds.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::abs(beds[a].deposition_slip) < std::abs(beds[b].deposition_slip);
  });
  std::map<int, std::vector<Eigen::Index>> pre_columns;  // pre-growth bed -> its columns, in order
  for (std::size_t k = 0; k < pre.bed.size() && k < static_cast<std::size_t>(pre.xy.cols()); ++k)
    pre_columns[pre.bed[k]].push_back(static_cast<Eigen::Index>(k));

  std::vector<Eigen::Matrix2Xd> laid;  // each growth bed's deposited points, in deposition order
  std::vector<double> laid_slip;
  GrowthStrata out;
  std::vector<Eigen::Vector2d> deposited, deformed;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const GrowthBed& g = beds[order[i]];
    std::vector<double> surface(static_cast<std::size_t>(n),
                                -std::numeric_limits<double>::infinity());
    const Eigen::Matrix2Xd pre_now = forward(params, g.deposition_slip, pre.xy, integration);
    for (const auto& [b, cols] : pre_columns) {
      Eigen::Matrix2Xd line(2, static_cast<Eigen::Index>(cols.size()));
      for (std::size_t k = 0; k < cols.size(); ++k)
        line.col(static_cast<Eigen::Index>(k)) = pre_now.col(cols[k]);
      raise_surface(line, x_min, dx, surface);
    }
    for (std::size_t j = 0; j < laid.size(); ++j)
      raise_surface(forward(after_slip(params, laid_slip[j]), g.deposition_slip - laid_slip[j],
                            laid[j], integration),
                    x_min, dx, surface);
    std::vector<Eigen::Index> kept;
    for (Eigen::Index k = 0; k < n; ++k)
      if (g.level >= surface[static_cast<std::size_t>(k)]) kept.push_back(k);
    Eigen::Matrix2Xd flat(2, static_cast<Eigen::Index>(kept.size()));
    for (std::size_t k = 0; k < kept.size(); ++k)
      flat.col(static_cast<Eigen::Index>(k)) << grid.xy(0, kept[k]), g.level;
    const Eigen::Matrix2Xd moved =
        forward(after_slip(params, g.deposition_slip), slip - g.deposition_slip, flat, integration);
    for (Eigen::Index k = 0; k < flat.cols(); ++k) {
      deposited.emplace_back(flat.col(k));
      deformed.emplace_back(moved.col(k));
      out.bed.push_back(first_bed + static_cast<int>(i));
      out.deposition_slip.push_back(g.deposition_slip);
    }
    laid.push_back(flat);
    laid_slip.push_back(g.deposition_slip);
  }
  out.deposited.resize(2, static_cast<Eigen::Index>(deposited.size()));
  out.deformed.resize(2, out.deposited.cols());
  for (std::size_t k = 0; k < deposited.size(); ++k) {
    out.deposited.col(static_cast<Eigen::Index>(k)) = deposited[k];
    out.deformed.col(static_cast<Eigen::Index>(k)) = deformed[k];
  }
  return out;
}

}  // namespace tridem::trishear
