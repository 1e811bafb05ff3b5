#include "common/format.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace tridem::app::fmt {

std::string shortest(double v) {
  std::array<char, 64> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}

std::string general(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  std::array<char, 64> buf{};
  std::snprintf(buf.data(), buf.size(), "%.*g", digits, v);
  return buf.data();
}

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  std::array<char, 64> buf{};
  std::snprintf(buf.data(), buf.size(), "%.*f", decimals, v);
  return buf.data();
}

std::string plus_minus(double v, double sigma, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  if (!std::isfinite(sigma)) return fixed(v, decimals);
  return fixed(v, decimals) + " ± " + fixed(sigma, decimals);
}

std::string tick(double v, double step) {
  if (std::abs(v) < 1e-9 * std::abs(step)) v = 0;
  std::array<char, 32> buf{};
  std::snprintf(buf.data(), buf.size(), "%g", v);
  return buf.data();
}

std::string integer(double v) {
  if (!std::isfinite(v)) return "n/a";
  std::array<char, 32> buf{};
  std::snprintf(buf.data(), buf.size(), "%lld", static_cast<long long>(v));
  return buf.data();
}

}  // namespace tridem::app::fmt
