// `tridem sweep` end to end on tiny runs: packings and their ensemble tables, tables, resumability
// (a finished case is not run again; a checkpoint left by a stopped run is resumed), bad input,
// and a 2-rank MPI sweep whose tables equal the local sweep's. The cases' expansion is
// test_sweep_cases.cpp, the measures' analytic cases test_sweep_measures.cpp.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "io/run_file.hpp"
#include "plot/page.hpp"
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
  // --width-px sets the PNG's width of the frames and vectors figures (default 1600 px: 384 pt
  // at 300 dpi).
  using tridem::app::plot::read_png;
  CHECK(read_png(dir.path / "frames.png").width == 1600);
  CHECK(read_png(dir.path / "vec.png").width == 1600);
  for (const std::string figure : {"frames", "vectors"}) {
    CAPTURE(figure);
    REQUIRE(run_tridem(dir.path, "plot '" + (out / a / "run.h5").string() + "' --figure " + figure +
                                     " --width-px 800 -o " + figure + "-800.png")
                .status == 0);
    CHECK(std::abs(read_png(dir.path / (figure + "-800.png")).width - 800) <= 1);
  }
  const auto narrow = run_tridem(dir.path, "plot '" + (out / a / "run.h5").string() +
                                               "' --figure frames --width-px 50 -o f.png");
  CHECK(narrow.status == 2);
  CHECK(narrow.err.find("--width-px = 50: must lie in [200, 20000]") != std::string::npos);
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
