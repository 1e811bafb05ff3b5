// The cell grid of the neighbour list (dem/src/neighbours.hpp, internal): it refuses a point that
// is not finite with a message instead of converting NaN to an int (undefined behaviour), and a
// point far beyond the others (a disc thrown out by a blow-up) neither overflows an int nor asks
// for more cells than the cap, while every pair within a cell size stays in neighbouring cells.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

#include "neighbours.hpp"

using namespace tridem::dem;

TEST_CASE("the cell grid refuses a position that is not finite", "[dem][blowup]") {
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    Eigen::Matrix2Xd x(2, 3);
    x << 0, 1, 2, 0, bad, 1;
    CAPTURE(bad);
    try {
      (void)make_grid(x, 2.4);
      FAIL("make_grid accepted it");
    } catch (const std::invalid_argument& e) {
      const std::string m = e.what();
      CHECK(m.rfind("cell grid position[1] = (1.000000, ", 0) == 0);
      CHECK(m.find(std::isnan(bad) ? "nan" : "inf") != std::string::npos);
      CHECK(m.find("): must be finite") != std::string::npos);
    }
  }
}

TEST_CASE("the cell grid of a far point is capped and keeps near pairs in neighbouring cells",
          "[dem][blowup]") {
  const int n = 200;
  Eigen::Matrix2Xd x(2, n + 2);
  for (int i = 0; i < n; ++i) x.col(i) << 0.3 * (i % 20), 0.3 * (i / 20);
  x.col(n) << 1e300, 5.0;  // thrown far out, and a partner within one cell of it
  x.col(n + 1) << 1e300, 6.0;
  const CellGrid g = make_grid(x, 2.4);
  CHECK(static_cast<double>(g.nx) * g.ny <= kMaxCellsFloor);
  CHECK(g.nx >= 1);
  CHECK(g.ny >= 1);
  const CellBins bins = bin_discs(g, x);
  for (int c : bins.cell) {
    CHECK(c >= 0);
    CHECK(c < g.nx * g.ny);
  }
  // the far pair shares the edge column; a near pair of the bulk keeps its cells
  const int far_a = bins.cell[n], far_b = bins.cell[n + 1];
  CHECK(far_a / g.ny == g.nx - 1);
  CHECK(std::abs(far_a % g.ny - far_b % g.ny) <= 1);
  CHECK(bins.cell[0] == g.index(0, 0));
  CHECK(bins.cell[19] == g.index(2, 0));  // x = 5.7: cell 2 of 2.4
  // a grid with no far point is the uncapped one: one cell per 2.4 of extent, plus one
  const CellGrid bulk = make_grid(x.leftCols(n), 2.4);
  CHECK(bulk.nx == 3);
  CHECK(bulk.ny == 2);
}
