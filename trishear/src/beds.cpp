#include "trishear/beds.hpp"

#include <cmath>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "trishear/trishear.hpp"

namespace tridem::trishear {

std::vector<double> bed_interfaces(const Eigen::Matrix2Xd& initial, const std::vector<int>& bed, double cover_top) {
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

std::vector<Eigen::Matrix2Xd> model_beds(const Params<double>& params, double slip, const std::vector<double>& elevations,
                                         double x_min, double x_max, double spacing) {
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
  for (std::size_t b = 0; b < elevations.size(); ++b) out.emplace_back(moved.middleCols(static_cast<Eigen::Index>(b) * n, n));
  return out;
}

}  // namespace tridem::trishear
