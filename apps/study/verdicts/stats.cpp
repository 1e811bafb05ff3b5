#include "study/verdicts/stats.hpp"

#include <algorithm>

namespace tridem::verdicts {

Stats stats_of(std::span<const double> values) {
  Stats s;
  double sum = 0;
  for (double v : values)
    if (std::isfinite(v)) sum += v, ++s.n;
  if (s.n == 0) return s;
  s.mean = sum / s.n;
  if (s.n < 2) return s;
  double ss = 0;
  for (double v : values)
    if (std::isfinite(v)) ss += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(ss / (s.n - 1));
  return s;
}

double standard_error(const Stats& s) {
  if (s.n < 2 || !std::isfinite(s.sd)) return NAN;
  return s.sd / std::sqrt(static_cast<double>(s.n));
}

double median_of(std::vector<double> values) {
  std::erase_if(values, [](double v) { return !std::isfinite(v); });
  if (values.empty()) return NAN;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace tridem::verdicts
