// `tridem sweep`: case expansion (product, dedup, --set, study files), the measures behind the
// tables against analytic cases, and end to end on tiny runs: tables, resumability (a finished
// case is not run again; a checkpoint left by a stopped run is resumed), bad input, and a 2-rank
// MPI sweep whose tables equal the local sweep's.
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

namespace fs = std::filesystem;
using namespace tridem::app::study;
using tridem_test::run_tridem;
using tridem_test::slurp;
using tridem_test::TempDir;

namespace {

const fs::path& cache_dir() {
  static const TempDir dir("sweep-assembly-cache");
  return dir.path;
}

// Tiny cases that break bonds within a few thousand steps: ~0.2 s of DEM each.
std::string tiny_settings() {
  return "--set particles=300 --set cover-thickness=10 --set steps=4000 --set slip-per-step=1e-3 "
         "--set 'frames=[1000,2000,4000]' --set 'windows=[\"1000_2000\"]' --set tip-every=250 "
         "--set 'assembly-cache=\"" +
         cache_dir().string() + "\"'";
}

std::string tiny_sweep(const fs::path& out) {
  // Fits cut down to what a test needs (the fit library's own tests check its accuracy).
  return "sweep --breaking-strain 0.02,0.1 --dip 45 " + tiny_settings() +
         " --fit-arg=--evaluations=200 --fit-arg=--starts=1 --fit-arg=--map=0 --jobs 2 --quiet -o "
         "'" +
         out.string() + "'";
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (char c : line) {
    if (c == '"')
      quoted = !quoted;
    else if (c == ',' && !quoted)
      out.push_back(cur), cur.clear();
    else
      cur += c;
  }
  out.push_back(cur);
  return out;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t k = 0; k < header.size(); ++k)
    if (header[k] == name) return k;
  FAIL("no column " << name);
  return 0;
}

long count_occurrences(const std::string& text, const std::string& what) {
  long n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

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
  CHECK(read_study_file(fs::path(TRIDEM_SOURCE_DIR) / "data/studies/paper.toml").packings == 5);
  for (const char* bad : {"packings = 0\n[a]\ndip = [30]\n", "packings = 1.5\n[a]\ndip = [30]\n"}) {
    std::ofstream(dir.path / "bad.toml") << bad;
    CHECK_THROWS_WITH(read_study_file(dir.path / "bad.toml"),
                      Catch::Contains("bad.toml:1:12") && Catch::Contains("integer >= 1"));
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

TEST_CASE(
    "sweep over packings: runs per packing, ensemble tables, packings.csv, rebuilt from the folder",
    "[sweep][packings]") {
  TempDir dir("sweep-packings-e2e");
  const fs::path out = dir.path / "study";
  const auto r =
      run_tridem(dir.path, "sweep --breaking-strain 0.1 --dip 45 " + tiny_settings() +
                               " --packings 2 --no-fit --jobs 2 --quiet -o '" + out.string() + "'");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string name = "breaking_strain=0.1,dip=45";
  CHECK(run_file_complete(out / name / "run.h5"));
  CHECK(run_file_complete(out / name / "packing-2" / "run.h5"));
  CHECK(slurp(out / name / "packing-2" / "case.toml").find("seed = 2\n") != std::string::npos);
  CHECK(slurp(out / name / "case.toml").find("seed") == std::string::npos);
  for (const char* f : {"packings.csv", "frames.csv", "table.csv", "statements.md"})
    CHECK(fs::exists(out / f));
  CHECK(lines(slurp(out / "cases.csv")) ==
        std::vector<std::string>{"case,status,packings,packings_finished",
                                 "\"" + name + "\",fits missing,2,0"});

  // packings.csv: one row per run under table.csv's names; table.csv: their mean, sd and n.
  const std::vector<std::string> runs = lines(slurp(out / "packings.csv"));
  REQUIRE(runs.size() == 3);
  const std::vector<std::string> run_header = split_csv_line(runs[0]);
  std::vector<double> broken;
  for (int k = 1; k <= 2; ++k) {
    const std::vector<std::string> row = split_csv_line(runs[k]);
    CHECK(row[column(run_header, "packing")] == std::to_string(k));
    CHECK(row[column(run_header, "seed")] == std::to_string(k));
    const tridem::app::RunData run =
        tridem::app::read_run_file(out / (k == 1 ? name : name + "/packing-2") / "run.h5");
    long b = 0;
    for (auto s : run.break_step) b += s >= 0;
    CHECK(std::stol(row[column(run_header, "broken_bonds")]) == b);
    broken.push_back(static_cast<double>(b));
  }
  const std::vector<std::string> table = lines(slurp(out / "table.csv"));
  REQUIRE(table.size() == 2);
  const std::vector<std::string> header = split_csv_line(table[0]), row = split_csv_line(table[1]);
  REQUIRE(row.size() == header.size());
  CHECK(row[column(header, "packings")] == "2");
  CHECK(std::stod(row[column(header, "broken_bonds")]) == Approx(0.5 * (broken[0] + broken[1])));
  CHECK(row[column(header, "broken_bonds_n")] == "2");
  CHECK(std::stod(row[column(header, "broken_bonds_sd")]) ==
        Approx(std::abs(broken[0] - broken[1]) / std::sqrt(2.0)).epsilon(1e-5));
  CHECK(row[column(header, "fit_ps_n")] == "0");
  CHECK(slurp(out / "table.md").find(" (2)") != std::string::npos);
  const std::string statements = slurp(out / "statements.md");
  CHECK(statements.find("| S35 |") != std::string::npos);
  CHECK(statements.find("Packings per case: 2.") != std::string::npos);

  // --tables-only on the folder alone finds the packings and writes the same tables.
  const std::string before = slurp(out / "table.csv"),
                    packings_before = slurp(out / "packings.csv");
  fs::remove(out / "table.csv");
  fs::remove(out / "cases.csv");
  REQUIRE(run_tridem(dir.path, "sweep --tables-only --quiet -o '" + out.string() + "'").status ==
          0);
  CHECK(slurp(out / "table.csv") == before);
  CHECK(slurp(out / "packings.csv") == packings_before);

  // A seed axis is an ensemble too: one row of two packings, and cases.csv keeps the case
  // directories, so a second --tables-only finds them again.
  const fs::path seeds = dir.path / "seeds";
  const auto s =
      run_tridem(dir.path, "sweep --seed 1,2 --breaking-strain 0.1 --dip 45 " + tiny_settings() +
                               " --no-fit --jobs 2 --quiet -o '" + seeds.string() + "'");
  INFO(s.err);
  REQUIRE(s.status == 0);
  CHECK(lines(slurp(seeds / "cases.csv")) ==
        std::vector<std::string>{"case,status,packings,packings_finished",
                                 "\"breaking_strain=0.1,dip=45,seed=1\",fits missing,1,0",
                                 "\"breaking_strain=0.1,dip=45,seed=2\",fits missing,1,0"});
  const std::vector<std::string> grouped = lines(slurp(seeds / "table.csv"));
  REQUIRE(grouped.size() == 2);
  CHECK(split_csv_line(grouped[1])[0] == name);
  CHECK(split_csv_line(grouped[1])[column(split_csv_line(grouped[0]), "packings")] == "2");
  for (int k = 0; k < 2; ++k) {
    REQUIRE(
        run_tridem(dir.path, "sweep --tables-only --quiet -o '" + seeds.string() + "'").status ==
        0);
    CHECK(lines(slurp(seeds / "table.csv")) == grouped);
  }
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

TEST_CASE("measured p/s is the slope of tip propagation against slip", "[sweep]") {
  // Analytic track: the tip leaves the basement tip along the fault at 2.5 x the slip.
  tridem::app::RunData run;
  run.fault_dip_deg = 45;
  run.tip_x = 50;
  run.tip_y = 0;
  run.width = 100;
  const double d = 45.0 * M_PI / 180.0;
  for (int k = 0; k <= 20; ++k) {
    const double s = 0.5 * k;
    run.tip.step.push_back(k * 1000);
    run.tip.slip.push_back(s);
    run.tip.x.push_back(50 + 2.5 * s * std::cos(d));
    run.tip.y.push_back(2.5 * s * std::sin(d));
  }
  // Flat cover 40 units thick: the track stays below it (max tip height 17.7).
  tridem::app::SurfaceSample top;
  for (int k = 0; k < 100; ++k) top.x.push_back(k + 0.5), top.y.push_back(40.0);
  run.surface[20000] = top;
  run.initial_position.resize(2, 100);
  run.radius.resize(100);
  for (int k = 0; k < 100; ++k) {
    run.initial_position.col(k) << k + 0.5, 39.5;
    run.radius[k] = 0.5;
  }
  const CaseMeasures m = measure_run(run, MeasureOptions{});
  CHECK(m.ps_samples == 20);  // slip 0 excluded
  CHECK(m.measured_ps == Approx(2.5).epsilon(1e-12));
  CHECK(m.tip_height_fraction ==
        Approx((2.5 * 10 - 10) * std::sin(d) / (40 - 10 * std::sin(d))).epsilon(1e-9));
  CHECK_FALSE(m.tip_breached);
}

TEST_CASE("deformed-zone width of a ramp surface", "[sweep]") {
  // Hanging-wall level 10 on the left, footwall level 0 on the right, a linear ramp from x = 40
  // to 60 (slope 0.5). With threshold 1 the zone is where the surface is more than 1 from both
  // levels: 42 < x < 58, 16 units, within a bin (1 unit) of sampling.
  tridem::app::RunData run;
  run.width = 100;
  run.fault_dip_deg = 45;
  tridem::app::SurfaceSample s;
  for (int k = 0; k < 100; ++k) {
    const double x = k + 0.5;
    s.x.push_back(x);
    s.y.push_back(x < 40 ? 10.0 : x > 60 ? 0.0 : 10.0 - 0.5 * (x - 40));
  }
  run.surface[1] = s;
  run.initial_position.resize(2, 0);
  const CaseMeasures m = measure_run(run, MeasureOptions{});
  CHECK(m.hanging_wall_level == Approx(10));
  CHECK(m.footwall_level == Approx(0));
  CHECK(m.zone_width == Approx(16).margin(1.0));            // 10 % of the relief 10: threshold 1
  CHECK(m.zone_width_threshold == Approx(16).margin(1.0));  // the absolute 1-unit threshold
  MeasureOptions wide;
  wide.zone_threshold = 0.25;  // 40.5 < x < 59.5
  CHECK(measure_run(run, wide).zone_width_threshold == Approx(19).margin(1.0));
  CHECK(measure_run(run, wide).zone_width == Approx(16).margin(1.0));  // relative: unchanged
  MeasureOptions relative;
  relative.zone_relief_fraction = 0.025;  // 0.25 of the relief 10
  CHECK(measure_run(run, relative).zone_width == Approx(19).margin(1.0));
  // The limb is the ramp: slope 0.5 between the hinges.
  CHECK(m.forelimb_dip_deg == Approx(std::atan(0.5) * 180 / M_PI).margin(0.01));
}

TEST_CASE("velocity transition boundary measured on a synthetic DEM field", "[sweep]") {
  // Rigid hanging wall left of a boundary rising to the left from the corner at 25 deg (an
  // antithetic dip of 25 deg), half speed in the zone, footwall at rest right of a 70 deg line.
  tridem::app::RunData run;
  run.fault_dip_deg = 45;
  run.tip_x = 100;
  run.tip_y = 0;
  run.width = 200;
  run.slip_per_step = 1e-4;
  const long a = 1000, b = 2000;
  const double slip_a = 0.1, increment = (b - a) * run.slip_per_step;
  const double d = 45.0 * M_PI / 180.0;
  const Eigen::Vector2d up(std::cos(d), std::sin(d));
  const Eigen::Vector2d corner = Eigen::Vector2d(run.tip_x, run.tip_y) + slip_a * up;
  std::vector<Eigen::Vector2d> points;
  for (double y = 0.25; y < 40; y += 0.5)
    for (double x = 0.25; x < 200; x += 0.5) points.emplace_back(x, y);
  const auto n = static_cast<Eigen::Index>(points.size());
  tridem::app::RunFrame frame;
  frame.step = a;
  frame.slip = slip_a;
  frame.position.resize(2, n);
  Eigen::Matrix2Xd disp(2, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector2d p = points[static_cast<std::size_t>(i)];
    frame.position.col(i) = p;
    const double h = p.y() - corner.y();
    const double hw_edge = corner.x() - h / std::tan(25.0 * M_PI / 180.0);
    const double fw_edge = corner.x() + h / std::tan(70.0 * M_PI / 180.0);
    const double f = h <= 0            ? (p.x() < corner.x() ? 1.0 : 0.0)
                     : p.x() < hw_edge ? 1.0
                     : p.x() < fw_edge ? 0.5
                                       : 0.0;
    disp.col(i) = f * increment * up;
  }
  run.kind.assign(static_cast<std::size_t>(n), 0);
  run.particles = n;
  run.steps = b;
  run.complete = true;
  run.mass = Eigen::VectorXd::Ones(n);
  run.bed.assign(static_cast<std::size_t>(n), 0);
  frame.velocity = Eigen::Matrix2Xd::Zero(2, n);
  run.frames[a] = frame;
  run.displacement[{a, b}] = disp;
  run.initial_position = frame.position;
  run.radius = Eigen::VectorXd::Constant(n, 0.25);
  tridem::app::SurfaceSample top;
  for (int k = 0; k < 200; ++k) top.x.push_back(k + 0.5), top.y.push_back(40.0);
  run.surface[b] = top;
  const TempDir dir("sweep-transition");
  tridem::app::write_run_file(dir.path / "run.h5", run);
  const CaseMeasures m = measure_case(dir.path, "synthetic", MeasureOptions{});
  REQUIRE(m.velocity.size() == 1);
  const VelocityWindowFit& v = m.velocity.front();
  CHECK(v.window == "1000_2000");
  CHECK(v.dem_boundary_rows > 10);
  CHECK(v.dem_hw_boundary_antithetic);
  CHECK(v.dem_hw_boundary_dip_deg == Approx(25).margin(1.5));
  CHECK_FALSE(v.fit.present);
  CHECK(std::isnan(v.hw_boundary_dip_deg));  // no fit: n/a, never a guess
}

TEST_CASE("sweep end to end: tables, resume, checkpoints", "[sweep]") {
  TempDir dir("sweep-e2e");
  const fs::path out = dir.path / "study";
  const auto first = run_tridem(dir.path, tiny_sweep(out));
  INFO(first.err);
  const bool fit_built = fit_available(TRIDEM_EXE);
  // Without a fit command the fits are not required, and the sweep succeeds on the DEM alone.
  REQUIRE(first.status == 0);
  const std::string a = "breaking_strain=0.02,dip=45", b = "breaking_strain=0.1,dip=45";
  for (const std::string& name : {a, b}) {
    CHECK(run_file_complete(out / name / "run.h5"));
    CHECK(fs::exists(out / name / "case.toml"));
    CHECK(fs::exists(out / name / "fit.json") == fit_built);
  }
  for (const char* f : {"cases.csv", "table.csv", "table.md", "velocity.csv", "statements.md"})
    CHECK(fs::exists(out / f));

  // table.csv: one row per case, and its DEM columns agree with the run file itself.
  const std::vector<std::string> rows = lines(slurp(out / "table.csv"));
  REQUIRE(rows.size() == 3);
  const std::vector<std::string> header = split_csv_line(rows[0]);
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const std::vector<std::string> row = split_csv_line(rows[r]);
    REQUIRE(row.size() == header.size());
    const tridem::app::RunData run = tridem::app::read_run_file(out / row[0] / "run.h5");
    long broken = 0;
    for (auto s : run.break_step) broken += s >= 0;
    CHECK(std::stol(row[column(header, "broken_bonds")]) == broken);
    CHECK(broken > 0);
    CHECK(std::stod(row[column(header, "dip_deg")]) == 45);
    CHECK(std::stod(row[column(header, "slip")]) == Approx(4.0));
    CHECK(std::stod(row[column(header, "forelimb_max_dip_deg")]) ==
          Approx(run.surface.rbegin()->second.forelimb_dip_deg).epsilon(1e-5));
    // The limb's mean dip (n/a when the relief is below the zone threshold) is an angle.
    if (const std::string dip = row[column(header, "forelimb_dip_deg")]; dip != "n/a") {
      CHECK(std::stod(dip) >= 0);
      CHECK(std::stod(dip) <= 90);
    }
    // p/s from the tracked tip: the tip starts at the moving hanging-wall corner, so >= 1 - noise.
    const std::string ps = row[column(header, "measured_ps")];
    if (ps != "n/a") CHECK(std::stod(ps) > 0.9);
    CHECK(row[column(header, "vel_window")] == "1000_2000");
    if (!fit_built) CHECK(row[column(header, "fit_ps")] == "n/a");
  }
  CHECK(slurp(out / "table.md").find("| " + a + " |") != std::string::npos);

  // A second sweep runs nothing: same run files (mtime), no new simulate in the logs.
  const auto mtime = fs::last_write_time(out / a / "run.h5");
  const std::string log_before = slurp(out / a / "log.txt");
  const std::string table_before = slurp(out / "table.csv");
  const auto again = run_tridem(dir.path, tiny_sweep(out));
  REQUIRE(again.status == 0);
  CHECK(fs::last_write_time(out / a / "run.h5") == mtime);
  CHECK(slurp(out / a / "log.txt") == log_before);
  CHECK(slurp(out / "table.csv") == table_before);

  // Remove one case's run file: only that case runs again, and its row comes back the same.
  fs::remove(out / b / "run.h5");
  for (const auto& e : fs::directory_iterator(out / b))
    if (e.path().filename().string().rfind("fit", 0) == 0) fs::remove(e.path());
  const auto partial = run_tridem(dir.path, tiny_sweep(out));
  REQUIRE(partial.status == 0);
  CHECK(fs::last_write_time(out / a / "run.h5") == mtime);
  CHECK(count_occurrences(slurp(out / b / "log.txt"), " simulate ") == 2);
  CHECK(slurp(out / "table.csv") == table_before);

  // A run stopped at a checkpoint (as a killed sweep leaves it) is resumed, not restarted, and
  // ends with the same numbers as the uninterrupted run.
  fs::remove(out / b / "run.h5");
  for (const auto& e : fs::directory_iterator(out / b))
    if (e.path().filename().string().rfind("fit", 0) == 0) fs::remove(e.path());
  const auto stopped =
      run_tridem(dir.path, "simulate --config '" + (out / b / "case.toml").string() + "' -o '" +
                               (out / b / "run.h5").string() +
                               "' --quiet --checkpoint-every 1000 --stop-after 2000");
  REQUIRE(stopped.status == 0);
  REQUIRE(fs::exists(out / b / "run.h5.ckpt"));
  REQUIRE_FALSE(fs::exists(out / b / "run.h5"));
  const auto resumed = run_tridem(dir.path, tiny_sweep(out) + " --checkpoint-every 1000");
  REQUIRE(resumed.status == 0);
  CHECK(slurp(out / b / "log.txt").find("resuming:") != std::string::npos);
  CHECK(run_file_complete(out / b / "run.h5"));
  CHECK(slurp(out / "table.csv") == table_before);

  // Study figures from the folder and its run files, in every format; bad requests exit 2.
  for (const char* ext : {".png", ".svg", ".pdf"}) {
    const std::string e = ext;
    CHECK(run_tridem(dir.path, "plot '" + out.string() + "' -o ps" + e).status == 0);
    CHECK(run_tridem(dir.path,
                     "plot '" + (out / a / "run.h5").string() + "' --figure frames -o frames" + e)
              .status == 0);
    CHECK(run_tridem(dir.path,
                     "plot '" + (out / a / "run.h5").string() + "' --figure vectors -o vec" + e)
              .status == 0);
    CHECK(fs::file_size(dir.path / ("ps" + e)) > 1000);
    CHECK(fs::file_size(dir.path / ("frames" + e)) > 1000);
    CHECK(fs::file_size(dir.path / ("vec" + e)) > 1000);
  }
  const auto window = run_tridem(dir.path, "plot '" + (out / a / "run.h5").string() +
                                               "' --figure vectors --window 1_2 -o v.png");
  CHECK(window.status == 2);
  CHECK(window.err.find("--window = 1_2") != std::string::npos);
  CHECK_FALSE(fs::exists(dir.path / "v.png"));
  CHECK(run_tridem(dir.path, "plot '" + out.string() + "' -o ps.gif").status == 2);

  // --tables-only on the folder alone rebuilds the same tables.
  fs::remove(out / "table.csv");
  const auto tables = run_tridem(dir.path, "sweep --tables-only --quiet -o '" + out.string() + "'");
  REQUIRE(tables.status == 0);
  CHECK(slurp(out / "table.csv") == table_before);
}

TEST_CASE("sweep bad input: exit 2, a message naming the field, nothing written", "[sweep]") {
  TempDir dir("sweep-bad");
  const auto dip = run_tridem(dir.path, "sweep --dip 30,95 --set particles=300 -o out");
  CHECK(dip.status == 2);
  CHECK(dip.err.find("--dip = 95") != std::string::npos);
  CHECK_FALSE(fs::exists(dir.path / "out"));
  const auto key = run_tridem(dir.path, "sweep --dip 30 --set no-such-key=1 -o out");
  CHECK(key.status == 2);
  CHECK(key.err.find("no-such-key") != std::string::npos);
  const auto set = run_tridem(dir.path, "sweep --dip 30 --set particles -o out");
  CHECK(set.status == 2);
  CHECK(set.err.find("--set = particles") != std::string::npos);
  const auto none = run_tridem(dir.path, "sweep -o out");
  CHECK(none.status == 2);
  const auto noout = run_tridem(dir.path, "sweep --dip 30");
  CHECK(noout.status == 2);
  CHECK(noout.err.find("-o") != std::string::npos);
  CHECK_FALSE(fs::exists(dir.path / "out"));

  // A folder made with other settings is refused before anything runs.
  const auto list =
      run_tridem(dir.path, "sweep --dip 30 " + tiny_settings() + " --no-fit --quiet -o out");
  REQUIRE(list.status == 0);
  const auto other = run_tridem(
      dir.path, "sweep --dip 30 " + tiny_settings() + " --set seed=7 --no-fit --quiet -o out");
  CHECK(other.status == 2);
  CHECK(other.err.find("other settings") != std::string::npos);
}

TEST_CASE("sweep over 2 MPI ranks gives the local sweep's tables", "[sweep][mpi]") {
#ifndef TRIDEM_HAVE_MPI
  WARN("MPI not built (no MPI C++ found at configure time): the 2-rank sweep test is skipped");
  return;
#else
  TempDir dir("sweep-mpi");
  const fs::path local = dir.path / "local", ranks = dir.path / "ranks";
  const auto l = run_tridem(dir.path, tiny_sweep(local));
  REQUIRE(l.status == 0);
  const std::string cmd = std::string("cd '") + dir.path.string() +
                          "' && '" TRIDEM_MPIEXEC
                          "' --allow-run-as-root --oversubscribe -n 2 '" TRIDEM_EXE "' " +
                          tiny_sweep(ranks) + " > mpi.out 2> mpi.err < /dev/null";
  const int raw = std::system(cmd.c_str());
  INFO(slurp(dir.path / "mpi.err"));
  REQUIRE(WIFEXITED(raw));
  REQUIRE(WEXITSTATUS(raw) == 0);
  // Each rank took whole cases: every case has exactly one simulate line in its log.
  for (const std::string& name : folder_cases(ranks))
    CHECK(count_occurrences(slurp(ranks / name / "log.txt"), " simulate ") == 1);
  for (const char* f : {"cases.csv", "table.csv", "table.md", "velocity.csv", "statements.md"}) {
    INFO(f);
    CHECK(slurp(ranks / f) == slurp(local / f));
  }
#endif
}
