#pragma once
// Synthetic folds made by the trishear module with known parameters, for the fit tests.
#include <cmath>
#include <numbers>
#include <random>

#include <fit/fit.hpp>
#include <trishear/trishear.hpp>

namespace tridem::fit::test {

inline double deg(double d) {
  return d * std::numbers::pi / 180.0;
}

struct Truth {
  double ps = 2.0, apex_deg = 60.0, tip_x = 0.0, tip_y = 0.0, slip = 20.0, fault_deg = 45.0,
         s = 1.0;
  [[nodiscard]] trishear::Params<double> params() const {
    return {deg(fault_deg), deg(apex_deg), ps, s, tip_x, tip_y};
  }
  [[nodiscard]] Vector vector() const {
    Vector v{};
    v[kPs] = ps;
    v[kApex] = deg(apex_deg);
    v[kTipX] = tip_x;
    v[kTipY] = tip_y;
    v[kSlip] = slip;
    v[kFaultAngle] = deg(fault_deg);
    v[kConcentration] = s;
    return v;
  }
};

// Flat beds at y = 2, 6, ..., above a tip at the origin; the "exact" data use 400 increments,
// far finer than the fit's own integration, so the model error is part of the test.
inline trishear::PointSet beds(int count, double dx, double x_min = -40, double x_max = 40) {
  std::vector<double> elevations;
  for (int b = 0; b < count; ++b) elevations.push_back(2.0 + 4.0 * b);
  return trishear::flat_beds(elevations, x_min, x_max, dx);
}

inline Pairs synthetic_pairs(const Truth& t, int bed_count, double dx) {
  Pairs p;
  p.initial = beds(bed_count, dx).xy;
  p.observed = trishear::forward(t.params(), t.slip, p.initial, trishear::Integration{400});
  return p;
}

inline void add_noise(Eigen::Matrix2Xd& xy, double sigma, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> n(0.0, sigma);
  for (Eigen::Index k = 0; k < xy.cols(); ++k) xy.col(k) += Eigen::Vector2d(n(gen), n(gen));
}

// Default bounds: ps 0:5, apex 10:150 deg, tip within +-20 of the truth's neighbourhood.
inline ParameterSet default_set(const Truth& t) {
  ParameterSet set;
  const Vector v = t.vector();
  for (int i = 0; i < kParamCount; ++i)
    set.spec[static_cast<std::size_t>(i)].value = v[static_cast<std::size_t>(i)];
  auto free = [&](Param p, double lo, double hi) {
    auto& s = set.spec[p];
    s.free = true;
    s.lower = lo;
    s.upper = hi;
    s.value = 0.5 * (lo + hi);
  };
  free(kPs, 0.0, 5.0);
  free(kApex, deg(10), deg(150));
  free(kTipX, -20, 20);
  free(kTipY, -10, 10);
  free(kSlip, 0.0, 40.0);
  return set;
}

}  // namespace tridem::fit::test
