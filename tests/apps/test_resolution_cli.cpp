// --resolution k through the CLI and the study files (docs/dem.md "Resolution", docs/sweep.md):
// the resolved config lists the model as given, a refined run has k^2 discs and k times the
// steps, bad values exit 2 naming the flag, and a study section may set its own packings.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "simulate_test_util.hpp"
#include "study/cases.hpp"

namespace fs = std::filesystem;
using namespace tridem::app::study;
using tridem_test::run_tridem;
using tridem_test::TempDir;

TEST_CASE("refinement (--resolution) the resolved config is the model as given plus k",
          "[resolution]") {
  TempDir dir("resolution-config");
  const auto standard = run_tridem(dir.path, "simulate --print-config");
  const auto refined = run_tridem(dir.path, "simulate --print-config --resolution 2");
  REQUIRE(standard.status == 0);
  REQUIRE(refined.status == 0);
  CHECK(standard.out.find("resolution") == std::string::npos);  // k = 1: not listed
  CHECK(refined.out.find("resolution = 2\n") != std::string::npos);
  // every other key at its k = 1 value: it reads back to the same run
  for (const char* line : {"particles = 5925\n", "dt = 0.05\n", "steps = 1056000\n",
                           "slip-per-step = 2.5e-05\n", "viscosity = 3\n"})
    CHECK(refined.out.find(line) != std::string::npos);
  // read back (without its empty output key: --print-config names none)
  std::string text = refined.out.substr(refined.out.find('\n') + 1);
  text.erase(text.find("output = "));
  std::ofstream(dir.path / "r.toml") << text;
  const auto again = run_tridem(dir.path, "simulate --print-config --config r.toml");
  CHECK(again.out == refined.out);
}

TEST_CASE("refinement (--resolution) a refined run has k^2 discs, k x the steps and the same slip",
          "[resolution]") {
  TempDir dir("resolution-run");
  const auto r = run_tridem(dir.path,
                            "simulate --particles 300 --cover-thickness 10 --steps 4000 "
                            "--resolution 2 --assembly-cache none -o r.h5");
  REQUIRE(r.status == 0);
  // "wrote r.h5: 1200 discs, 8000 steps, reverse fault, slip 0.1, ..."
  CHECK(r.out.find("1200 discs, 8000 steps") != std::string::npos);
  CHECK(r.out.find("slip 0.1,") != std::string::npos);
}

TEST_CASE("refinement (--resolution) bad values exit 2 naming the flag and the rule",
          "[resolution]") {
  TempDir dir("resolution-bad");
  for (const auto& [args, text] : std::vector<std::pair<std::string, std::string>>{
           {"--resolution 0.5", "--resolution = 0.5: must lie in [1, 8]"},
           {"--resolution 9", "--resolution = 9: must lie in [1, 8]"},
           {"--resolution 2 --unit-mass", "--resolution = 2: a refined model holds the areal"}}) {
    const auto r = run_tridem(dir.path, "simulate --print-config " + args + " -o r.h5");
    CHECK(r.status == 2);
    CHECK(r.err.find(text) != std::string::npos);
  }
}

TEST_CASE("a study section sets its own packings, --packings every case", "[sweep]") {
  TempDir dir("section-packings");
  std::ofstream(dir.path / "s.toml")
      << "packings = 5\n[a]\nresolution = [1, 1.41]\n[b]\npackings = 3\nresolution = 2\n";
  const StudySpec spec = read_study_file(dir.path / "s.toml");
  const std::vector<Case> cases = expand(spec);
  REQUIRE(cases.size() == 3);
  CHECK(packing_runs(cases, spec.packings).size() == 5 + 5 + 3);
  CHECK(packing_runs(expand(build_study(StudyRequest{dir.path / "s.toml", {}, {}, {}, 2})), 2)
            .size() == 6);
  std::ofstream(dir.path / "bad.toml") << "[a]\npackings = 0\ndip = 30\n";
  CHECK_THROWS_WITH(read_study_file(dir.path / "bad.toml"),
                    Catch::Contains("bad.toml:2:12") && Catch::Contains("integer in [1, 1000]"));
  // The shipped ladder: 4 strengths x k = 1, 1.41 (5 packings) and k = 2 (3 packings); a refined
  // case's frames are those of the model as given (k = 1 steps).
  const StudySpec ladder =
      read_study_file(fs::path(TRIDEM_SOURCE_DIR) / "data/studies/resolution.toml");
  const std::vector<Case> ladder_cases = distinct_cases(expand(ladder));
  CHECK(ladder_cases.size() == 12);
  CHECK(packing_runs(ladder_cases, ladder.packings).size() == 52);
  for (const Case& c : ladder_cases)
    CHECK(c.settings.at("frames") == "[132000, 330000, 660000, 858000, 1056000]");
}
