// The failures of issue 27 through `tridem sweep` and `tridem report` (docs/sweep.md
// "Failures"): SIGTERM stops the running case at a checkpoint and keeps the finished one, the
// rerun gives the uninterrupted sweep's tables; a case that blows up is "failed" in cases.csv
// while the others finish, and the report says which run blew up; tables the file system refuses
// leave the previous ones.
#include <catch2/catch.hpp>

#include <csignal>
#include <filesystem>
#include <string>
#include <vector>

#include "dem/simulation.hpp"
#include "failure_test_util.hpp"
#include "io/assembly_cache.hpp"
#include "io/run_file.hpp"
#include "study/runner.hpp"
#include "sweep_test_util.hpp"

namespace fs = std::filesystem;
using namespace failure_test;
using sweep_test::lines;
using sweep_test::split_csv_line;
using tridem_test::run_tridem;
using tridem_test::TempDir;

namespace {

const char* const kTables[] = {"cases.csv",      "table.csv",          "table.md",
                               "packings.csv",   "velocity.csv",       "frames.csv",
                               "estimators.csv", "estimator-runs.csv", "estimators.md",
                               "statements.md",  "statements.csv"};

// Two cases of 300 discs and 100000 steps (~0.5 s of DEM each), fits cut down (the estimators ls
// and robust: ~2 s a case), one case at a time.
std::string long_sweep(const fs::path& out) {
  return "sweep --breaking-strain 0.02,0.1 --dip 45 --set particles=300 --set cover-thickness=10 "
         "--set steps=100000 --set slip-per-step=4e-5 --set 'frames=[25000,50000,100000]' --set "
         "'windows=[\"25000_50000\"]' --set tip-every=1000 --set 'assembly-cache=\"" +
         sweep_test::cache_dir().string() +
         "\"' --fit-arg=--evaluations=200 --fit-arg=--starts=1 --fit-arg=--map=0 --estimators ls "
         "--jobs 1 "
         "--checkpoint-every 10000 --quiet -o '" +
         out.string() + "'";
}

// The status column of cases.csv, by case.
std::map<std::string, std::string> case_statuses(const fs::path& folder) {
  std::map<std::string, std::string> out;
  const std::vector<std::string> rows = lines(slurp(folder / "cases.csv"));
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const std::vector<std::string> row = split_csv_line(rows[r]);
    out[row.at(0)] = row.at(1);
  }
  return out;
}

}  // namespace

TEST_CASE(
    "SIGTERM during a sweep: finished cases kept, the running one checkpointed, the rerun "
    "gives the uninterrupted tables",
    "[apps][failures][signals][sweep]") {
  TempDir dir("sweep-signal");
  const fs::path whole = dir.path / "whole", part = dir.path / "part";
  const Result uninterrupted = run_tridem(dir.path, long_sweep(whole));
  INFO(uninterrupted.err);
  REQUIRE(uninterrupted.status == 0);

  const std::string a = "breaking_strain=0.02,dip=45", b = "breaking_strain=0.1,dip=45";
  const pid_t pid = start_tridem(dir.path, long_sweep(part));
  REQUIRE(wait_for(part / b / "run.h5.ckpt", 400));  // case a done, case b's DEM under way
  ::kill(pid, SIGTERM);                              // the sweep alone: it passes it on
  const Exit e = wait_tridem(pid, dir.path);
  INFO(e.err);
  REQUIRE(e.exited);
  CHECK(e.status == 143);
  CHECK(e.err ==
        "tridem: sweep interrupted by SIGTERM: 1 of 2 runs finished and kept, the running "
        "simulations checkpointed, no tables written; the same command resumes\n");
  CHECK(tridem::app::study::run_file_complete(part / a / "run.h5"));
  CHECK(fs::exists(part / a / "fit.json"));
  CHECK_FALSE(fs::exists(part / b / "run.h5"));
  CHECK(fs::exists(part / b / "run.h5.ckpt"));
  CHECK(slurp(part / b / "log.txt").find("tridem: interrupted by SIGTERM at step ") !=
        std::string::npos);
  CHECK_FALSE(fs::exists(part / "table.csv"));
  for (const std::string& name : entries(part / b))  // no temporaries left by the children
    CHECK(name.find(".tmp.") == std::string::npos);

  const Result rerun = run_tridem(dir.path, long_sweep(part));
  INFO(rerun.err);
  REQUIRE(rerun.status == 0);
  CHECK(slurp(part / b / "log.txt").find("resuming:") != std::string::npos);
  for (const char* table : kTables) {
    CAPTURE(table);
    CHECK(slurp(part / table) == slurp(whole / table));
  }
}

TEST_CASE("a case that blows up: failed in cases.csv, the others finish, the report says which",
          "[apps][failures][blowup][sweep]") {
  TempDir dir("sweep-blowup");
  // A viscosity that passes validation but makes nu/m infinite for the lightest discs: the first
  // step gives them NaN (test_blowup.cpp). Its case starts from the settled small model, stored
  // in the cache under its own parameters (the deposition would blow up too).
  const fs::path cache = sweep_test::cache_dir();
  tridem::dem::Params p;
  p.particles = 300;
  p.cover_thickness = 10;
  const tridem::dem::Assembly settled =
      tridem::app::load_or_build_assembly(p, {cache.string(), true});
  p.viscosity = 1.7e308;
  tridem::app::store_assembly(cache / tridem::app::assembly_file_name(p), p, settled);

  const fs::path out = dir.path / "study";
  const std::string sweep = "sweep --vary viscosity=3,1.7e308 " + sweep_test::tiny_settings() +
                            " --fit-arg=--evaluations=200 --fit-arg=--starts=1 "
                            "--fit-arg=--map=0 --jobs 2 --quiet -o '" +
                            out.string() + "'";
  const Result r = run_tridem(dir.path, sweep);
  INFO(r.err);
  CHECK(r.status == 1);
  CHECK(r.err.find("1 case(s) not finished") != std::string::npos);
  const std::map<std::string, std::string> status = case_statuses(out);
  REQUIRE(status.size() == 2);
  std::string blown, healthy;
  for (const auto& [name, s] : status) (s == "failed" ? blown : healthy) = name;
  REQUIRE_FALSE(blown.empty());
  REQUIRE_FALSE(healthy.empty());
  CHECK(status.at(healthy) == "finished");
  CHECK(blown.find("viscosity=1.7e") != std::string::npos);
  CHECK(slurp(out / blown / "log.txt").find("tridem: run failed: non-finite state at step 1") !=
        std::string::npos);
  CHECK(lines(slurp(out / "table.csv")).size() == 2);  // the header and the healthy case

  // The reader gives the blow-up's attributes, and plot says the run is incomplete.
  const tridem::app::RunData run = tridem::app::read_run_file(out / blown / "run.h5");
  CHECK_FALSE(run.complete);
  CHECK(run.stopped_at_step == 1);
  CHECK(run.stop_reason.rfind("non-finite state at step 1: disc ", 0) == 0);
  const Result plot =
      run_tridem(dir.path, "plot '" + (out / blown / "run.h5").string() + "' -o blown.png");
  CHECK(plot.err.find("is incomplete: it stopped at step 1 (non-finite state at step 1: disc ") !=
        std::string::npos);

  // The report renders, naming the run that blew up.
  const Result report = run_tridem(dir.path, "report '" + out.string() + "' -o report.html");
  INFO(report.err);
  REQUIRE(report.status == 0);
  const std::string page = slurp(dir.path / "report.html");
  CHECK(page.find("status: failed") != std::string::npos);
  CHECK(page.find("the run blew up: non-finite state at step 1: disc ") != std::string::npos);

  // Tables the file system refuses (no byte allowed): exit 2 naming the file, the old ones stay.
  const std::string before = slurp(out / "cases.csv");
  const Result tables = run_limited(dir.path, "trap '' XFSZ; ulimit -f 0",
                                    "sweep --tables-only --quiet -o '" + out.string() + "'");
  INFO(tables.err);
  CHECK(tables.status == 2);
  CHECK(tables.err.rfind(
            "tridem: error: cannot write " + (out / "cases.csv").string() + ": File too large\n",
            0) == 0);
  CHECK(slurp(out / "cases.csv") == before);
  for (const std::string& name : entries(out)) CHECK(name.find(".tmp.") == std::string::npos);
}
