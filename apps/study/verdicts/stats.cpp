#include "study/verdicts/stats.hpp"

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

Interval two_se_interval(const Stats& s) {
  if (s.n < 2 || !std::isfinite(s.sd)) return {};
  // 2 sd / sqrt(n) as one product, so that the bounds are the ones the rules always compared.
  const double m = 2 * s.sd / std::sqrt(static_cast<double>(s.n));
  return {s.mean - m, s.mean + m};
}

double pair_margin(const Stats& a, const Stats& b) {
  if (a.n < 2 || b.n < 2) return NAN;
  return 2 * std::sqrt(a.sd * a.sd / a.n + b.sd * b.sd / b.n);
}

int separated(const Stats& a, const Stats& b) {
  const double m = pair_margin(a, b);
  if (!std::isfinite(m) || !std::isfinite(a.mean) || !std::isfinite(b.mean)) return 0;
  return b.mean - a.mean > m ? 1 : a.mean - b.mean > m ? -1 : 0;
}

}  // namespace tridem::verdicts
