// Fit figures (apps/plot/fit_figures): the cover top, marching squares, and `tridem plot --figure
// fit|misfit` / `tridem fit --plot` end to end on a small run, with bad input (exit 2, nothing
// written). The model beds and bed interfaces are tested in tests/trishear/test_beds.cpp.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <string>

#include "io/fit_record.hpp"
#include "io/hdf5.hpp"
#include "io/run_file.hpp"
#include "plot/fit_figures.hpp"
#include "simulate_test_util.hpp"
#include "traces_test_util.hpp"

namespace fs = std::filesystem;
using tridem_test::Result;
using tridem_test::run_tridem;
using tridem_test::slurp;

namespace {

constexpr double kRad = std::numbers::pi / 180.0;

// A small run shared by the CLI cases: fitted once (the fit is stored as /fit/4000 in run.h5 and
// written to fit.json); bare.h5 is the same run before the fit, in a folder without fit.json.
struct FitRun {
  fs::path dir;
  FitRun() {
    dir = fs::temp_directory_path() / ("tridem-test-plot-fit-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "bare");
    const Result sim = run_tridem(
        dir,
        "simulate --particles 400 --cover-thickness 12 --steps 4000 --slip-per-step 8e-4 "
        "--frames 1000 --assembly-cache none -q -o run.h5");
    if (sim.status != 0) FAIL("simulate failed: " << sim.err);
    fs::copy_file(dir / "run.h5", dir / "bare" / "bare.h5");
    const Result fit = run_tridem(dir, "fit run.h5 --map 6x5 --evaluations 200 -o fit.json");
    if (fit.status != 0) FAIL("fit failed: " << fit.err);
  }
  ~FitRun() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

const fs::path& run_dir() {
  static const FitRun run;
  return run.dir;
}

bool is_png(const fs::path& p) {
  return slurp(p).rfind("\x89PNG\r\n\x1a\n", 0) == 0;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

void check_nothing_named(const fs::path& dir, const std::string& prefix) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    CHECK(name.rfind(prefix, 0) != 0);
    CHECK(name.find(".tmp.") == std::string::npos);
  }
}

}  // namespace

TEST_CASE("the cover top ignores a proud disc", "[apps][plot][fit]") {
  // A flat top layer of discs (centres at y = 10, radius 0.5) with one disc standing at y = 14.
  Eigen::Matrix2Xd top(2, 41);
  Eigen::VectorXd r = Eigen::VectorXd::Constant(41, 0.5);
  for (int q = 0; q < 40; ++q) top.col(q) = Eigen::Vector2d(0.5 + q, 10.0);
  top.col(40) = Eigen::Vector2d(20.2, 14.0);
  CHECK(tridem::app::cover_top_height(top, r) == Approx(10.5));
}

TEST_CASE("marching squares: contours of a cone are circles, joined into one closed line",
          "[apps][plot][fit]") {
  std::vector<double> x, y;
  for (int k = 0; k <= 60; ++k) x.push_back(-1.5 + 0.05 * k);
  y = x;
  Eigen::MatrixXd z(61, 61);
  for (int i = 0; i < 61; ++i)
    for (int j = 0; j < 61; ++j) z(i, j) = std::hypot(x[j], y[i]);
  const auto segments = tridem::app::contour_segments(x, y, z, 1.0);
  REQUIRE(segments.size() > 50);
  double worst = 0;
  for (const auto& s : segments)
    for (int c = 0; c < 2; ++c) worst = std::max(worst, std::abs(s.col(c).norm() - 1.0));
  CHECK(worst < 2e-3);  // linear interpolation of r along a 0.05 edge: error ~ h^2 / 8
  const auto lines = tridem::app::join_segments(segments, 1e-9);
  REQUIRE(lines.size() == 1);
  CHECK(lines[0].cols() == static_cast<Eigen::Index>(segments.size()) + 1);
  CHECK((lines[0].col(0) - lines[0].col(lines[0].cols() - 1)).norm() < 1e-9);  // closed
  CHECK(tridem::app::contour_segments(x, y, z, 5.0).empty());  // level above the field
}

TEST_CASE("plot --figure fit draws the DEM beds with one model line per bed interface",
          "[apps][plot][fit]") {
  const fs::path& dir = run_dir();
  // From the run file's own /fit/4000 (written by tridem fit), from fit.json, as PNG/SVG/PDF.
  const Result png = run_tridem(dir, "plot run.h5 --figure fit -o overlay.png");
  REQUIRE(png.status == 0);
  CHECK(is_png(dir / "overlay.png"));
  REQUIRE(run_tridem(dir, "plot run.h5 --figure fit --fit fit.json -o overlay.svg").status == 0);
  REQUIRE(run_tridem(dir, "plot run.h5 --figure fit --full -o overlay.pdf").status == 0);
  CHECK(slurp(dir / "overlay.pdf").rfind("%PDF", 0) == 0);
  REQUIRE(
      run_tridem(dir, "plot run.h5 --figure fit --frame 1000 --width-px 900 -o early.png").status ==
      0);
  CHECK(is_png(dir / "early.png"));

  // Model beds are drawn in rgb(5%, 5%, 5%): one line per interface between consecutive beds of
  // the free discs, one for the cover top, one legend swatch.
  const tridem::app::RunData run = tridem::app::read_run_file(dir / "run.h5");
  std::set<int> beds;
  for (std::size_t i = 0; i < run.bed.size(); ++i)
    if (run.kind[i] == 0) beds.insert(run.bed[i]);
  const std::string svg = slurp(dir / "overlay.svg");
  CHECK(count(svg, "stroke:rgb(5%,5%,5%)") == beds.size() + 1);
  CHECK(count(svg, "stroke:rgb(80%,8%,8%)") >= 3);  // fault and the two zone boundaries

  // fit.json beside the run file is the last resort: a copy of the run without /fit finds it.
  fs::create_directories(dir / "beside");
  fs::copy_file(dir / "bare" / "bare.h5", dir / "beside" / "run.h5",
                fs::copy_options::overwrite_existing);
  fs::copy_file(dir / "fit.json", dir / "beside" / "fit.json",
                fs::copy_options::overwrite_existing);
  CHECK(run_tridem(dir / "beside", "plot run.h5 --figure fit -o beside.png").status == 0);
  CHECK(is_png(dir / "beside" / "beside.png"));
}

TEST_CASE("plot --figure fit finds a multi-frame fit group for any of its frames",
          "[apps][plot][fit]") {
  const fs::path& dir = run_dir();
  fs::create_directories(dir / "multi");
  const fs::path run = dir / "multi" / "run.h5";
  fs::copy_file(dir / "bare" / "bare.h5", run, fs::copy_options::overwrite_existing);
  {
    tridem::app::h5::File f(run.string(), tridem::app::h5::File::Mode::read_write);
    tridem::app::h5::Group g = f.create_group("fit/frames_1000_4000");
    for (const auto& [key, value] : std::vector<std::pair<const char*, double>>{{"ps", 1.0},
                                                                                {"apex_deg", 50.0},
                                                                                {"tip_x", 40.0},
                                                                                {"tip_y", 0.0},
                                                                                {"slip", 3.2},
                                                                                {"fault_deg", 45.0},
                                                                                {"rms", 0.3}})
      g.set_attr(key, value);
    g.set_attr("frame", std::int64_t{4000});
    g.write("frames", std::vector<std::int64_t>{1000, 4000});
  }
  const auto found = tridem::app::read_frame_fit(run, 1000);
  REQUIRE(found.has_value());
  CHECK(found->frame == 4000);
  CHECK(found->frames == std::vector<long>{1000, 4000});
  CHECK(tridem::app::model_values(*found)[tridem::fit::kApex] == Approx(50 * kRad));
  CHECK_FALSE(tridem::app::read_frame_fit(run, 2500).has_value());
  CHECK(run_tridem(dir / "multi", "plot run.h5 --figure fit -o last.png").status == 0);
  CHECK(run_tridem(dir / "multi", "plot run.h5 --figure fit --frame 1000 -o early.png").status ==
        0);
  CHECK(is_png(dir / "multi" / "early.png"));
  const Result map = run_tridem(dir / "multi", "plot run.h5 --figure misfit -o nomap.png");
  CHECK(map.status == 2);  // this group holds no map
  CHECK_FALSE(fs::exists(dir / "multi" / "nomap.png"));
}

TEST_CASE("plot --figure misfit draws the map from the JSON or the /fit group",
          "[apps][plot][fit]") {
  const fs::path& dir = run_dir();
  REQUIRE(run_tridem(dir, "plot run.h5 --figure misfit -o map.png").status == 0);
  CHECK(is_png(dir / "map.png"));
  REQUIRE(run_tridem(dir, "plot run.h5 --figure misfit --fit fit.json -o map.svg").status == 0);
  const std::string svg = slurp(dir / "map.svg");
  // 6 x 5 cells, filled with their own colour outline, plus the 48 colour-bar bands.
  CHECK(count(svg, "fill-rule:nonzero;fill:rgb(") >= 30 + 48);
}

TEST_CASE("tridem fit --plot and --plot-map use the same renderers", "[apps][plot][fit]") {
  const fs::path& dir = run_dir();
  const Result r =
      run_tridem(dir,
                 "fit run.h5 --no-store --map 4x4 --evaluations 100 --plot fitplot.svg "
                 "--plot-map fitmap.png --json");
  REQUIRE(r.status == 0);
  CHECK(is_png(dir / "fitmap.png"));
  CHECK(count(slurp(dir / "fitplot.svg"), "stroke:rgb(5%,5%,5%)") >= 2);  // model beds + legend
}

TEST_CASE("tridem fit --traces --plot draws one model line per trace bed", "[apps][plot][fit]") {
  const fs::path& dir = run_dir();
  // Five flat beds folded by a known trishear model, written as traces (bed,x,y).
  tridem_test::write_folded_traces(dir / "traces.csv");
  const Result r = run_tridem(
      dir, "fit --traces traces.csv --dip 40 --evaluations 150 --map 0 --plot traces.svg");
  REQUIRE(r.status == 0);
  // Each bed is one line, or two where the fault below the tip cuts it by more than 5 units.
  const std::size_t lines =
      count(slurp(dir / "traces.svg"), "stroke:rgb(5%,5%,5%)") - 1;  // minus the legend
  CHECK(lines >= 5);
  CHECK(lines <= 10);
}

TEST_CASE("plot --figure fit|misfit: bad input is exit 2 with a message and nothing written",
          "[apps][plot][fit]") {
  const fs::path& dir = run_dir();
  // No fit anywhere: the bare run in a folder without fit.json.
  const Result none = run_tridem(dir / "bare", "plot bare.h5 --figure fit -o bad.png");
  CHECK(none.status == 2);
  CHECK(none.err.find("no fit found") != std::string::npos);
  CHECK(none.err.find("/fit/4000") != std::string::npos);
  CHECK(none.err.find("fit.json") != std::string::npos);
  check_nothing_named(dir / "bare", "bad");

  // A fit without a misfit map.
  REQUIRE(run_tridem(dir, "fit run.h5 --no-store --map 0 --evaluations 100 -o nomap.json").status ==
          0);
  const Result nomap = run_tridem(dir, "plot run.h5 --figure misfit --fit nomap.json -o bad.png");
  CHECK(nomap.status == 2);
  CHECK(nomap.err.find("no misfit map") != std::string::npos);

  const Result unknown = run_tridem(dir, "plot run.h5 --figure nonsense -o bad.png");
  CHECK(unknown.status == 2);
  CHECK(unknown.err.find("nonsense") != std::string::npos);

  const Result missing = run_tridem(dir, "plot run.h5 --figure fit --fit nothing.json -o bad.png");
  CHECK(missing.status == 2);
  CHECK(missing.err.find("nothing.json") != std::string::npos);

  std::ofstream(dir / "broken.json") << "{\"ps\": 1, \"apex_deg\": ";
  CHECK(run_tridem(dir, "plot run.h5 --figure fit --fit broken.json -o bad.png").status == 2);
  std::ofstream(dir / "partial.json") << "{\"ps\": 1, \"apex_deg\": 40}";
  const Result partial = run_tridem(dir, "plot run.h5 --figure fit --fit partial.json -o bad.png");
  CHECK(partial.status == 2);
  CHECK(partial.err.find("tip_x") != std::string::npos);
  std::ofstream(dir / "elsewhere.json")
      << R"({"ps": 1, "apex_deg": 40, "tip_x": 10, "tip_y": 0, "slip": 2, "fault_deg": 45, "frame": 2500})";
  const Result frame = run_tridem(dir, "plot run.h5 --figure fit --fit elsewhere.json -o bad.png");
  CHECK(frame.status == 2);
  CHECK(frame.err.find("2500") != std::string::npos);
  // --frame wins over the fit's own frame.
  CHECK(
      run_tridem(dir, "plot run.h5 --figure fit --fit elsewhere.json --frame last -o elsewhere.png")
          .status == 0);

  const Result ext = run_tridem(dir, "plot run.h5 --figure misfit -o bad.gif");
  CHECK(ext.status == 2);
  check_nothing_named(dir, "bad");
}
