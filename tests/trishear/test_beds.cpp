// The forward-modelled bed interfaces (trishear/beds): the model-bed builder against trishear's
// exact cases (slip 0, rigid blocks) and the interfaces between consecutive beds.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "trishear/beds.hpp"

using namespace tridem::trishear;

namespace {

constexpr double kRad = std::numbers::pi / 180.0;

// Fault 45 deg, s = 1, initial tip (50, 0).
Params<double> params(double ps, double apex_deg) {
  return {45 * kRad, apex_deg * kRad, ps, 1.0, 50, 0};
}

}  // namespace

TEST_CASE("model beds: slip 0 gives the initial horizontal lines, rigid blocks move exactly",
          "[trishear][beds]") {
  const std::vector<double> elevations = {2.0, 7.5, 12.0};
  const auto flat = model_beds(params(1.5, 60), 0.0, elevations, 0.0, 100.0, 0.5);
  REQUIRE(flat.size() == 3);
  for (std::size_t b = 0; b < flat.size(); ++b) {
    REQUIRE(flat[b].cols() == 201);  // 0, 0.5, ..., 100
    CHECK(flat[b](0, 0) == 0.0);
    CHECK(flat[b](0, 200) == 100.0);
    for (Eigen::Index k = 0; k < flat[b].cols(); ++k) {
      CHECK(flat[b](1, k) == Approx(elevations[b]).margin(1e-12));
      CHECK(flat[b](0, k) == Approx(0.5 * static_cast<double>(k)).margin(1e-12));
    }
  }
  // After slip 4 (p/s 1.5, apex 60 deg, tip (50, 0), fault 45 deg): far behind the tip in the
  // hanging wall a bed moves by exactly the slip vector; far ahead in the footwall it stays.
  const double slip = 4.0;
  const auto moved = model_beds(params(1.5, 60), slip, {2.0}, 0.0, 100.0, 0.5);
  const Eigen::Vector2d shift = slip * Eigen::Vector2d(std::cos(45 * kRad), std::sin(45 * kRad));
  CHECK(moved[0](0, 20) == Approx(10.0 + shift.x()).margin(1e-9));  // initial (10, 2)
  CHECK(moved[0](1, 20) == Approx(2.0 + shift.y()).margin(1e-9));
  CHECK(moved[0](0, 190) == Approx(95.0).margin(1e-9));  // initial (95, 2): footwall
  CHECK(moved[0](1, 190) == Approx(2.0).margin(1e-9));
  CHECK_THROWS_AS(model_beds(params(1, 60), 1, {1.0}, 10.0, 10.0, 0.5), std::invalid_argument);
}

TEST_CASE("bed interfaces lie midway between consecutive beds", "[trishear][beds]") {
  // Beds k = 0..3 fill y in [3k + 0.2, 3k + 2.8]: interfaces at 3, 6, 9.
  Eigen::Matrix2Xd xy(2, 40);
  std::vector<int> bed;
  for (int k = 0; k < 4; ++k)
    for (int q = 0; q < 10; ++q) {
      xy.col(k * 10 + q) = Eigen::Vector2d(q, 3.0 * k + 0.2 + 2.6 * q / 9.0);
      bed.push_back(k);
    }
  const std::vector<double> lines = bed_interfaces(xy, bed, 12.5);
  REQUIRE(lines.size() == 4);
  CHECK(lines[0] == Approx(3.0));
  CHECK(lines[1] == Approx(6.0));
  CHECK(lines[2] == Approx(9.0));
  CHECK(lines[3] == 12.5);
  CHECK(bed_interfaces(xy, bed, NAN).size() == 3);
}
