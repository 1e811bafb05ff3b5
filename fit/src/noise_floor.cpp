#include "fit/noise_floor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace tridem::fit {

namespace {

// The median of `v` (reordered); the mean of the two middle values for an even count.
double median(std::vector<double>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  const double upper = *mid;
  if (v.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(v.begin(), mid));
}

// 1 / Phi^-1(0.75): MAD x this estimates a Gaussian's standard deviation.
constexpr double kMadToSigma = 1.482602218505602;

}  // namespace

NoiseFloor noise_floor(const Eigen::Matrix2Xd& initial, const Eigen::Matrix2Xd& observed) {
  if (initial.cols() != observed.cols())
    throw std::invalid_argument("noise_floor.observed = " + std::to_string(observed.cols()) +
                                " columns: must match the " + std::to_string(initial.cols()) +
                                " initial positions");
  std::vector<double> component[2];
  for (Eigen::Index k = 0; k < initial.cols(); ++k) {
    if (!initial.col(k).allFinite() || !observed.col(k).allFinite()) continue;
    for (int c = 0; c < 2; ++c) component[c].push_back(observed(c, k) - initial(c, k));
  }
  const auto n = static_cast<Eigen::Index>(component[0].size());
  if (n < 10)
    throw std::invalid_argument("noise_floor.discs = " + std::to_string(n) +
                                ": at least 10 discs with finite positions are needed");
  NoiseFloor out;
  out.discs = n;
  double spread[2];
  for (int c = 0; c < 2; ++c) {
    std::vector<double> v = component[c];
    const double m = median(v);
    out.median_displacement[c] = m;
    for (double& d : v) d = std::abs(d - m);
    spread[c] = kMadToSigma * median(v);
  }
  out.sigma_x = spread[0];
  out.sigma_y = spread[1];
  out.sigma = std::sqrt(0.5 * (spread[0] * spread[0] + spread[1] * spread[1]));
  return out;
}

}  // namespace tridem::fit
