// `tridem plot --figure calibration`: the cases' --x and series values read from their case.toml
// (seeds grouped as packings, defaults resolved), the bad-input rules naming --x, and the figure
// drawn from hand-made ensembles (no DEM run).
#include <catch2/catch.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "plot/calibration_figure.hpp"
#include "simulate_test_util.hpp"
#include "study/cases.hpp"
#include "study/folder.hpp"

namespace fs = std::filesystem;
using namespace tridem::app;
using tridem_test::run_tridem;
using tridem_test::slurp;
using tridem_test::TempDir;

namespace {

// A sweep folder of case.toml files only: one case per settings map, named as the sweep names them.
void make_folder(const fs::path& dir,
                 const std::vector<std::map<std::string, std::string>>& settings) {
  std::vector<study::Case> cases;
  for (const auto& s : settings) {
    std::string name;
    for (const auto& [k, v] : s)
      name +=
          (name.empty() ? "" : ",") + k + "=" + (v.front() == '"' ? v.substr(1, v.size() - 2) : v);
    cases.push_back({name, s, s});
  }
  study::prepare_folder(dir, cases);
}

// equilibrium contact/settled x gravity 0.008, 0.128 x seeds 1, 2 (the calibration's layout).
void make_calibration_folder(const fs::path& dir) {
  std::vector<std::map<std::string, std::string>> settings;
  for (const char* eq : {"\"contact\"", "\"settled\""})
    for (const char* g : {"0.128", "0.008"})
      for (const char* seed : {"1", "2"})
        settings.push_back({{"equilibrium", eq}, {"gravity", g}, {"seed", seed}});
  make_folder(dir, settings);
}

}  // namespace

TEST_CASE("calibration cases: x and series values from the case settings, seeds as packings") {
  const TempDir dir("calibration-cases");
  make_calibration_folder(dir.path);
  const Calibration c = calibration_cases(dir.path, "gravity");
  CHECK(c.x_key == "gravity");
  CHECK(c.series_key == "equilibrium");
  CHECK(c.dip_deg == 45);  // simulate's default, not written in case.toml
  CHECK(c.cover_thickness == 40);
  REQUIRE(c.cases.size() == 4);
  const std::vector<double> x = {0.008, 0.128, 0.008, 0.128};
  const std::vector<std::string> series = {"\"contact\"", "\"contact\"", "\"settled\"",
                                           "\"settled\""};
  for (std::size_t k = 0; k < 4; ++k) {
    CHECK(c.cases[k].x == x[k]);
    CHECK(c.cases[k].series == series[k]);
    CHECK(c.cases[k].runs.runs.size() == 2);  // seeds 1 and 2
  }
  CHECK(c.cases[0].runs.name == "equilibrium=contact,gravity=0.008");
}

TEST_CASE("calibration cases: bad --x names the flag, the value and the rule") {
  const TempDir dir("calibration-bad");
  make_calibration_folder(dir.path / "two");
  CHECK_THROWS_WITH(calibration_cases(dir.path / "two", ""),
                    Catch::Contains("--x = \"\": --figure calibration needs"));
  CHECK_THROWS_WITH(calibration_cases(dir.path / "two", "breaking_strain"),
                    Catch::Contains("--x = breaking_strain: every case of") &&
                        Catch::Contains("breaking-strain = 0.05") &&
                        Catch::Contains("they differ in equilibrium, gravity"));
  CHECK_THROWS_WITH(calibration_cases(dir.path / "two", "equilibrium"),
                    Catch::Contains("must be a number in every case"));
  CHECK_THROWS_WITH(calibration_cases(dir.path / "two", "no-such-key"),
                    Catch::Contains("--x = no-such-key: not a tridem simulate key"));
  make_folder(dir.path / "three", {{{"gravity", "0.008"}, {"dip", "30"}, {"beds", "10"}},
                                   {{"gravity", "0.032"}, {"dip", "45"}, {"beds", "8"}}});
  CHECK_THROWS_WITH(calibration_cases(dir.path / "three", "gravity"),
                    Catch::Contains("the cases differ in beds, dip besides gravity"));
  // Underscores spell the key as the tables do.
  make_folder(dir.path / "strain", {{{"breaking-strain", "0.02"}}, {{"breaking-strain", "0.05"}}});
  const Calibration strain = calibration_cases(dir.path / "strain", "breaking_strain");
  CHECK(strain.x_key == "breaking-strain");
  CHECK(strain.series_key.empty());
  CHECK(strain.cases.size() == 2);

  // The command: exit 2 with the message; --x without the figure; a run file is not a folder.
  auto err = [&](const std::string& args) {
    const auto r = run_tridem(dir.path, args);
    CHECK(r.status == 2);
    return r.err;
  };
  CHECK_THAT(err("plot two --figure calibration -o c.png"), Catch::Contains("--x = \"\""));
  CHECK_THAT(err("plot two --figure calibration --x dip -o c.png"),
             Catch::Contains("--x = dip: every case of"));
  CHECK_THAT(err("plot two --x gravity -o c.png"),
             Catch::Contains("--x = gravity: only with --figure calibration"));
  CHECK_THAT(err("plot two --figure calibration --x gravity -o c.png"),
             Catch::Contains("no finished case"));
  CHECK_THAT(err("plot two/equilibrium=contact,gravity=0.008,seed=1/case.toml --figure calibration "
                 "--x gravity -o c.png"),
             Catch::Contains("needs a sweep folder"));
  CHECK(!fs::exists(dir.path / "c.png"));
}

TEST_CASE("calibration figure: drawn from ensembles, PNG and SVG") {
  const TempDir dir("calibration-figure");
  make_calibration_folder(dir.path / "folder");
  Calibration c = calibration_cases(dir.path / "folder", "gravity");
  for (CalibrationCase& k : c.cases)
    for (int seed = 1; seed <= 2; ++seed) {
      study::CaseMeasures m;
      m.forelimb_dip_deg = 20 + 50 * k.x + seed;
      m.fault_angle_in_cover_deg = 40 + seed;
      m.front_cluster_angle_deg = 44;
      m.zone_width = 30 + 10 * seed;
      m.front_breached = seed == 2;
      m.footwall_level = 40 - 20 * k.x;
      k.ensemble.runs.push_back(m);
    }
  for (const char* name : {"c.png", "c.svg"}) {
    plot_calibration(c, "folder", dir.path / name);
    REQUIRE(fs::exists(dir.path / name));
    CHECK(fs::file_size(dir.path / name) > 1000);
  }
  CHECK(slurp(dir.path / "c.png").substr(1, 3) == "PNG");
  for (CalibrationCase& k : c.cases) k.ensemble.runs.clear();
  CHECK_THROWS_WITH(plot_calibration(c, "folder", dir.path / "none.png"),
                    Catch::Contains("input = folder: no finished case"));
}
