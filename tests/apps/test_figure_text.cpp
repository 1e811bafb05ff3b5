// Every figure type of `tridem plot`, `tridem trishear --plot`, `tridem fit --plot/--plot-map`
// and `tridem lab` at its default size: no text's ink (cairo_text_extents, recorded by
// plot::TextLog) leaves the canvas. The figures are drawn in this process through the commands'
// own CLI11 callbacks, from one tiny sweep (two cases, a misfit map, a velocity fit).
#include <catch2/catch.hpp>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands/commands.hpp"
#include "plot/lab_figure.hpp"
#include "plot/page.hpp"
#include "simulate_test_util.hpp"
#include "sweep_test_util.hpp"
#include "traces_test_util.hpp"

namespace fs = std::filesystem;
using tridem::app::plot::PlacedText;
using tridem::app::plot::TextLog;
using tridem_test::run_tridem;
using tridem_test::TempDir;

namespace {

// A tiny sweep of two cases whose fits carry a 6 x 5 misfit map.
struct Study {
  TempDir dir{"figure-text"};
  fs::path folder = dir.path / "study";
  Study() {
    const auto sweep = run_tridem(
        dir.path, "sweep --breaking-strain 0.02,0.1 --dip 45 " + sweep_test::tiny_settings() +
                      " --fit-arg=--evaluations=200 --fit-arg=--starts=1 --fit-arg=--map=6x5 "
                      "--jobs 2 --quiet -o '" +
                      folder.string() + "'");
    if (sweep.status != 0) FAIL("sweep failed: " << sweep.err);
  }
};

const Study& study() {
  static const Study s;
  return s;
}

// Runs one tridem command line in this process (the subcommands' callbacks draw the figure).
void run_cli(const std::string& line) {
  CLI::App root{"tridem"};
  root.require_subcommand(1);
  tridem::app::add_plot_command(root);
  tridem::app::add_trishear_command(root);
  tridem::app::add_fit_command(root);
  root.parse(line, false);
}

// The texts of `log` whose ink leaves their page (0.5 pt allowed for antialiasing), as lines.
std::string outside(const TextLog& log) {
  std::ostringstream s;
  for (const PlacedText& t : log.texts()) {
    const double tol = 0.5;
    if (t.ink.w <= 0 && t.ink.h <= 0) continue;  // a blank label has no ink
    if (t.ink.x < -tol || t.ink.y < -tol || t.ink.x + t.ink.w > t.page_width_pt + tol ||
        t.ink.y + t.ink.h > t.page_height_pt + tol)
      s << "\"" << t.text << "\": ink x " << t.ink.x << " to " << t.ink.x + t.ink.w << ", y "
        << t.ink.y << " to " << t.ink.y + t.ink.h << " on a page of " << t.page_width_pt << " x "
        << t.page_height_pt << " pt\n";
  }
  return s.str();
}

}  // namespace

TEST_CASE("figures: no text of any figure type leaves its canvas", "[apps][plot]") {
  const Study& s = study();
  const fs::path out = s.dir.path;
  const std::string run =
      "'" + (s.folder / "breaking_strain=0.02,dip=45" / "run.h5").string() + "'";
  const std::string folder = "'" + s.folder.string() + "'";
  const std::vector<std::pair<std::string, std::string>> figures = {
      {"DEM frame", "plot " + run + " -o '" + (out / "frame.svg").string() + "'"},
      {"frames", "plot " + run + " --figure frames -o '" + (out / "frames.svg").string() + "'"},
      {"vectors", "plot " + run + " --figure vectors -o '" + (out / "vectors.svg").string() + "'"},
      {"fit overlay", "plot " + run + " --figure fit -o '" + (out / "fit.svg").string() + "'"},
      {"fit overlay, full width",
       "plot " + run + " --figure fit --full -o '" + (out / "fit-full.svg").string() + "'"},
      {"misfit map", "plot " + run + " --figure misfit -o '" + (out / "misfit.svg").string() + "'"},
      {"study p/s", "plot " + folder + " -o '" + (out / "study.svg").string() + "'"},
      {"ps", "plot " + folder + " --figure ps --x breaking-strain -o '" +
                 (out / "ps.svg").string() + "'"},
      {"calibration", "plot " + folder + " --figure calibration --x breaking-strain -o '" +
                          (out / "calibration.svg").string() + "'"},
      {"trishear",
       "trishear --dip 45 --ps 2 --apex 60 --slip 26.4 --tip 0,0 --beds 4,8,12,16,20 "
       "--x-range -60,60 --dx 1 -o '" +
           (out / "t.h5").string() + "' --plot '" + (out / "t.svg").string() + "'"},
  };
  SECTION("plot and trishear --plot") {
    for (const auto& [name, line] : figures) {
      INFO(name << ": tridem " << line);
      TextLog log;
      REQUIRE_NOTHROW(run_cli(line));
      CHECK(log.texts().size() >= 3);
      INFO(outside(log));
      CHECK(outside(log).empty());
    }
  }

  SECTION("fit --traces --plot") {
    tridem_test::write_folded_traces(out / "traces.csv");
    TextLog log;
    REQUIRE_NOTHROW(run_cli("fit --traces '" + (out / "traces.csv").string() +
                            "' --dip 40 --evaluations 150 --map 6x5 -o '" +
                            (out / "traces.json").string() + "' --plot '" +
                            (out / "traces.svg").string() + "' --plot-map '" +
                            (out / "traces-map.svg").string() + "'"));
    CHECK(log.texts().size() >= 6);
    INFO(outside(log));
    CHECK(outside(log).empty());
  }

  SECTION("lab") {
    std::vector<tridem::app::plot::LabCurve> curves;
    for (double eps : {0.01, 0.05})
      for (double resolution : {1.0, 2.0})
        for (bool tension : {true, false}) {
          tridem::app::plot::LabCurve c{eps, resolution, tension, {}, {}};
          for (int k = 0; k <= 20; ++k) {
            c.strain.push_back(0.1 * k);
            c.stress.push_back((tension ? 1.0 : 1.3) * 0.1 * k / (1 + 0.1 * k));
          }
          curves.push_back(c);
        }
    TextLog log;
    tridem::app::plot::write_lab_figure(out / "lab.svg", curves, {1.0, 2.0});
    CHECK(log.texts().size() >= 6);
    INFO(outside(log));
    CHECK(outside(log).empty());
  }
}

TEST_CASE("figures: the text log records a text's ink where the page draws it", "[apps][plot]") {
  const TempDir dir("text-log");
  TextLog log;
  {
    tridem::app::plot::Page page(dir.path / "a.svg", tridem::app::plot::Format::svg, 100, 50);
    page.text(Eigen::Vector2d(10, 20), "Hg", tridem::app::plot::Font{10});
    page.text(Eigen::Vector2d(30, 40), "Hg", tridem::app::plot::Font{10},
              tridem::app::plot::colors::black, tridem::app::plot::TextDirection::up);
    page.text(Eigen::Vector2d(95, 10), "a long label", tridem::app::plot::Font{10});
    page.finish();
  }
  REQUIRE(log.texts().size() == 3);
  const auto& right = log.texts()[0].ink;
  const auto& up = log.texts()[1].ink;
  // "Hg": ink from near the origin rightwards, cap height above the baseline, descender below.
  CHECK(right.x == Approx(10).margin(1.5));
  CHECK(right.y < 20 - 5);
  CHECK(right.y + right.h > 20);
  CHECK(right.w > 8);
  // The same text turned up: its width runs up the page from the origin, its height across.
  CHECK(up.h == Approx(right.w).margin(1e-9));
  CHECK(up.w == Approx(right.h).margin(1e-9));
  CHECK(up.y + up.h == Approx(40).margin(1.5));
  CHECK(up.x < 30);
  CHECK(log.texts()[0].page_width_pt == 100);
  // The third runs off the right edge: the check above would name it.
  CHECK(log.texts()[2].ink.x + log.texts()[2].ink.w > 100);
}
