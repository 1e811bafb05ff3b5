// fit::noise_floor: the rigid block's displacement scatter (docs/fit.md "Noise-floor robust
// scale"), checked against the Gaussian it is drawn from.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <stdexcept>

#include "fit/noise_floor.hpp"

using tridem::fit::kNoiseFloorScaleFactor;
using tridem::fit::noise_floor;

namespace {

// A block carried by `shift` with Gaussian noise of per-component sd `sigma`; the first
// `outliers` columns moved a further `far` in x and y (discs that left the block).
struct Block {
  Eigen::Matrix2Xd initial, observed;
};
Block noisy_block(int n, double sigma, Eigen::Vector2d shift, int outliers, double far,
                  unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::uniform_real_distribution<double> place(0.0, 100.0);
  Block b{Eigen::Matrix2Xd(2, n), Eigen::Matrix2Xd(2, n)};
  for (int k = 0; k < n; ++k) {
    b.initial.col(k) << place(rng), place(rng);
    b.observed.col(k) = b.initial.col(k) + shift + Eigen::Vector2d(noise(rng), noise(rng));
    if (k < outliers) b.observed.col(k) += Eigen::Vector2d(far, far);
  }
  return b;
}

}  // namespace

TEST_CASE("noise floor: the scale factor is the 90 % point of a 2-D Gaussian residual norm") {
  // chi2 with 2 degrees of freedom: P(|r|^2 / sigma^2 <= q) = 1 - exp(-q / 2) = 0.9.
  CHECK(kNoiseFloorScaleFactor * kNoiseFloorScaleFactor == Approx(-2 * std::log(0.1)));
  std::mt19937_64 rng(7);
  std::normal_distribution<double> z(0.0, 1.0);
  const int n = 200000;
  int inside = 0;
  for (int k = 0; k < n; ++k) inside += std::hypot(z(rng), z(rng)) <= kNoiseFloorScaleFactor;
  // binomial sd sqrt(0.09 / n) = 6.7e-4: within 5 sd
  CHECK(static_cast<double>(inside) / n == Approx(0.9).margin(3.4e-3));
}

TEST_CASE("noise floor: recovers a Gaussian block's sigma and its rigid motion") {
  const Eigen::Vector2d shift(18.7, 18.7);  // slip 26.4 up a 45-degree fault
  const Block b = noisy_block(20000, 0.3, shift, 0, 0.0, 11);
  const auto f = noise_floor(b.initial, b.observed);
  CHECK(f.discs == 20000);
  // MAD's relative standard error for n = 20000 is 1 / sqrt(2 n 0.37) = 0.8 %: 4 %
  CHECK(f.sigma_x == Approx(0.3).epsilon(0.04));
  CHECK(f.sigma_y == Approx(0.3).epsilon(0.04));
  CHECK(f.sigma == Approx(0.3).epsilon(0.03));
  CHECK(f.median_displacement.x() == Approx(shift.x()).margin(0.02));
  CHECK(f.median_displacement.y() == Approx(shift.y()).margin(0.02));
}

TEST_CASE("noise floor: a few per cent of discs off the block barely move it") {
  // 3 % gross outliers: the MAD solves 0.97 P(|Z| < q) = 0.5, q = 0.6994 against 0.6745 (+3.7 %).
  const Block b = noisy_block(20000, 0.3, {5.0, 5.0}, 600, 25.0, 13);
  const auto f = noise_floor(b.initial, b.observed);
  CHECK(f.sigma == Approx(0.3 * 1.037).epsilon(0.03));
  // The standard deviation, by contrast, is ruined: sqrt(0.03) x 25 = 4.3.
  const Eigen::Matrix2Xd d = b.observed - b.initial;
  const double sd_x =
      std::sqrt((d.row(0).array() - d.row(0).mean()).square().sum() / (d.cols() - 1.0));
  CHECK(sd_x > 10 * f.sigma_x);
}

TEST_CASE("noise floor: non-finite columns are skipped, bad sizes and tiny blocks refused") {
  Block b = noisy_block(50, 0.1, {1.0, 0.0}, 0, 0.0, 3);
  b.observed(0, 4) = NAN;
  CHECK(noise_floor(b.initial, b.observed).discs == 49);
  CHECK_THROWS_AS(noise_floor(b.initial, b.observed.leftCols(49)), std::invalid_argument);
  CHECK_THROWS_AS(noise_floor(b.initial.leftCols(9), b.observed.leftCols(9)),
                  std::invalid_argument);
}
