// `tridem plot` on DEM run files: formats by extension, the paper's colours where they belong,
// frame selection, and bad input (exit 2, no figure left behind).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "plot/page.hpp"
#include "simulate_test_util.hpp"

namespace fs = std::filesystem;
using tridem_test::Result;
using tridem_test::run_tridem;
using tridem_test::slurp;

namespace {

// One small run shared by the test cases (bonds break: large slip per step).
const fs::path& run_dir() {
  struct Dir {
    fs::path path;
    Dir() {
      path = fs::temp_directory_path() / ("tridem-test-plot-" + std::to_string(::getpid()));
      fs::remove_all(path);
      fs::create_directories(path);
      const Result r = run_tridem(
          path,
          "simulate --particles 400 --cover-thickness 12 --steps 4000 --slip-per-step 8e-4 "
          "--frames 1000 --assembly-cache none -q -o run.h5");
      if (r.status != 0) FAIL("simulate failed: " << r.err);
    }
    ~Dir() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
}

struct PixelCounts {
  int width = 0, height = 0;
  long bed_light = 0, bed_dark = 0, grey = 0, crack = 0;
};

// Classifies the PNG's pixels by the plot's palette (apps/plot/dem_frame.cpp).
PixelCounts count_pixels(const fs::path& png) {
  const tridem::app::plot::Raster image = tridem::app::plot::read_png(png);
  PixelCounts c;
  c.width = image.width;
  c.height = image.height;
  for (int y = 0; y < c.height; ++y) {
    for (int x = 0; x < c.width; ++x) {
      const std::uint32_t p = image.argb[static_cast<std::size_t>(y * c.width + x)];
      const int r = (p >> 16) & 0xff, g = (p >> 8) & 0xff, b = p & 0xff;
      auto near = [&](double rr, double gg, double bb) {
        return std::abs(r - rr * 255) < 6 && std::abs(g - gg * 255) < 6 &&
               std::abs(b - bb * 255) < 6;
      };
      if (near(0.95, 0.80, 0.45)) ++c.bed_light;
      if (near(0.30, 0.50, 0.75)) ++c.bed_dark;
      if (near(0.66, 0.66, 0.66) || near(0.76, 0.76, 0.76)) ++c.grey;
      if (near(0.75, 0.05, 0.05)) ++c.crack;
    }
  }
  return c;
}

}  // namespace

TEST_CASE("plot draws a DEM frame as PNG, SVG and PDF", "[apps][plot]") {
  const fs::path& dir = run_dir();
  REQUIRE(run_tridem(dir, "plot run.h5 -o last.png --width-px 1200").status == 0);
  REQUIRE(run_tridem(dir, "plot run.h5 --frame 1000 -o early.png --width-px 1200").status == 0);
  REQUIRE(run_tridem(dir, "plot run.h5 --frame last -o last.svg").status == 0);
  REQUIRE(run_tridem(dir, "plot run.h5 -o last.pdf").status == 0);
  CHECK(slurp(dir / "last.svg").find("<svg") != std::string::npos);
  CHECK(slurp(dir / "last.pdf").rfind("%PDF", 0) == 0);

  const PixelCounts last = count_pixels(dir / "last.png");
  CHECK(last.width == 1200);
  CHECK(last.height < last.width);  // equal scales: the cover is far wider than thick
  CHECK(last.bed_light > 1000);     // two alternating bed colours
  CHECK(last.bed_dark > 1000);
  CHECK(last.grey > 1000);  // basement blocks
  CHECK(last.crack > 0);    // broken bonds are marked
  const PixelCounts early = count_pixels(dir / "early.png");
  CHECK(early.crack < last.crack);  // fewer broken bonds at step 1000 than at the end
}

TEST_CASE("plot: bad input is exit 2 with a message and no figure", "[apps][plot]") {
  const fs::path& dir = run_dir();
  const Result no_frame = run_tridem(dir, "plot run.h5 --frame 2500 -o bad.png");
  CHECK(no_frame.status == 2);
  CHECK(no_frame.err.find("--frame = 2500") != std::string::npos);
  CHECK(no_frame.err.find("1000, 4000") != std::string::npos);  // lists the stored frames
  const Result bad_ext = run_tridem(dir, "plot run.h5 -o bad.gif");
  CHECK(bad_ext.status == 2);
  CHECK(bad_ext.err.find("bad.gif") != std::string::npos);
  std::ofstream(dir / "foreign.h5") << "not HDF5";
  const Result foreign = run_tridem(dir, "plot foreign.h5 -o bad.png");
  CHECK(foreign.status == 2);
  CHECK(foreign.err.find("foreign.h5") != std::string::npos);
  const Result missing = run_tridem(dir, "plot nothing.h5 -o bad.png");
  CHECK(missing.status == 2);
  for (const auto& e : fs::directory_iterator(dir))
    CHECK(e.path().filename().string().rfind("bad", 0) != 0);
  for (const auto& e : fs::directory_iterator(dir))
    CHECK(e.path().filename().string().find(".tmp.") == std::string::npos);
}
