// Round trip through the HDF5 wrapper: every dataset kind, nested groups, attributes on the
// file, a group and a dataset, children listing, exists(), and errors that name the path.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>

#include "io/hdf5.hpp"

namespace fs = std::filesystem;
using tridem::app::h5::File;

namespace {
fs::path temp_file(const std::string& stem) {
  return fs::temp_directory_path() / (stem + "_" + std::to_string(::getpid()) + ".h5");
}
}  // namespace

TEST_CASE("hdf5: datasets, groups and attributes round-trip exactly", "[apps][hdf5]") {
  const fs::path path = temp_file("tridem_h5_roundtrip");
  const std::vector<double> d = {1.5, -2.25, std::numeric_limits<double>::max(), 0.0};
  const std::vector<std::int64_t> i64 = {1, -2, std::numeric_limits<std::int64_t>::max()};
  const std::vector<std::int32_t> i32 = {7, -8, 9};
  const std::vector<std::int8_t> i8 = {-128, 0, 127};
  Eigen::Matrix2Xd pts(2, 3);
  pts << 1, 2, 3, 4, 5, 6;
  {
    File f(path.string(), File::Mode::truncate);
    f.set_attr("version", "0.1.0");
    f.set_attr("count", 42);
    f.set_attr("scale", 250.0);
    auto g = f.create_group("frames/000001");
    g.write("d", d);
    g.write("i64", i64);
    g.write("i32", i32);
    g.write("i8", i8);
    g.write("position", pts);
    g.set_attr("slip", 26.4);
    g.set_attr("units", "length", "position");
    f.write("empty", std::vector<double>{});
    f.require_group("frames/000002");
    f.require_group("frames/000002");  // opening an existing group is fine
  }
  File f(path.string(), File::Mode::read);
  CHECK(f.attr_string("version") == "0.1.0");
  CHECK(f.attr_int64("count") == 42);
  CHECK(f.attr_double("scale") == 250.0);
  CHECK(f.exists("frames/000001/position"));
  CHECK(f.exists("/frames/000002"));
  CHECK_FALSE(f.exists("frames/000003"));
  CHECK_FALSE(f.exists("nothing/at/all"));
  CHECK(f.open_group("frames").children() == std::vector<std::string>{"000001", "000002"});
  auto g = f.open_group("frames/000001");
  CHECK(g.read_doubles("d") == d);
  CHECK(g.read_int64("i64") == i64);
  CHECK(g.read_int32("i32") == i32);
  CHECK(g.read_int8("i8") == i8);
  CHECK(g.shape("position") == std::vector<std::size_t>{3, 2});
  const Eigen::Matrix2Xd back = g.read_points("position");
  CHECK(back == pts);
  // Row-major N x 2 in the file: the first row is the first point.
  CHECK(g.read_doubles("d").size() == 4);
  CHECK(g.attr_double("slip") == 26.4);
  CHECK(g.attr_string("units", "position") == "length");
  CHECK(g.has_attr("slip"));
  CHECK_FALSE(g.has_attr("nope"));
  CHECK(f.read_doubles("empty").empty());
  fs::remove(path);
}

TEST_CASE("hdf5: failures throw with the file and object path", "[apps][hdf5]") {
  const fs::path path = temp_file("tridem_h5_errors");
  {
    File f(path.string(), File::Mode::truncate);
    f.write("x", std::vector<double>{1.0});
    REQUIRE_THROWS_WITH(f.write("x", std::vector<double>{2.0}),
                        Catch::Contains(path.string() + ":/x"));
    REQUIRE_THROWS_WITH(f.read_doubles("missing"), Catch::Contains("missing"));
    REQUIRE_THROWS_WITH(f.read_int64("x"), Catch::Contains("integer"));
    REQUIRE_THROWS_WITH(f.read_points("x"), Catch::Contains("N x 2"));
    REQUIRE_THROWS(f.attr_double("absent"));
  }
  REQUIRE_THROWS_WITH(File("/nonexistent-dir/x.h5", File::Mode::truncate),
                      Catch::Contains("/nonexistent-dir/x.h5"));
  REQUIRE_THROWS_WITH(File(path.string() + ".none", File::Mode::read),
                      Catch::Contains("cannot open"));
  fs::remove(path);
}
