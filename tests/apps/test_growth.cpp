// Growth strata through the interfaces (issue 13 part 1): `simulate --growth-rate`, the run
// file's growth paths (docs/run-file.md "Growth strata"), resume, the fit input's growth
// observations, `export growth-traces` and the frame plot.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "io/csv.hpp"
#include "io/fit_input.hpp"
#include "io/hdf5.hpp"
#include "io/run_file.hpp"
#include "simulate_test_util.hpp"

namespace fs = std::filesystem;
using namespace tridem_test;
using tridem::app::RunData;

namespace {

// The small model (300 discs, 4000 steps, 2 units of slip) with a level rising 4 units per unit
// of slip: an event every 500 steps (8 growth beds), bonded 500 steps later.
std::string growth_run() {
  return small_run() + " --growth-rate 4 --growth-layer 1 --growth-settle-steps 500 -q";
}

}  // namespace

TEST_CASE("a growth run file: deposited steps, formed steps, beds, NaN for discs not yet deposited",
          "[apps][growth][run_file]") {
  TempDir dir("growth-run");
  const Result r = run_tridem(dir.path, growth_run() + " -o run.h5");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const RunData d = tridem::app::read_run_file(dir.path / "run.h5");
  REQUIRE(tridem::app::has_growth(d));
  CHECK(d.growth_rate == 4.0);
  CHECK(d.growth_settle_steps == 500);
  CHECK(d.config.find("growth-rate = 4\n") != std::string::npos);
  REQUIRE(d.deposited_step.size() == static_cast<std::size_t>(d.particles));
  REQUIRE(d.bed_deposited_step.size() == 10 + 8);
  for (int b = 0; b < 10; ++b) {
    CHECK(d.bed_deposited_step[b] == -1);
    CHECK(std::isnan(d.bed_deposited_slip[b]));
  }
  for (int k = 1; k <= 8; ++k) {
    CHECK(d.bed_deposited_step[9 + k] == 500 * k);
    CHECK(d.bed_deposited_slip[9 + k] == Approx(0.25 * k));
  }
  long pre = 0;
  for (std::size_t i = 0; i < d.deposited_step.size(); ++i) {
    if (d.deposited_step[i] < 0) {
      ++pre;
      CHECK(d.bed[i] < 10);
    } else {
      CHECK(d.bed_deposited_step[static_cast<std::size_t>(d.bed[i])] == d.deposited_step[i]);
    }
  }
  CHECK(pre == 300);
  CHECK(d.particles > 300);
  // frame 1000: the discs of the beds of steps 1500.. absent (NaN), the others present
  const tridem::app::RunFrame& f = d.frames.at(1000);
  for (std::size_t i = 0; i < d.deposited_step.size(); ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    CHECK(std::isfinite(f.position(0, c)) == (d.deposited_step[i] <= 1000));
  }
  REQUIRE(d.bond_formed_step.size() == d.bond_i.size());
  for (std::size_t b = 0; b < d.bond_i.size(); ++b)
    if (d.bond_formed_step[b] > 1000) CHECK(f.bond_intact[b] == 0);
  // the pre-growth observations are the pre-growth discs; the growth ones come apart
  for (Eigen::Index i : tridem::app::free_discs(d))
    CHECK(d.deposited_step[static_cast<std::size_t>(i)] == -1);
  const tridem::app::GrowthObservations g = tridem::app::growth_observations(d, 4000);
  REQUIRE_FALSE(g.discs.empty());
  REQUIRE_FALSE(g.traces.empty());
  for (const auto& disc : g.discs) {
    CHECK(d.deposited_step[static_cast<std::size_t>(disc.id)] + 500 <= 4000);
    CHECK(disc.deposition_slip == Approx(d.bed_deposited_slip[static_cast<std::size_t>(disc.bed)]));
  }
  for (const auto& t : g.traces) CHECK(t.bed >= 10);

  // export growth-traces: the same traces as CSV
  const Result e = run_tridem(dir.path, "export growth-traces run.h5 --frame last -o traces.csv");
  INFO(e.err);
  REQUIRE(e.status == 0);
  const tridem::app::CsvTable t = tridem::app::read_csv(
      dir.path / "traces.csv", {"bed", "deposition_slip", "x", "y"}, "traces");
  CHECK(t.rows() == g.traces.size());
  CHECK(t.header == std::vector<std::string>{"bed", "deposition_slip", "x", "y"});
  // the frame plot draws it
  CHECK(run_tridem(dir.path, "plot run.h5 --frame 1000 -o f.png").status == 0);
  CHECK(fs::file_size(dir.path / "f.png") > 1000);
}

TEST_CASE("a run without growth has no growth paths and lists no growth key",
          "[apps][growth][run_file]") {
  TempDir dir("growth-none");
  REQUIRE(run_tridem(dir.path, small_run() + " --growth-layer 3 -q -o run.h5").status == 0);
  const RunData d = tridem::app::read_run_file(dir.path / "run.h5");
  CHECK_FALSE(tridem::app::has_growth(d));
  CHECK(d.config.find("growth") == std::string::npos);
  const tridem::app::h5::File f((dir.path / "run.h5").string(), tridem::app::h5::File::Mode::read);
  CHECK_FALSE(f.exists("particles/deposited_step"));
  CHECK_FALSE(f.exists("bonds/formed_step"));
  CHECK_FALSE(f.exists("beds"));
  CHECK_FALSE(f.has_attr("growth_rate"));
  CHECK(tridem::app::growth_observations(d, 4000).discs.empty());
  const Result e = run_tridem(dir.path, "export growth-traces run.h5 -o t.csv");
  CHECK(e.status == 2);
  CHECK(e.err.find("RUN = run.h5: the run has no growth strata") != std::string::npos);
  CHECK_FALSE(fs::exists(dir.path / "t.csv"));
  // the fit's growth inputs refuse it too
  const Result t = run_tridem(dir.path, "fit run.h5 --growth-traces run --map 0 -o f.json");
  CHECK(t.status == 2);
  CHECK(t.err.find("--growth-traces = run: run.h5 has no growth strata") != std::string::npos);
  const Result g = run_tridem(dir.path, "fit run.h5 --growth-discs --map 0 -o f.json");
  CHECK(g.status == 2);
  CHECK(g.err.find("--growth-discs = run.h5: the run has no growth strata") != std::string::npos);
  CHECK_FALSE(fs::exists(dir.path / "f.json"));
}

TEST_CASE(
    "fit a growth run with its own growth-bed tops (--growth-traces run) and its growth discs "
    "(--growth-discs)",
    "[apps][growth][fit]") {
  TempDir dir("growth-fit");
  REQUIRE(run_tridem(dir.path, growth_run() + " -o run.h5").status == 0);
  const RunData d = tridem::app::read_run_file(dir.path / "run.h5");
  const tridem::app::GrowthObservations g = tridem::app::growth_observations(d, 4000);
  const auto pre = static_cast<long>(tridem::app::free_discs(d).size());
  REQUIRE(run_tridem(dir.path, "export growth-traces run.h5 --frame last -o traces.csv").status ==
          0);
  const std::string fit = "fit run.h5 --frame last --map 0 --json ";
  const Result csv = run_tridem(dir.path, fit + "--growth-traces traces.csv -o csv.json");
  const Result own = run_tridem(dir.path, fit + "--growth-traces run -o own.json --plot own.png");
  INFO(csv.err << own.err);
  REQUIRE(csv.status == 0);
  REQUIRE(own.status == 0);
  const auto a = nlohmann::json::parse(slurp(dir.path / "csv.json"));
  const auto b = nlohmann::json::parse(slurp(dir.path / "own.json"));
  CHECK(a["n_obs"].get<long>() == pre + static_cast<long>(g.traces.size()));
  // the same observations as the exported CSV (written at full precision): the same fit
  CHECK(b["n_obs"] == a["n_obs"]);
  for (const char* key : {"ps", "apex_deg", "slip", "rms"}) CHECK(b[key] == a[key]);
  CHECK(b["input"].get<std::string>().find("+ the run's growth-bed tops") != std::string::npos);
  CHECK(fs::file_size(dir.path / "own.png") >
        1000);  // the overlay with the growth beds' model lines

  const Result discs = run_tridem(dir.path, fit + "--growth-discs -o discs.json");
  INFO(discs.err);
  REQUIRE(discs.status == 0);
  const auto c = nlohmann::json::parse(slurp(dir.path / "discs.json"));
  CHECK(c["n_obs"].get<long>() == pre + static_cast<long>(g.discs.size()));
  CHECK(c["input"].get<std::string>().find("+ " + std::to_string(g.discs.size()) +
                                           " growth-disc observations") != std::string::npos);

  // one frame only for the run's own traces; growth discs only in a run-file frame fit
  const Result all =
      run_tridem(dir.path, "fit run.h5 --frame all --growth-traces run --map 0 -o x.json");
  CHECK(all.status == 2);
  CHECK(all.err.find(
            "--growth-traces = run: takes the run file's growth beds in a fit of one frame") !=
        std::string::npos);
  const Result vel = run_tridem(dir.path, "fit run.h5 --velocity 0_1000 --growth-discs -o x.json");
  CHECK(vel.status == 2);
  CHECK(vel.err.find("--growth-discs") != std::string::npos);
  const Result pairs =
      run_tridem(dir.path, "fit --traces traces.csv --growth-traces run -o x.json");
  CHECK(pairs.status == 2);
  CHECK(pairs.err.find("--growth-traces = run: `run` takes the growth beds of a run-file fit") !=
        std::string::npos);
  CHECK_FALSE(fs::exists(dir.path / "x.json"));
}

TEST_CASE("a resumed growth run equals the uninterrupted one, byte for byte",
          "[apps][growth][resume]") {
  TempDir a("growth-straight"), b("growth-resumed");
  const std::string args = growth_run() + " --checkpoint-every 1000 -o run.h5";
  REQUIRE(run_tridem(a.path, args).status == 0);
  REQUIRE(run_tridem(b.path, args + " --stop-after 2000").status ==
          0);  // event 4 deposited, not bonded
  REQUIRE(run_tridem(b.path, args + " --resume").status == 0);
  CHECK(slurp(a.path / "run.h5") == slurp(b.path / "run.h5"));
}

TEST_CASE(
    "a sweep of a growth case: fit-growth.json, growth columns, left out of the paper's statements",
    "[apps][growth][sweep]") {
  TempDir dir("growth-sweep");
  const fs::path out = dir.path / "study";
  const std::string settings =
      "--set particles=300 --set cover-thickness=10 --set steps=4000 --set slip-per-step=1e-3 "
      "--set 'frames=[2000,4000]' --set tip-every=250 --set growth-rate=2 --set growth-layer=1 "
      "--set growth-settle-steps=500 "
      "--set 'assembly-cache=\"" +
      (dir.path / "cache").string() + "\"'";
  const Result r = run_tridem(dir.path, "sweep --breaking-strain 0.1 --dip 45 " + settings +
                                            " --fit-arg=--evaluations=200 --fit-arg=--starts=1 "
                                            "--fit-arg=--map=0 --jobs 1 --quiet -o '" +
                                            out.string() + "'");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const fs::path c = out / "breaking_strain=0.1,dip=45";
  REQUIRE(fs::exists(c / "fit-growth.json"));
  const auto fit = nlohmann::json::parse(slurp(c / "fit-growth.json"));
  CHECK(fit["input"].get<std::string>().find("+ the run's growth-bed tops") != std::string::npos);
  CHECK(slurp(c / "log.txt").find("--growth-traces run") != std::string::npos);
  CHECK(slurp(out / "cases.csv").find(",finished,") != std::string::npos);
  const std::string table = slurp(out / "table.csv");
  const std::string header = table.substr(0, table.find('\n'));
  CHECK(header.find(",dip_deg,growth_rate,") != std::string::npos);
  CHECK(header.find(",fit_rms,growth_fit_ps,growth_fit_ps_sigma,growth_fit_apex_deg,growth_fit_rms,"
                    "growth_fit_converged,") != std::string::npos);
  const std::string statements = slurp(out / "statements.md");
  CHECK(statements.find("## Beyond the paper: layered covers and growth strata") !=
        std::string::npos);
  CHECK(statements.find("breaking_strain=0.1,dip=45 (growth strata at rate 2)") !=
        std::string::npos);
  // the paper's statements read no case: the study's one case has growth strata
  CHECK(statements.find("| S15 |") != std::string::npos);
}
