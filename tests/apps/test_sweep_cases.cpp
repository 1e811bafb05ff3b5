// `tridem sweep`'s cases: canonical values, the expansion of axes and study files (product,
// names, dedup, --set, errors naming file, line and column), packings and the paper's frames at
// another run length, seeds grouped as packings.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "io/run_file.hpp"
#include "simulate_test_util.hpp"
#include "study/cases.hpp"
#include "study/folder.hpp"
#include "study/measure.hpp"
#include "study/runner.hpp"
#include "study/tables.hpp"
#include "sweep_test_util.hpp"

namespace fs = std::filesystem;
using namespace tridem::app::study;
using namespace sweep_test;
using tridem_test::run_tridem;
using tridem_test::slurp;
using tridem_test::TempDir;

TEST_CASE("canonical values and assignments", "[sweep]") {
  CHECK(canonical_value("0.10", "f") == "0.1");
  CHECK(canonical_value("45", "f") == "45");
  CHECK(canonical_value("1e6", "f") == "1000000");
  CHECK(canonical_value("2.5e-5", "f") == "2.5e-05");
  CHECK(canonical_value("radii", "f") == "\"radii\"");
  CHECK(canonical_value("true", "f") == "true");
  CHECK(canonical_value("[1000,2000]", "f") == "[1000,2000]");
  CHECK_THROWS_AS(canonical_value(" ", "f"), std::invalid_argument);
  const auto [key, value] = parse_assignment("steps=4000", "--set");
  CHECK(key == "steps");
  CHECK(value == "4000");
  CHECK_THROWS_WITH(parse_assignment("steps", "--set"), Catch::Contains("--set = steps"));
  CHECK(split_values("0.01, 0.025,[1,2],\"a,b\"") ==
        std::vector<std::string>{"0.01", "0.025", "[1,2]", "\"a,b\""});
}

TEST_CASE("expansion: product, names, fixed settings, dedup", "[sweep]") {
  StudySpec spec;
  spec.products.push_back(
      Product{"", {Axis{"breaking-strain", {"0.01", "0.05"}}, Axis{"dip", {"30", "45", "60"}}}});
  spec.fixed["particles"] = "300";
  const std::vector<Case> cases = expand(spec);
  REQUIRE(cases.size() == 6);
  CHECK(cases.front().name == "breaking_strain=0.01,dip=30");
  CHECK(cases.back().name == "breaking_strain=0.05,dip=60");
  for (const Case& c : cases) CHECK(c.settings.at("particles") == "300");
  CHECK(case_config_toml(cases[1]).find("dip = 45\n") != std::string::npos);

  // Two products sharing a case: the shared one is kept once, where it first appears.
  StudySpec two;
  two.products.push_back(
      Product{"dips", {Axis{"dip", {"30", "45"}}, Axis{"breaking-strain", {"0.05"}}}});
  two.products.push_back(
      Product{"strengths", {Axis{"dip", {"45"}}, Axis{"breaking-strain", {"0.01", "0.05"}}}});
  const std::vector<Case> merged = expand(two);
  REQUIRE(merged.size() == 3);
  CHECK(merged[0].name == "breaking_strain=0.05,dip=30");
  CHECK(merged[1].name == "breaking_strain=0.05,dip=45");
  CHECK(merged[2].name == "breaking_strain=0.01,dip=45");

  StudySpec bad = spec;
  bad.fixed["dip"] = "45";
  CHECK_THROWS_WITH(expand(bad), Catch::Contains("swept and fixed"));
  StudySpec empty_axis;
  empty_axis.products.push_back(Product{"", {Axis{"dip", {}}}});
  CHECK_THROWS_AS(expand(empty_axis), std::invalid_argument);
  CHECK_THROWS_AS(expand(StudySpec{}), std::invalid_argument);
}

TEST_CASE("the shipped paper study has the paper's seven models", "[sweep]") {
  const StudySpec spec = read_study_file(fs::path(TRIDEM_SOURCE_DIR) / "data/studies/paper.toml");
  const std::vector<Case> cases = expand(spec);
  std::vector<std::string> names;
  for (const Case& c : cases) names.push_back(c.name);
  CHECK(names ==
        std::vector<std::string>{"breaking_strain=0.05,dip=30", "breaking_strain=0.05,dip=45",
                                 "breaking_strain=0.05,dip=60", "breaking_strain=0.05,dip=80",
                                 "breaking_strain=0.01,dip=45", "breaking_strain=0.025,dip=45",
                                 "breaking_strain=0.1,dip=45"});
  TempDir dir("sweep-list");
  const auto r = run_tridem(dir.path, "sweep --paper --list -o out");
  REQUIRE(r.status == 0);
  CHECK(lines(r.out).size() == 7);
  CHECK_FALSE(fs::exists(dir.path / "out"));  // --list writes nothing
}

TEST_CASE("study files: sections are products, top-level keys fixed, errors name the key",
          "[sweep]") {
  TempDir dir("sweep-study");
  {
    std::ofstream f(dir.path / "s.toml");
    f << "particles = 300\nequilibrium = \"radii\"\n[a]\ndip = [30, 60]\n[b]\nbreaking-strain = "
         "[0.01]\ndip = 30\n";
  }
  const StudySpec spec = read_study_file(dir.path / "s.toml");
  CHECK(spec.fixed.at("particles") == "300");
  CHECK(spec.fixed.at("equilibrium") == "\"radii\"");
  const std::vector<Case> cases = expand(spec);
  REQUIRE(cases.size() == 3);
  CHECK(cases[2].name == "breaking_strain=0.01,dip=30");
  CHECK_THROWS_AS(read_study_file(dir.path / "none.toml"), std::invalid_argument);
}

TEST_CASE("study file errors name file, line and column, exit 2 and write nothing", "[sweep]") {
  TempDir dir("sweep-study-errors");
  struct Case {
    std::string kind, text, where;
  };
  const std::vector<Case> cases = {
      {"syntax error", "[a]\ndip = [30, 45\n", "s.toml:2:"},
      {"duplicate key", "[a]\ndip = [30]\ndip = 45\n", "s.toml:3:"},
      {"duplicate section", "[a]\ndip = [30]\n[a]\nseed = 2\n", "s.toml:3:"},
      {"nested section", "[a]\ndip = [30]\n[a.b]\nseed = 2\n", "s.toml:3:"},
      {"empty axis", "[a]\ndip = []\n", "s.toml:2:7"},
      {"wrong type", "[a]\ndip = [30, \"x\"]\n", "s.toml:2:12: dip = \"x\": must be a number"},
      {"wrong type (fixed)", "steps = 1.5\n[a]\ndip = [30]\n",
       "s.toml:1:9: steps = 1.5: must be an integer"},
      {"unknown key", "frequency = 3\n[a]\ndip = [30]\n",
       "s.toml:1:1: config key = frequency: unknown key"},
  };
  for (const Case& c : cases) {
    INFO(c.kind);
    std::ofstream(dir.path / "s.toml") << c.text;
    const auto r = run_tridem(dir.path, "sweep --study s.toml -o out");
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(c.where) != std::string::npos);
    CHECK_FALSE(fs::exists(dir.path / "out"));
  }
}

TEST_CASE("packings: every case runs on N seeds, packing k >= 2 in <case>/packing-<k>",
          "[sweep][packings]") {
  StudySpec spec;
  spec.products.push_back(Product{"", {Axis{"dip", {"30", "45"}}}});
  spec.fixed["particles"] = "300";
  const std::vector<Case> cases = expand(spec);
  const std::vector<Case> runs = packing_runs(cases, 3);
  REQUIRE(runs.size() == 6);
  CHECK(runs[0].name == "dip=30");
  CHECK(runs[0].settings == cases[0].settings);  // packing 1 is the case itself
  CHECK(runs[1].name == "dip=30/packing-2");
  CHECK(runs[1].settings.at("seed") == "2");  // simulate's default seed 1, + k - 1
  CHECK(runs[2].settings.at("seed") == "3");
  CHECK(runs[5].name == "dip=45/packing-3");
  CHECK(packing_run_name("a", 1) == "a");
  // A case with its own seed starts its packings there.
  StudySpec seeded = spec;
  seeded.fixed["seed"] = "11";
  CHECK(packing_runs(expand(seeded), 2)[1].settings.at("seed") == "12");
  CHECK_THROWS_WITH(packing_runs(cases, 0), Catch::Contains("--packings = 0"));

  // The study file's `packings`; the flag wins; bad values name the file, line and column.
  TempDir dir("sweep-packings");
  std::ofstream(dir.path / "s.toml") << "packings = 4\n[a]\ndip = [30]\n";
  CHECK(read_study_file(dir.path / "s.toml").packings == 4);
  CHECK(build_study(StudyRequest{dir.path / "s.toml", {}, {}, {}, 2}).packings == 2);
  CHECK(build_study(StudyRequest{dir.path / "s.toml", {}, {}, {}, 0}).packings == 4);
  // The paper study: 10 packings on seeds 4-13 (the calibration used 1-3, docs/sweep.md).
  const StudySpec paper = read_study_file(fs::path(TRIDEM_SOURCE_DIR) / "data/studies/paper.toml");
  CHECK(paper.packings == 10);
  const std::vector<Case> paper_runs = packing_runs(expand(paper), paper.packings);
  CHECK(paper_runs.size() == 70);
  CHECK(paper_runs[0].settings.at("seed") == "4");
  CHECK(paper_runs[9].settings.at("seed") == "13");
  for (const char* bad : {"packings = 0\n[a]\ndip = [30]\n", "packings = 1.5\n[a]\ndip = [30]\n"}) {
    std::ofstream(dir.path / "bad.toml") << bad;
    CHECK_THROWS_WITH(read_study_file(dir.path / "bad.toml"),
                      Catch::Contains("bad.toml:1:12") && Catch::Contains("integer in [1, 1000]"));
  }
  const auto flag = run_tridem(dir.path, "sweep --dip 30 --packings -1 -o out");
  CHECK(flag.status == 2);
  CHECK(flag.err.find("--packings = -1") != std::string::npos);
}

TEST_CASE("a run of another length keeps the paper's frames and windows at the same fractions",
          "[sweep][packings]") {
  StudySpec spec;
  spec.products.push_back(Product{"", {Axis{"dip", {"45"}}}});
  spec.fixed["steps"] = "60000";
  const std::vector<Case> cases = distinct_cases(expand(spec));
  REQUIRE(cases.size() == 1);
  // 1,056,000 -> 60,000: frames 330000, 660000, 858000 -> 18750, 37500, 48750; windows
  // 132000_165000 -> 7500_9375, 660000_693000 -> 37500_39375; the window starts become frames.
  CHECK(cases[0].settings.at("frames") == "[7500, 18750, 37500, 48750, 60000]");
  CHECK(cases[0].settings.at("windows") == "[\"7500_9375\", \"37500_39375\"]");
  CHECK(paper_frame_steps(60000) == std::vector<long>{18750, 37500, 48750, 60000});
  CHECK(paper_step(132000, 1056000) == 132000);
  // Set frames or windows stay as given; the paper's length is left alone.
  spec.fixed["windows"] = "[\"100_200\"]";
  const std::vector<Case> own = distinct_cases(expand(spec));
  CHECK(own[0].settings.at("windows") == "[\"100_200\"]");
  CHECK(own[0].settings.at("frames") == "[100, 18750, 37500, 48750, 60000]");
  StudySpec paper;
  paper.products.push_back(Product{"", {Axis{"dip", {"45"}}}});
  CHECK(distinct_cases(expand(paper))[0].settings.at("frames") ==
        "[132000, 330000, 660000, 858000, 1056000]");
  CHECK(distinct_cases(expand(paper))[0].settings.count("windows") == 0);
}

TEST_CASE("cases differing only in seed are packings of one case, a run repeated counted once",
          "[sweep][packings]") {
  TempDir dir("sweep-seed-groups");
  auto make = [&](const std::string& run, const std::string& settings) {
    fs::create_directories(dir.path / run);
    std::ofstream(dir.path / run / "case.toml") << "# tridem sweep case " << run << "\n"
                                                << settings;
  };
  make("dip=45,seed=1", "dip = 45\nseed = 1\n");
  make("dip=45,seed=1/packing-2", "dip = 45\nseed = 2\n");
  make("dip=45,seed=2", "dip = 45\nseed = 2\n");  // the same run as seed=1's packing 2
  make("dip=45,seed=3", "dip = 45\nseed = 3\n");
  make("dip=60,seed=1", "dip = 60\nseed = 1\n");
  make("dip=80", "dip = 80\n");
  const std::vector<CaseRuns> groups =
      group_seeds(dir.path, {{"dip=45,seed=1", {"dip=45,seed=1", "dip=45,seed=1/packing-2"}},
                             {"dip=45,seed=2", {"dip=45,seed=2"}},
                             {"dip=60,seed=1", {"dip=60,seed=1"}},
                             {"dip=45,seed=3", {"dip=45,seed=3"}},
                             {"dip=80", {"dip=80"}}});
  REQUIRE(groups.size() == 3);
  CHECK(groups[0].name == "dip=45");
  CHECK(groups[0].runs ==
        std::vector<std::string>{"dip=45,seed=1", "dip=45,seed=1/packing-2", "dip=45,seed=3"});
  CHECK(groups[1].name == "dip=60,seed=1");  // alone: keeps its name
  CHECK(groups[1].runs == std::vector<std::string>{"dip=60,seed=1"});
  CHECK(groups[2].name == "dip=80");
}
