// `tridem plot SWEEP --figure ps` end to end on a tiny sweep of two strengths x two packings: the
// points are the study estimator's ensembles of the sweep's own tables (estimators.csv), the trend
// table has one row per series, and bad input names the flag.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "simulate_test_util.hpp"
#include "sweep_test_util.hpp"

namespace fs = std::filesystem;
using namespace sweep_test;
using tridem_test::run_tridem;
using tridem_test::slurp;
using tridem_test::TempDir;

TEST_CASE("plot --figure ps: the study estimator's ensembles of the sweep's tables, and a trend",
          "[sweep][plot]") {
  TempDir dir("plot-ps");
  const fs::path out = dir.path / "study";
  const auto sweep = run_tridem(dir.path, tiny_sweep(out) + " --packings 2 --estimators robust");
  INFO(sweep.err);
  REQUIRE(sweep.status == 0);
  const auto plot =
      run_tridem(dir.path, "plot '" + out.string() + "' --figure ps --x breaking-strain -o ps.png");
  INFO(plot.err);
  REQUIRE(plot.status == 0);
  CHECK(fs::file_size(dir.path / "ps.png") > 1000);
  const std::vector<std::string> points = lines(slurp(dir.path / "ps.csv"));
  REQUIRE(points.size() >= 2);  // a header and at least one case with a converged fit
  const std::vector<std::string> header = split_csv_line(points[0]);
  // estimators.csv's robust rows: the same mean and n per breaking strain
  const std::vector<std::string> table = lines(slurp(out / "estimators.csv"));
  const std::vector<std::string> th = split_csv_line(table[0]);
  for (std::size_t i = 1; i < points.size(); ++i) {
    const std::vector<std::string> p = split_csv_line(points[i]);
    CHECK(p[column(header, "series")] == "every case");  // only breaking-strain differs
    bool found = false;
    for (std::size_t j = 1; j < table.size(); ++j) {
      const std::vector<std::string> t = split_csv_line(table[j]);
      if (t[column(th, "estimator")] != "robust" ||
          std::stod(t[column(th, "breaking_strain")]) != std::stod(p[column(header, "x")]))
        continue;
      found = true;
      CHECK(p[column(header, "n")] == t[column(th, "ps_n")]);
      CHECK(std::stod(p[column(header, "ps_mean")]) ==
            Approx(std::stod(t[column(th, "ps_mean")])).epsilon(1e-5));
    }
    CHECK(found);
  }
  const std::vector<std::string> trend = lines(slurp(dir.path / "ps-trend.csv"));
  REQUIRE(trend.size() == 2);
  CHECK(trend[1].rfind("\"every case\",", 0) == 0);

  const auto bad =
      run_tridem(dir.path, "plot '" + out.string() + "' --figure ps --x nope -o a.png");
  CHECK(bad.status == 2);
  CHECK(bad.err.find("--x = nope") != std::string::npos);
  const auto series = run_tridem(
      dir.path, "plot '" + out.string() + "' --figure ps --x dip --series nope -o a.png");
  CHECK(series.status == 2);
  CHECK(series.err.find("--series = nope") != std::string::npos);
}
