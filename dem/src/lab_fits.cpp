// Estimators of the laboratory tests (dem/lab.hpp): the elastic slope, the Mohr-Coulomb envelope
// and the conversion of model stresses to physical units.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "dem/lab.hpp"

namespace tridem::dem {

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  LineFit out;
  const std::size_t n = std::min(x.size(), y.size());
  out.points = static_cast<int>(n);
  if (n < 2) return out;
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (!(sxx > 0)) return out;
  out.slope = sxy / sxx;
  out.intercept = my - out.slope * mx;
  const double ss_res = std::max(0.0, syy - out.slope * sxy);
  out.r2 = syy > 0 ? 1.0 - ss_res / syy : 1.0;
  return out;
}

LineFit elastic_slope(const StressStrain& c, double lo, double hi) {
  if (c.stress.empty()) return {};
  const auto peak = std::max_element(c.stress.begin(), c.stress.end());
  const double top = *peak;
  std::vector<double> x, y;
  for (auto it = c.stress.begin(); it != peak; ++it) {
    const std::size_t i = static_cast<std::size_t>(it - c.stress.begin());
    if (*it >= lo * top && *it <= hi * top) {
      x.push_back(c.strain[i]);
      y.push_back(*it);
    }
  }
  return fit_line(x, y);
}

MohrCoulomb fit_mohr_coulomb(const std::vector<double>& s3, const std::vector<double>& s1) {
  if (s3.size() != s1.size() || s3.size() < 2)
    throw std::invalid_argument("confining = " + std::to_string(s3.size()) +
                                " stresses: the envelope needs >= 2 (s3, s1) pairs");
  const LineFit f = fit_line(s3, s1);
  if (f.points < 2 || f.slope == 0 && f.intercept == 0 && f.r2 == 0)
    throw std::invalid_argument("confining: the envelope needs >= 2 distinct s3");
  MohrCoulomb mc;
  mc.ucs = f.intercept;
  mc.N = f.slope;
  mc.r2 = f.r2;
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  mc.phi_deg = mc.N > 0 ? 2.0 * std::atan(std::sqrt(mc.N)) * kDeg - 90.0
                        : std::numeric_limits<double>::quiet_NaN();
  return mc;
}

double physical_stress_pa(double sigma_model, double bulk_density_model, double gravity_model,
                          double metres_per_unit, double rock_density, double g_earth) {
  if (!(bulk_density_model > 0) || !(gravity_model > 0))
    throw std::invalid_argument("gravity = " + std::to_string(gravity_model) +
                                ": the conversion needs a bulk density and gravity > 0");
  return sigma_model / (bulk_density_model * gravity_model) * metres_per_unit * rock_density *
         g_earth;
}

}  // namespace tridem::dem
