// Layered covers through the interfaces (issue 13, part 2): [[layer]] tables and
// --interface-breaking-strain in simulate configs, the run file's /layers, /particles/layer,
// /bonds/breaking_strain and /bonds/K, the resolved config, a plot, and the sweep's `config` key
// (data/studies/layered.toml).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "config/simulate_config.hpp"
#include "io/hdf5.hpp"
#include "io/run_file.hpp"
#include "simulate_test_util.hpp"
#include "study/cases.hpp"
#include "study/ensemble.hpp"
#include "study/measure.hpp"
#include "study/statements.hpp"
#include "study/tables.hpp"

namespace fs = std::filesystem;
using namespace tridem_test;
using tridem::app::RunData;

namespace {

std::string quiet_run() {
  return small_run() + " -q";
}

// Two layers over the small model's 10-unit cover: strong at the base, weak and stiffer on top.
constexpr const char* kTwoLayers =
    "interface-breaking-strain = 0.004\n"
    "[[layer]]\nthickness = 5\nbreaking_strain = 0.05\n"
    "[[layer]]\nthickness = 5\nbreaking_strain = 0.01\nK = 30\n";

}  // namespace

TEST_CASE("a layered run file: /layers, /particles/layer, /bonds/breaking_strain and /bonds/K",
          "[apps][layers]") {
  TempDir dir("layers-run");
  std::ofstream(dir.path / "layers.toml") << kTwoLayers;
  REQUIRE(run_tridem(dir.path, quiet_run() + " --config layers.toml -o layered.h5").status == 0);
  REQUIRE(run_tridem(dir.path, quiet_run() + " -o homogeneous.h5").status == 0);
  const RunData run = tridem::app::read_run_file(dir.path / "layered.h5");
  REQUIRE(run.layers.size() == 2);
  CHECK(run.layers[0].thickness == 5);
  CHECK(run.layers[0].breaking_strain == 0.05);
  CHECK(run.layers[0].K == 20);  // the run's K
  CHECK(run.layers[1].K == 30);
  CHECK(run.layers[0].base == 0);
  CHECK(run.layers[0].top == 5);
  CHECK(run.layers[1].base == 5);
  CHECK(run.layers[1].top > 9);  // the cover top
  CHECK(run.interface_breaking_strain == 0.004);
  REQUIRE(run.layer.size() == static_cast<std::size_t>(run.particles));
  for (std::size_t i = 0; i < run.layer.size(); ++i)
    CHECK(run.layer[i] == (run.initial_position(1, i) < 5 ? 0 : 1));
  REQUIRE(run.bond_breaking_strain.size() == run.bond_i.size());
  REQUIRE(run.bond_K.size() == run.bond_i.size());
  for (std::size_t b = 0; b < run.bond_i.size(); ++b) {
    const int li = run.layer[run.bond_i[b]], lj = run.layer[run.bond_j[b]];
    CHECK(run.bond_breaking_strain[b] == (li != lj ? 0.004 : li == 0 ? 0.05 : 0.01));
    CHECK(run.bond_K[b] == (li != lj ? 24.0 : li == 0 ? 20.0 : 30.0));
  }
  // The resolved config lists the layers and reads back to the same run.
  CHECK(run.config.find("interface-breaking-strain = 0.004\n") != std::string::npos);
  CHECK(run.config.find("[[layer]]\nthickness = 5\nbreaking_strain = 0.01\nK = 30\n") !=
        std::string::npos);
  std::ofstream(dir.path / "resolved.toml") << run.config;
  const Result again =
      run_tridem(dir.path, "simulate --config resolved.toml --print-config -o layered.h5");
  REQUIRE(again.status == 0);
  CHECK(again.out == run.config);
  // A homogeneous run's file has none of these.
  const tridem::app::h5::File plain((dir.path / "homogeneous.h5").string(),
                                    tridem::app::h5::File::Mode::read);
  CHECK_FALSE(plain.exists("layers"));
  CHECK_FALSE(plain.exists("particles/layer"));
  CHECK_FALSE(plain.exists("bonds/breaking_strain"));
  CHECK_FALSE(plain.exists("bonds/K"));
  CHECK(tridem::app::read_run_file(dir.path / "homogeneous.h5").layers.empty());
  // The figure draws the layers.
  REQUIRE(run_tridem(dir.path, "plot layered.h5 -o layered.png").status == 0);
  REQUIRE(run_tridem(dir.path, "plot layered.h5 --figure frames -o frames.png").status == 0);
  CHECK(fs::file_size(dir.path / "layered.png") > 1000);
  CHECK(fs::file_size(dir.path / "frames.png") > 1000);
}

TEST_CASE("a layered run resumes from its checkpoint to the same run file", "[apps][layers]") {
  TempDir dir("layers-resume");
  std::ofstream(dir.path / "layers.toml") << kTwoLayers;
  const std::string base = quiet_run() + " --config layers.toml --checkpoint-every 2000";
  REQUIRE(run_tridem(dir.path, base + " -o straight.h5").status == 0);
  REQUIRE(run_tridem(dir.path, base + " --stop-after 2000 -o resumed.h5").status == 0);
  REQUIRE(run_tridem(dir.path, base + " --resume -o resumed.h5").status == 0);
  const RunData a = tridem::app::read_run_file(dir.path / "straight.h5");
  const RunData b = tridem::app::read_run_file(dir.path / "resumed.h5");
  CHECK(a.frames.rbegin()->second.position == b.frames.rbegin()->second.position);
  CHECK(a.break_step == b.break_step);
  CHECK(a.bond_breaking_strain == b.bond_breaking_strain);
}

TEST_CASE("layered configs refused: exit 2 naming file, line, column, the layer and the rule",
          "[apps][layers][input]") {
  TempDir dir("layers-input");
  const std::pair<std::string, std::string> bad[] = {
      {"[[layer]]\nthickness = 10\nbreaking_strain = 0.1\n[[layer]]\nthickness = "
       "10\nbreaking_strain = -1\n",
       "c.toml:6:19: layer[1].breaking_strain = -1: must be > 0"},
      {"[[layer]]\nthickness = 0\nbreaking_strain = 0.1\n",
       "c.toml:2:13: layer[0].thickness = 0: must be > 0"},
      {"[[layer]]\nthickness = 5\nbreaking_strain = 0.1\nK = -3\n",
       "c.toml:4:5: layer[0].K = -3: must be > 0"},
      {"[[layer]]\nthickness = 5\nbreaking_strain = nan\n",
       "c.toml:3:19: layer[0].breaking_strain = nan: must be a finite number"},
      {"[[layer]]\nthickness = \"thick\"\nbreaking_strain = 0.1\n",
       "layer[0].thickness = \"thick\": must be a number"},
      {"[[layer]]\nthickness = 5\nbreaking_strain = 0.1\ncolour = 3\n",
       "c.toml:4:1: layer[0].colour = 3: unknown key (a layer takes thickness, breaking_strain and "
       "K)"},
      {"[[layer]]\nthickness = 5\n",
       "c.toml:1:1: layer[0].breaking_strain = (none): every layer needs a breaking_strain > 0"},
      {"layer = 3\n", "c.toml:1:1: layer = 3: must be [[layer]] tables"},
      {"interface-breaking-strain = 0.01\n",
       "--interface-breaking-strain = 0.01: needs [[layer]] tables"},
      {"interface-breaking-strain = -1\n[[layer]]\nthickness = 5\nbreaking_strain = 0.1\n",
       "--interface-breaking-strain = -1: must be a finite number > 0"},
      {"[[layer]]\nthickness = 50\nbreaking_strain = 0.1\n[[layer]]\nthickness = "
       "5\nbreaking_strain = 0.1\n",
       "layers[1] base = 50: must lie below the cover top"},
      {"config = \"nowhere.toml\"\n",
       "c.toml:1:10: config = \"nowhere.toml\": cannot read this base config"},
      {"config = \"c.toml\"\n", "base configs nest deeper than 16"},
      {"[[layer]]\nthickness = 5\nbreaking_strain = 0.1\nK = 2000\n", "--dt = 0.05: unstable"},
  };
  for (const auto& [text, expect] : bad) {
    std::ofstream(dir.path / "c.toml") << text;
    const Result r = run_tridem(dir.path, quiet_run() + " --config c.toml -o s.h5");
    INFO(text << "\nstderr: " << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(expect) != std::string::npos);
    CHECK(r.err.rfind("tridem: error: ", 0) == 0);
    CHECK_FALSE(fs::exists(dir.path / "s.h5"));
  }
}

TEST_CASE("tridem export lammps refuses a layered cover", "[apps][layers][input]") {
  TempDir dir("layers-export");
  std::ofstream(dir.path / "layers.toml") << kTwoLayers;
  const Result r = run_tridem(
      dir.path, "export lammps layers.toml --particles 300 --cover-thickness 10 -q -o lmp");
  CHECK(r.status == 2);
  CHECK(r.err.find("layer = 2 layers: tridem export lammps writes a homogeneous cover only") !=
        std::string::npos);
  CHECK_FALSE(fs::exists(dir.path / "lmp"));
}

TEST_CASE(
    "bench --config times a simulate config's layered model, its steps and threads stay bench's",
    "[apps][layers][bench]") {
  TempDir dir("layers-bench");
  // a simulate config: model keys, [[layer]] tables, and the run's own keys (bench skips those)
  std::ofstream(dir.path / "layers.toml")
      << "particles = 300\ncover-thickness = 10\nsteps = 4000\nthreads = 2\n"
         "frames = [1000, 4000]\noutput = \"run.h5\"\n"
      << kTwoLayers;
  const std::string bench = "bench --json --assembly-cache '" + cache_dir().string() +
                            "' --steps 40 --config layers.toml";
  const Result layered = run_tridem(dir.path, bench);
  INFO(layered.err);
  REQUIRE(layered.status == 0);
  const nlohmann::json j = nlohmann::json::parse(layered.out);
  CHECK(j["layers"] == 2);
  CHECK(j["particles"] == 300);
  CHECK(j["steps"] == 40);
  CHECK(j["threads"] == 1);
  CHECK_FALSE(fs::exists(dir.path / "run.h5"));
  // the command line wins over the config, as in simulate
  const Result more = run_tridem(dir.path, bench + " --particles 400");
  REQUIRE(more.status == 0);
  CHECK(nlohmann::json::parse(more.out)["particles"] == 400);
  // a key simulate does not take is refused where it stands
  std::ofstream(dir.path / "typo.toml")
      << "particles = 300\ncover-thickness = 10\nbreaking-strainx = 0.1\n";
  const Result typo = run_tridem(dir.path, "bench --steps 10 --config typo.toml");
  CHECK(typo.status == 2);
  CHECK(typo.err.find("typo.toml:3:1: config key = breaking-strainx: unknown key") !=
        std::string::npos);
  // the interface strain needs layers, whether from a flag or a config
  const Result lonely = run_tridem(
      dir.path,
      "bench --steps 10 --particles 300 --cover-thickness 10 --interface-breaking-strain 0.01");
  CHECK(lonely.status == 2);
  CHECK(lonely.err.find("--interface-breaking-strain = 0.01: needs [[layer]] tables") !=
        std::string::npos);
}

TEST_CASE("the layered study: cases named by their config's stem, each with its scenario's layers",
          "[apps][layers][sweep]") {
  using namespace tridem::app::study;
  const StudySpec spec = read_study_file(fs::path(TRIDEM_SOURCE_DIR) / "data/studies/layered.toml");
  CHECK(spec.packings == 3);
  const std::vector<Case> cases = distinct_cases(expand(spec));
  REQUIRE(cases.size() == 3);
  CHECK(cases[0].name == "config=homogeneous-45-0.055");
  CHECK(cases[1].name == "config=layered-45-4x10");
  CHECK(cases[2].name == "config=layered-45-4x10-slip");
  const auto resolved = [](const Case& c) {
    return tridem::app::resolve_simulate_config(case_config_toml(c), "case.toml");
  };
  CHECK(resolved(cases[0]).input.params.layers.empty());
  CHECK(resolved(cases[0]).input.params.breaking_strain == 0.055);
  const tridem::dem::Params layered = resolved(cases[1]).input.params;
  REQUIRE(layered.layers.size() == 4);
  CHECK(layered.layers[0].breaking_strain == 0.10);
  CHECK(layered.layers[1].breaking_strain == 0.01);
  CHECK(layered.layers[3].spring_constant == 20);
  CHECK(layered.interface_breaking_strain == 0);
  const tridem::dem::Params slip = resolved(cases[2]).input.params;
  CHECK(slip.layers.size() == 4);
  CHECK(slip.interface_breaking_strain == 0.005);
  CHECK(slip.fault_dip == layered.fault_dip);
  // The case's own keys win over its config's.
  Case steeper = cases[1];
  steeper.settings["dip"] = "60";
  CHECK(resolved(steeper).input.params.fault_dip == tridem::dem::radians_from_degrees(60));
}

TEST_CASE(
    "statements: layered cases leave the paper's series and are read against their homogeneous "
    "reference (L1)",
    "[apps][layers][sweep]") {
  using namespace tridem::app::study;
  // Measures of a run file: the layer count and the thickness-weighted mean breaking strain.
  RunData run;
  run.breaking_strain = 0.05;
  run.layers = {{10, 0.10, 20, 0, 10}, {30, 0.02, 20, 10, 39.5}};
  const CaseMeasures measured = measure_run(run, {});
  CHECK(measured.layers == 2);
  CHECK(measured.mean_breaking_strain == Approx((10 * 0.10 + 30 * 0.02) / 40).epsilon(1e-12));
  CHECK(measure_run(RunData{}, {}).layers == 0);

  auto ensemble = [](const std::string& name, double eps, int layers, double mean, double width,
                     double steepest) {
    CaseEnsemble e{name, 3, {}};
    for (int k = 0; k < 3; ++k) {
      CaseMeasures m;
      m.name = name;
      m.packing = k + 1;
      m.breaking_strain = eps;
      m.layers = layers;
      m.mean_breaking_strain = mean;
      m.dip_deg = 45;
      m.zone_width = width + k;
      m.forelimb_max_dip_deg = steepest + k;
      m.forelimb_dip_deg = 20 + k;
      e.runs.push_back(m);
    }
    return e;
  };
  std::vector<CaseEnsemble> cases = {ensemble("homogeneous-45-0.055", 0.055, 0, 0.055, 8, 45),
                                     ensemble("layered-45-4x10", 0.055, 4, 0.055, 19, 31)};
  const std::string md = statements_markdown(cases);
  auto row = [&](const std::string& text, const std::string& id) {
    const auto at = text.find("\n| " + id + " | ");
    REQUIRE(at != std::string::npos);
    return text.substr(at + 1, text.find('\n', at + 1) - at - 1);
  };
  // The paper's strength series holds the homogeneous case only (one case: no series), so S15
  // finds no cases, where it read the two as a series of equal strengths before.
  CHECK(row(md, "S15").find("case(s) not in this study") != std::string::npos);
  CHECK(md.find("## Beyond the paper: layered covers and growth strata") != std::string::npos);
  CHECK(md.find("layered-45-4x10 (4 layers, mean breaking strain 0.055)") != std::string::npos);
  // Wider and gentler than the reference by more than the scatter: kink-like differs.
  const std::string l1 = row(md, "L1");
  CHECK(l1.find("| layered-45-4x10 | homogeneous-45-0.055 |") != std::string::npos);
  CHECK(l1.find("`forelimb_max_dip_deg`: homogeneous homogeneous-45-0.055: 46 ± 1 (3); layered "
                "layered-45-4x10: 32 ± 1 (3) [differs]") != std::string::npos);
  CHECK(l1.find("| differs |") != std::string::npos);
  const std::string csv = statements_csv(cases);
  CHECK(csv.find("\nL1,differs,1,forelimb_max_dip_deg,layered: layered-45-4x10 vs "
                 "homogeneous-45-0.055,") != std::string::npos);
  CHECK(csv.find("\nL1,differs,2,zone_width,") != std::string::npos);

  // Steeper and narrower: agrees. No reference of the same mean strength: undetermined.
  cases[1] = ensemble("layered-45-4x10", 0.055, 4, 0.055, 4, 60);
  CHECK(row(statements_markdown(cases), "L1").find("| agrees |") != std::string::npos);
  cases[1] = ensemble("layered-45-4x10", 0.055, 4, 0.07, 4, 60);
  const std::string none = row(statements_markdown(cases), "L1");
  CHECK(none.find("| none (no homogeneous case of the same mean strength, sense and dip) |") !=
        std::string::npos);
  CHECK(none.find("| undetermined |") != std::string::npos);
  // The table gains `layers` and `mean_breaking_strain` after breaking_strain; a homogeneous study
  // keeps its columns.
  CHECK(table_csv(cases).rfind("case,breaking_strain,layers,mean_breaking_strain,dip_deg,", 0) ==
        0);
  CHECK(table_csv({cases[0]}).rfind("case,breaking_strain,dip_deg,", 0) == 0);
}
