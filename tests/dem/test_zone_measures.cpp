// Measures of the fault zone and of the velocity transition (dem/measures.hpp, fault.cpp and
// velocity.cpp) against constructed cases: the main fault of a cluster, the localisation index,
// and the transition zone of a synthetic displacement field (a rigid hanging wall, a linear
// decrease across a triangular zone rooted at the corner, a footwall at rest).
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "dem/measures.hpp"

using namespace tridem::dem;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

// Geometry of the synthetic fields: fault dip 45 deg, initial tip (100, 0), width 200.
Geometry geometry() {
  Geometry g;
  g.width = 200;
  g.tip_x = 100;
  g.tip_y = 0;
  g.fault_dip_rad = 45 / kDeg;
  return g;
}

// Discs on a 0.5 grid over [0, 200) x [0, 40) at the window start; displacement = fraction(p) x
// increment along the fault. The zone above the corner is bounded by a hanging-wall edge rising
// to the left at 25 deg and a footwall edge rising to the right at 70 deg; the fraction falls
// linearly from 1 to 0 between them (`profile` maps the position across the zone, 0 at the
// hanging-wall edge and 1 at the footwall edge, to the fraction).
struct Field {
  Eigen::Matrix2Xd position, displacement;
  std::vector<std::int8_t> kind;
  Eigen::Vector2d corner;
  double increment = 0.1;
};

template <class Profile>
Field synthetic_field(double start_slip, Profile profile) {
  const Geometry g = geometry();
  Field f;
  f.corner = Eigen::Vector2d(g.tip_x, g.tip_y) + start_slip * g.up_dip();
  std::vector<Eigen::Vector2d> points;
  for (double y = 0.25; y < 40; y += 0.5)
    for (double x = 0.25; x < 200; x += 0.5) points.emplace_back(x, y);
  const auto n = static_cast<Eigen::Index>(points.size());
  f.position.resize(2, n);
  f.displacement.resize(2, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector2d p = points[static_cast<std::size_t>(i)];
    f.position.col(i) = p;
    const double h = p.y() - f.corner.y();
    double frac = p.x() < f.corner.x() ? 1.0 : 0.0;
    if (h > 0) {
      const double hw = f.corner.x() - h / std::tan(25 / kDeg),
                   fw = f.corner.x() + h / std::tan(70 / kDeg);
      frac = p.x() < hw ? 1.0 : p.x() > fw ? 0.0 : profile((p.x() - hw) / (fw - hw));
    }
    f.displacement.col(i) = frac * f.increment * g.up_dip();
  }
  f.kind.assign(static_cast<std::size_t>(n), 0);
  return f;
}

}  // namespace

TEST_CASE("main fault: the principal segment of a cluster, its angle, and the localisation index",
          "[dem][measures][zone]") {
  // 21 points on a 30 deg line from (10, 5), and 9 points 10 units off it.
  const Eigen::Vector2d a(10, 5), dir(std::cos(30 / kDeg), std::sin(30 / kDeg)),
      normal(-dir.y(), dir.x());
  Eigen::Matrix2Xd p(2, 30);
  for (int k = 0; k <= 20; ++k) p.col(k) = a + k * dir;
  for (int k = 0; k < 9; ++k) p.col(21 + k) = a + (2.0 * k + 1) * dir + 10 * normal;
  std::vector<Eigen::Index> line(21);
  for (int k = 0; k <= 20; ++k) line[k] = k;
  const FaultSegment s = principal_segment(p, line);
  REQUIRE(s.valid());
  CHECK((s.a - a).norm() == Approx(0).margin(1e-9));
  CHECK((s.b - (a + 20 * dir)).norm() == Approx(0).margin(1e-9));
  CHECK(segment_angle_deg(s) == Approx(30).epsilon(1e-12));
  CHECK(localisation_index(p, s, 2.0) == Approx(21.0 / 30.0).epsilon(1e-12));
  CHECK(localisation_index(p, s, 11.0) == Approx(1.0));
  // A point beyond the segment's end is measured from the end, not from the line.
  Eigen::Matrix2Xd beyond(2, 1);
  beyond.col(0) = a + 25 * dir;
  CHECK(localisation_index(beyond, s, 4.9) == 0.0);
  CHECK(localisation_index(beyond, s, 5.1) == 1.0);
  // Too few points, or no spread: no segment; no points: NaN.
  CHECK_FALSE(principal_segment(p, std::vector<Eigen::Index>{0, 1}).valid());
  Eigen::Matrix2Xd same = Eigen::Matrix2Xd::Constant(2, 4, 3.0);
  CHECK_FALSE(principal_segment(same, std::vector<Eigen::Index>{0, 1, 2, 3}).valid());
  CHECK(std::isnan(segment_angle_deg(FaultSegment{})));
  CHECK(std::isnan(localisation_index(Eigen::Matrix2Xd(2, 0), s, 1.0)));
  CHECK(std::isnan(localisation_index(p, FaultSegment{}, 1.0)));
}

TEST_CASE("fault front: members of the cluster and the localisation of each frame",
          "[dem][measures][zone]") {
  // A chain of broken bonds up the fault from the moved corner plus four scattered ones far away.
  Geometry g = geometry();
  const Eigen::Vector2d up = g.up_dip();
  const double slip = 2.0;
  const Eigen::Vector2d corner = Eigen::Vector2d(g.tip_x, g.tip_y) + slip * up;
  Bonds bonds;
  Eigen::Matrix2Xd pos(2, 0);
  auto add = [&](const Eigen::Vector2d& mid) {
    const Eigen::Index n = pos.cols();
    pos.conservativeResize(2, n + 2);
    pos.col(n) = mid + Eigen::Vector2d(0.3, 0);
    pos.col(n + 1) = mid - Eigen::Vector2d(0.3, 0);
    bonds.i.push_back(static_cast<int>(n));
    bonds.j.push_back(static_cast<int>(n + 1));
    bonds.rest_length.push_back(1.0);
    bonds.break_step.push_back(10);
  };
  for (int k = 1; k <= 12; ++k) add(corner + k * up);
  for (int k = 0; k < 4; ++k) add(Eigen::Vector2d(20 + 5 * k, 30));
  SurfaceProfile top;
  for (int k = 0; k < 200; ++k) top.x.push_back(k + 0.5), top.y.push_back(40);
  const FrameView frame{100, slip, &pos, &top};
  const FrontPropagation f = front_propagation({frame}, bonds, g, top, top, MeasureOptions{});
  REQUIRE(f.fronts.size() == 1);
  const FrontSample& s = f.fronts.front();
  CHECK(s.bonds == 12);
  CHECK(s.broken == 16);
  CHECK(segment_angle_deg(s.main_fault) == Approx(45).epsilon(1e-9));
  CHECK(s.localisation == Approx(12.0 / 16.0).epsilon(1e-12));  // 2 rest lengths of the main fault
}

TEST_CASE("transition zone: a linear decrease across a triangular zone rooted at the corner",
          "[dem][measures][zone]") {
  const Geometry g = geometry();
  const MeasureOptions o;
  const double start_slip = 0.1;
  const Field f = synthetic_field(start_slip, [](double u) { return 1 - u; });
  const TransitionZone z =
      transition_zone(f.position, start_slip, f.displacement, f.increment, f.kind, g, o);
  CHECK(z.rows > 10);
  // The cells between fractions 0.85 and 0.15 span 70 % of the zone, whose width grows by
  // 1 / tan 25 + 1 / tan 70 per unit height; the line reaches width 0 at the corner.
  const double growth = 0.7 * (1 / std::tan(25 / kDeg) + 1 / std::tan(70 / kDeg));
  CHECK(z.width_height_slope == Approx(growth).margin(0.15));
  CHECK(z.apex_y == Approx(f.corner.y()).margin(3.0));
  CHECK(z.apex_x == Approx(f.corner.x()).margin(4.0));
  CHECK(z.monotonic_fraction == 1.0);
  CHECK(z.hanging_wall_angle_deg == Approx(45).epsilon(1e-9));  // rigid hanging wall moves up-dip
  CHECK(z.hanging_wall_scatter == Approx(0).margin(1e-12));
  // The boundary measure (rows with both edges, as the zone's) follows the 0.85 contour, 15 % of
  // the way into the zone: x = hw + 0.15 (fw - hw) moves by -1 / tan 25 + 0.15 x (the growth
  // above) per unit height, an antithetic dip of 29.5 deg.
  const HangingWallBoundary b =
      hanging_wall_boundary(f.position, start_slip, f.displacement, f.increment, f.kind, g, o);
  CHECK(b.rows == z.rows);
  CHECK(b.antithetic);
  const double contour =
      1 / std::tan(25 / kDeg) - 0.15 * (1 / std::tan(25 / kDeg) + 1 / std::tan(70 / kDeg));
  CHECK(b.dip_deg == Approx(std::atan(1 / contour) * kDeg).margin(1.5));

  // A rebound inside the zone (the fraction rises by 0.4 half-way across) is seen in the rows
  // wide enough to resolve it.
  const Field bump = synthetic_field(
      start_slip, [](double u) { return u < 0.5 ? 1 - u : std::min(1.0, 1.4 - u); });
  const TransitionZone zb = transition_zone(bump.position, start_slip, bump.displacement,
                                            bump.increment, bump.kind, g, o);
  CHECK(zb.monotonic_fraction < 0.8);

  // A zone of constant width has no apex; noise in the hanging wall shows as its scatter.
  Field band = synthetic_field(start_slip, [](double u) { return 1 - u; });
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.01);
  for (Eigen::Index i = 0; i < band.position.cols(); ++i) {
    const Eigen::Vector2d p = band.position.col(i);
    const double frac = p.x() < 90 ? 1.0 : p.x() > 110 ? 0.0 : (110 - p.x()) / 20;
    band.displacement.col(i) =
        frac * band.increment * g.up_dip() + Eigen::Vector2d(noise(rng), noise(rng));
  }
  const TransitionZone zc = transition_zone(band.position, start_slip, band.displacement,
                                            band.increment, band.kind, g, o);
  CHECK(std::abs(zc.width_height_slope) < 0.05);
  CHECK((std::isnan(zc.apex_y) || std::abs(zc.apex_y - band.corner.y()) > 100));
  CHECK(zc.hanging_wall_scatter == Approx(std::sqrt(2.0) * 0.01 / band.increment).epsilon(0.05));

  // Unmeasurable input: no rows.
  const TransitionZone none =
      transition_zone(f.position, start_slip, f.displacement, 0.0, f.kind, g, o);
  CHECK(none.rows == 0);
  CHECK(std::isnan(none.width_height_slope));
}
