// Helpers of the measures on profiles and series (dem/measures.hpp).
#include <algorithm>
#include <stdexcept>
#include <string>

#include "dem/measures.hpp"

namespace tridem::dem {

std::vector<double> moving_average(const std::vector<double>& y, int half_window) {
  if (half_window < 0)
    throw std::invalid_argument("half_window = " + std::to_string(half_window) + ": must be >= 0");
  const int n = static_cast<int>(y.size());
  std::vector<double> out(y.size());
  for (int k = 0; k < n; ++k) {
    double s = 0;
    int c = 0;
    for (int q = std::max(0, k - half_window); q <= std::min(n - 1, k + half_window); ++q, ++c)
      s += y[q];
    out[k] = s / c;
  }
  return out;
}

double profile_at(const std::vector<double>& px, const std::vector<double>& py, double x) {
  if (px.empty()) return NAN;
  if (x <= px.front()) return py.front();
  if (x >= px.back()) return py.back();
  const auto it = std::upper_bound(px.begin(), px.end(), x);
  const std::size_t k = static_cast<std::size_t>(it - px.begin());
  const double t = (x - px[k - 1]) / (px[k] - px[k - 1]);
  return py[k - 1] + t * (py[k] - py[k - 1]);
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  return v[mid];
}

double least_squares_slope(std::span<const double> x, std::span<const double> y) {
  const double n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < x.size(); ++k) mx += x[k], my += y[k];
  mx /= n, my /= n;
  double sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k)
    sxx += (x[k] - mx) * (x[k] - mx), sxy += (x[k] - mx) * (y[k] - my);
  return sxx > 0 ? sxy / sxx : NAN;
}

}  // namespace tridem::dem
