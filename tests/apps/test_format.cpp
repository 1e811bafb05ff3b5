// The one number formatter (apps/common/format.hpp): each form against printf's or
// std::to_chars' reading of the same value, and the round trip of the exact form.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

#include "common/format.hpp"

using namespace tridem::app;

TEST_CASE("fmt::shortest reads back to the same double", "[format]") {
  for (double v : {0.1 + 0.2, 1e-5, 0.032, 26.4, -3.0, 1.0 / 3.0, 6.02214076e23}) {
    const std::string s = fmt::shortest(v);
    CHECK(std::stod(s) == v);
  }
  CHECK(fmt::shortest(0.05) == "0.05");
  CHECK(fmt::shortest(1056000) == "1056000");
}

TEST_CASE("fmt::general and fmt::fixed follow printf, n/a for non-finite", "[format]") {
  CHECK(fmt::general(0.123456, 3) == "0.123");
  CHECK(fmt::general(123456.0, 3) == "1.23e+05");
  CHECK(fmt::fixed(2.345, 1) == "2.3");
  CHECK(fmt::fixed(-0.5, 2) == "-0.50");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(fmt::general(nan, 3) == "n/a");
  CHECK(fmt::fixed(std::numeric_limits<double>::infinity(), 2) == "n/a");
  CHECK(fmt::plus_minus(1.234, 0.056, 2) == "1.23 ± 0.06");
  CHECK(fmt::plus_minus(1.234, nan, 2) == "1.23");
  CHECK(fmt::plus_minus(nan, 0.1, 2) == "n/a");
  CHECK(fmt::integer(5.0) == "5");
  CHECK(fmt::integer(nan) == "n/a");
}

TEST_CASE("fmt::tick snaps rounding residue to zero", "[format]") {
  CHECK(fmt::tick(-1e-17, 0.1) == "0");
  CHECK(fmt::tick(0.30000000000000004, 0.1) == "0.3");
  CHECK(fmt::tick(2500, 500) == "2500");
}
