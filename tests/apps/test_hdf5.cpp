// Round trip through the HDF5 wrapper: every dataset kind, nested groups, attributes on the
// file, a group and a dataset, children listing, exists(), renames, errors that name the path;
// strings written with a fixed length and read in either form. (The HDF5 C API is used here only
// to look at and to make what the wrapper does not: string types, a variable-length string.)
#include <hdf5.h>
#include <unistd.h>
#include <catch2/catch.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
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

TEST_CASE("hdf5: strings are written with a fixed length, in the object headers (no global heap)",
          "[apps][hdf5]") {
  const fs::path path = temp_file("tridem_h5_strings");
  const std::string long_text(20000, 'k');  // a resolved config is a few kB; this is more
  const std::string utf8 = "slip \u00b1 0.5 \u00b0";
  {
    File f(path.string(), File::Mode::truncate);
    f.set_attr("empty", "");
    f.set_attr("utf8", utf8);
    f.set_attr("long", long_text);
    f.set_attr("units", "length", "");
    f.create_group("g").set_attr("mode", "pairs");
    REQUIRE_THROWS_WITH(f.set_attr("nul", std::string("a\0b", 3)), Catch::Contains("NUL"));
  }
  {
    File f(path.string(), File::Mode::read);
    CHECK(f.attr_string("empty").empty());
    CHECK(f.attr_string("utf8") == utf8);
    CHECK(f.attr_string("long") == long_text);
    CHECK(f.open_group("g").attr_string("mode") == "pairs");
    CHECK(f.attr_info("utf8").is_string);
    CHECK_FALSE(f.has_attr("nul"));
  }
  // Fixed-length strings are variable-length ones' replacement: in the H5T_STRING class, not
  // H5T_VARIABLE, and nothing in a global heap collection (signature "GCOL", HDF5 File Format
  // Specification III.E), which no checksum covers.
  {
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    REQUIRE(file >= 0);
    const hid_t attr = H5Aopen(file, "utf8", H5P_DEFAULT);
    const hid_t type = H5Aget_type(attr);
    CHECK(H5Tget_class(type) == H5T_STRING);
    CHECK(H5Tis_variable_str(type) == 0);
    CHECK(H5Tget_size(type) == utf8.size() + 1);
    CHECK(H5Tget_cset(type) == H5T_CSET_UTF8);
    H5Tclose(type);
    H5Aclose(attr);
    H5Fclose(file);
  }
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(bytes.find("GCOL") == std::string::npos);
  CHECK(bytes.find(utf8) != std::string::npos);  // the text itself sits in the object header
  fs::remove(path);
}

TEST_CASE("hdf5: variable-length strings (older tridem files, other programs) read through the API",
          "[apps][hdf5]") {
  const fs::path path = temp_file("tridem_h5_vlen");
  {
    File f(path.string(), File::Mode::truncate);
    f.set_attr("count", std::int64_t{3});
  }
  // As tridem wrote its strings before, and h5py writes a Python str: variable-length UTF-8.
  const std::string text = "tridem-run 1";
  {
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(file >= 0);
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, H5T_VARIABLE);
    H5Tset_cset(type, H5T_CSET_UTF8);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t attr = H5Acreate2(file, "version", type, space, H5P_DEFAULT, H5P_DEFAULT);
    const char* value = text.c_str();
    REQUIRE(H5Awrite(attr, type, &value) >= 0);
    H5Aclose(attr);
    H5Sclose(space);
    H5Tclose(type);
    H5Fclose(file);
  }
  {
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    REQUIRE(bytes.find("GCOL") != std::string::npos);  // it is in a global heap
  }
  File f(path.string(), File::Mode::read);
  CHECK(f.attr_info("version").is_string);
  CHECK(f.attr_string("version") == text);
  CHECK(f.attr_int64("count") == 3);
  fs::remove(path);
}

TEST_CASE("hdf5: rename moves a link, and refuses to overwrite one", "[apps][hdf5]") {
  const fs::path path = temp_file("tridem_h5_rename");
  {
    File f(path.string(), File::Mode::truncate);
    auto fits = f.create_group("fit");
    fits.create_group(".incomplete-1000").set_attr("rms", 0.5);
    fits.create_group("2000");
    fits.rename(".incomplete-1000", "1000");
    CHECK(fits.children() == std::vector<std::string>{"1000", "2000"});
    CHECK(fits.open_group("1000").attr_double("rms") == 0.5);
    REQUIRE_THROWS_WITH(fits.rename("1000", "2000"), Catch::Contains("fit/1000"));
  }
  fs::remove(path);
}
