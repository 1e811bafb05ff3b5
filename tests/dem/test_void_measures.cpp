// Cavities, overhangs and scarps (dem::surface_voids) on assemblies with known answers: a flat
// hexagonal layer (its largest vertical gap and largest empty circle are analytic), a step of known
// height, a bridge of discs over a cavity, the basement's blocks under the cover, and the ordinary
// pores of a settled random packing.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <vector>

#include "dem/measures.hpp"
#include "fixtures.hpp"

using namespace tridem::dem;

namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;
const double kSqrt3 = std::sqrt(3.0);

struct Discs {
  Eigen::Matrix2Xd pos;
  Eigen::VectorXd radius;
};

Discs from(const std::vector<Eigen::Vector2d>& c, double r) {
  Discs d;
  d.pos.resize(2, static_cast<Eigen::Index>(c.size()));
  for (std::size_t k = 0; k < c.size(); ++k) d.pos.col(static_cast<Eigen::Index>(k)) = c[k];
  d.radius = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(c.size()), r);
  return d;
}

// Touching discs of radius r in hexagonal rows on y = 0 (row k at y = r + k sqrt(3) r, odd rows
// shifted by r), x in [0, width], rows [0, rows_at(x)) at each x; `keep` drops discs.
std::vector<Eigen::Vector2d> hex_layer(double r, double width,
                                       const std::function<int(double)>& rows_at,
                                       const std::function<bool(double, int)>& keep = {}) {
  std::vector<Eigen::Vector2d> c;
  for (int k = 0; k < 200; ++k)
    for (double x = r + (k % 2) * r; x + r <= width + 1e-9; x += 2 * r)
      if (k < rows_at(x) && (!keep || keep(x, k))) c.emplace_back(x, r + k * kSqrt3 * r);
  return c;
}

Geometry box(double width) {
  Geometry g;
  g.width = width;
  g.tip_x = 0.5 * width;
  g.fault_dip_rad = 45.0 / kDeg;
  return g;
}

}  // namespace

TEST_CASE("surface voids: a flat hexagonal layer has pores only and no scarp", "[dem][voids]") {
  const double r = 1.0, width = 40.0;
  const Discs d = from(hex_layer(r, width, [](double) { return 8; }), r);
  const SurfaceVoids v = surface_voids(d.pos, d.radius, box(width), 0.0, MeasureOptions{});
  CHECK(v.spacing == Approx(0.1 * r));
  CHECK(v.grain_radius == r);
  CHECK_FALSE(v.overhang());
  CHECK(v.overhang_width == 0.0);
  // Neighbouring rows sqrt(3) r apart: the tallest gap on a line is (sqrt 3 - 1) r, next to a
  // contact (the line's chord through the row between shrinks to a point); the largest empty
  // circle is the triangular pore's, 2 r / sqrt 3 - r = 0.155 r about its centre (a line passes
  // within h / 2 = 0.05 r of it: clearance within 0.05 r below).
  CHECK(v.max_void_height <= (kSqrt3 - 1) * r + 1e-9);
  CHECK(v.max_void_height > 0.3 * r);
  CHECK(v.max_void_clearance <= (2 / kSqrt3 - 1) * r + 1e-9);
  CHECK(v.max_void_clearance >= (2 / kSqrt3 - 1) * r - 0.05 * r);
  // The top's roughness has the period 2 r; the smoothing window (21 lines, 2.1 r) leaves a
  // ripple of 0.06 r, 0.6 deg over the 6-unit chord: flat within 1 deg.
  CHECK(v.scarp_dip_deg < 1.0);
}

TEST_CASE("surface voids: a step of known height gives a scarp of atan(h / 6)", "[dem][voids]") {
  const double r = 1.0, width = 60.0;
  // 10 rows left of x = 30, 7 right of it: the step is 3 sqrt(3) r = 5.20 high.
  const Discs d = from(hex_layer(r, width, [](double x) { return x < 30.0 ? 10 : 7; }), r);
  const SurfaceVoids v = surface_voids(d.pos, d.radius, box(width), 0.0, MeasureOptions{});
  const double step = 3 * kSqrt3 * r;
  // The smoothed flats are level to 0.02 r; the step (zigzag edge + rounding + smoothing, < 4 r
  // wide) lies inside the 6-unit chord: dip within 0.5 deg of atan(h / 6) = 40.9 deg.
  CHECK(v.scarp_dip_deg == Approx(std::atan(step / 6.0) * kDeg).margin(0.5));
  CHECK(v.scarp_rise == Approx(-step).margin(0.1));
  CHECK(v.scarp_x == Approx(30.0).margin(3.0));
  CHECK_FALSE(v.overhang());
  // The same step spread over 12 units (1 row per 4 units) reads half as steep over 6 units.
  const Discs ramp = from(
      hex_layer(r, width, [](double x) { return x < 24.0   ? 10
                                                : x < 28.0 ? 9
                                                : x < 32.0 ? 8
                                                           : 7; }),
      r);
  const SurfaceVoids w = surface_voids(ramp.pos, ramp.radius, box(width), 0.0, MeasureOptions{});
  CHECK(w.scarp_dip_deg < v.scarp_dip_deg - 5.0);
}

TEST_CASE("surface voids: a bridge of discs over a cavity is an overhang", "[dem][voids]") {
  const double r = 1.0, width = 40.0;
  // Rows 4-6 removed for centres in [14, 26]: rows 0-3 floor it, rows 7-9 bridge it.
  const double a = 14.0, b = 26.0;
  const Discs d =
      from(hex_layer(
               r, width, [](double) { return 10; },
               [&](double x, int k) { return !(k >= 4 && k <= 6 && x >= a && x <= b); }),
           r);
  const SurfaceVoids v = surface_voids(d.pos, d.radius, box(width), 0.0, MeasureOptions{});
  CHECK(v.overhang());
  // Lines where a disc of radius r fits: centres at least 2 r from every remaining centre; the
  // removed centres span b - a = 12; the cavity's side walls are discs: within one diameter.
  CHECK(v.overhang_width == Approx(b - a).margin(2 * r));
  CHECK(v.overhang_x_first > a - 2 * r);
  CHECK(v.overhang_x_last < b + 2 * r);
  // Between rows 3 and 7 (4 sqrt(3) r apart): 4 sqrt(3) r - 2 r through the centres, up to
  // 4 sqrt(3) r next to a contact.
  CHECK(v.max_void_height >= 4 * kSqrt3 * r - 2 * r - 1e-9);
  CHECK(v.max_void_height <= 4 * kSqrt3 * r + 1e-9);
  CHECK(v.max_void_clearance >= r);
  // A cavity one disc narrower than the largest grain's diameter holds no such disc: rows 4-6
  // without the one disc of each at x = 20 (row 5 has none there: its discs sit at odd x).
  const Discs one = from(hex_layer(
                             r, width, [](double) { return 10; },
                             [](double x, int k) { return !(k >= 4 && k <= 6 && x == 20.0); }),
                         r);
  const SurfaceVoids u = surface_voids(one.pos, one.radius, box(width), 0.0, MeasureOptions{});
  CHECK_FALSE(u.overhang());
  CHECK(u.max_void_clearance < r);
}

TEST_CASE(
    "surface voids: the basement's top follows the blocks; a block under the cover is no void",
    "[dem][voids]") {
  Geometry g = box(100.0);
  const double s = 6.0, lift = s * std::sin(g.fault_dip_rad), run = s * std::cos(g.fault_dip_rad);
  // Reverse: the hanging-wall top is raised left of the moved tip; the footwall top right of it.
  CHECK(basement_top_at(g, s, 10.0) == Approx(lift));
  CHECK(basement_top_at(g, s, 50.0 + run - 0.01) == Approx(lift));
  CHECK(basement_top_at(g, s, 50.0 + run + 0.01) == 0.0);
  // Normal: the dropped hanging wall, the footwall's exposed fault face, the footwall top.
  CHECK(basement_top_at(g, -s, 10.0) == Approx(-lift));
  CHECK(basement_top_at(g, -s, 50.0 - 0.5 * run) == Approx(-0.5 * lift));
  CHECK(basement_top_at(g, -s, 60.0) == 0.0);
  // A disc in the wedge under the hanging wall's fault face and one on the block above it, in
  // one vertical line: the block between them is basement, not a void of the cover (the line's
  // gap would be over 3 units tall otherwise).
  Eigen::Matrix2Xd pos(2, 2);
  const double x = 50.0 + 0.75 * run;
  pos << x, x, 0.5, lift + 1.0;
  const Eigen::VectorXd radius = Eigen::Vector2d(0.5, 1.0);
  const SurfaceVoids v = surface_voids(pos, radius, g, s, MeasureOptions{});
  CHECK(v.lines > 0);
  CHECK(v.max_void_height == 0.0);
  CHECK_FALSE(v.overhang());
  // Without slip the block is not there: the gap between the two discs is lift - 1 = 3.24 through
  // their centres and at most lift + 1 - sqrt(0.75) - 0.5 at the small disc's side.
  const SurfaceVoids flat = surface_voids(pos, radius, g, 0.0, MeasureOptions{});
  CHECK(flat.max_void_height >= lift - 1.0);
  CHECK(flat.max_void_height <= lift + 0.5 - std::sqrt(0.75));
}

TEST_CASE("surface voids: the ordinary pores of a settled packing are no overhang",
          "[dem][voids]") {
  const Assembly& a = testing::small_assembly();
  const SurfaceVoids v = surface_voids(a.position, a.radius, box(a.width), 0.0, MeasureOptions{});
  CHECK(v.grain_radius == 1.0);
  CHECK(v.spacing == Approx(0.05));
  CHECK(v.lines > 0);
  CHECK_FALSE(v.overhang());
  CHECK(v.max_void_clearance < v.grain_radius);
  // Measured: tallest gap 2.19 (a line next to a contact; the calibration's whole runs: 1.6-3.1),
  // largest empty circle 0.38 r_max, scarp 10.3 deg (the grain roughness of a settled top over 6
  // units: a rise of 1.1 between smoothed heights).
  CHECK(v.max_void_height > 0.0);
  CHECK(v.max_void_height < 4.0 * v.grain_radius);
  CHECK(v.scarp_dip_deg < 15.0);
}
