#pragma once
// The DEM's own noise floor (docs/fit.md "Noise-floor robust scale"): the scatter of the
// displacements of discs that a rigid block carries, from which a robust loss takes its scale
// without being tuned to any answer. apps/ chooses the discs (the hanging wall's rigid block of a
// run); this is the statistic.
#include <Eigen/Core>

namespace tridem::fit {

// sqrt(chi2_2(0.90)) = sqrt(-2 ln 0.10) = 2.1460: a pure-noise residual of per-component
// standard deviation sigma (isotropic 2-D Gaussian, |r|^2 / sigma^2 ~ chi2 with 2 degrees of
// freedom) lies within 2.146 sigma with probability 0.90. The robust scale is this times sigma,
// so 90 % of the noise stays in the loss's quadratic zone (a first-principles choice).
inline constexpr double kNoiseFloorScaleFactor = 2.1459660262893472;

struct NoiseFloor {
  double sigma = 0;    // sqrt((sigma_x^2 + sigma_y^2) / 2): per-component noise [length]
  double sigma_x = 0;  // 1.4826 MAD of the x displacements about their median [length]
  double sigma_y = 0;  // ... of the y displacements
  Eigen::Vector2d median_displacement = Eigen::Vector2d::Zero();  // the block's motion [length]
  Eigen::Index discs = 0;                                         // columns used (finite ones)
};

// The scatter of the displacements observed - initial (same columns, discs of one rigid block):
// each component minus its median, sigma = 1.4826 x the median absolute deviation (the Gaussian
// consistency constant, 1 / Phi^-1(3/4); Rousseeuw & Croux 1993), robust to the few discs that
// do not move with the block. Columns with a non-finite coordinate are skipped. Throws
// std::invalid_argument when the sizes differ or fewer than 10 finite columns remain.
[[nodiscard]] NoiseFloor noise_floor(const Eigen::Matrix2Xd& initial,
                                     const Eigen::Matrix2Xd& observed);

}  // namespace tridem::fit
