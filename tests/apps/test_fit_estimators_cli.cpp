// `tridem fit --observe horizons`, `--robust huber:noise-floor` and `tridem fit-benchmark` end to
// end: the built binary on a synthetic run file (io/synthetic_run.hpp) written through apps/io.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "fit/noise_floor.hpp"
#include "io/assembly_cache.hpp"
#include "io/run_file.hpp"
#include "io/synthetic_run.hpp"
#include "simulate_test_util.hpp"

namespace fs = std::filesystem;
using namespace tridem::app;

namespace {

using tridem_test::Result;

// A file in the test's directory.
std::string file_in(const tridem_test::TempDir& dir, const std::string& name) {
  return (dir.path / name).string();
}

// Every 4th disc of the shipped assembly, p/s 1.5, Gaussian noise of sd `noise`, nothing
// carried, as the run file `name`.
std::string write_synthetic_run(const tridem_test::TempDir& s, double noise,
                                const std::string& name) {
  AssemblyCacheOptions cache;
  cache.quiet = true;
  const tridem::dem::Params params;
  SyntheticRunOptions o;
  o.ps = 1.5;
  o.noise = noise;
  o.stride = 4;
  RunData run = synthetic_run(params, load_or_build_assembly(params, cache), o).run;
  run.config = "# synthetic run for tests/apps/test_fit_estimators_cli";
  run.mass = Eigen::VectorXd::Ones(run.radius.size());
  for (auto& [step, f] : run.frames) f.velocity = Eigen::Matrix2Xd::Zero(2, f.position.cols());
  const std::string path = file_in(s, name);
  write_run_file(path, run);
  return path;
}

}  // namespace

TEST_CASE("tridem fit --observe horizons and --robust huber:noise-floor on a run file",
          "[apps][fit][estimators][cli]") {
  const tridem_test::TempDir s("estimators-cli");
  // Horizons on noise-free data. The bed-top envelope of a quarter of the discs is coarse: p/s
  // 1.39 from the Release build and 1.06 from the sanitizer build (-O1, whose assembly differs)
  // for the truth 1.5, and with noise it is biased further (docs/fit.md, the benchmark). So the
  // check here is the interface and the range (within 0.5, off the bounds 0 and 5); the
  // estimator's accuracy is the benchmark's.
  const std::string exact = write_synthetic_run(s, 0.0, "exact.h5");
  const std::string run = write_synthetic_run(s, 0.05, "run.h5");

  const Result h = tridem_test::run_tridem(
      s.path, "fit " + exact + " --observe horizons --map 0 --no-store --json");
  INFO(h.err);
  REQUIRE(h.status == 0);
  const auto hj = nlohmann::json::parse(h.out);
  CHECK(hj["observe"] == "horizons");
  CHECK(hj["mode"] == "traces");
  CHECK(hj["horizons"]["beds"] == 10);
  CHECK(hj["horizons"]["points"] == hj["n_obs"]);
  CHECK(std::abs(hj["ps"].get<double>() - 1.5) < 0.5);

  const Result r = tridem_test::run_tridem(
      s.path, "fit " + run + " --frame all --robust huber:noise-floor --map 0 --no-store --json");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto rj = nlohmann::json::parse(r.out);
  CHECK(rj["observe"] == "discs");
  const double sigma = rj["noise_floor"]["sigma"].get<double>();
  CHECK(sigma == Approx(0.05).epsilon(0.2));  // ~200 block discs: MAD's sd ~6 %
  const std::string robust = rj["robust"].get<std::string>();
  REQUIRE(robust.rfind("huber:", 0) == 0);
  CHECK(std::stod(robust.substr(6)) ==
        Approx(tridem::fit::kNoiseFloorScaleFactor * sigma).epsilon(1e-5));
  CHECK(std::abs(rj["ps"].get<double>() - 1.5) < 0.02);

  // Refusals, exit status 2 with the flag named.
  const Result several =
      tridem_test::run_tridem(s.path, "fit " + run + " --observe horizons --frame all --no-store");
  CHECK(several.status == 2);
  CHECK(several.err.find("--observe") != std::string::npos);
  const Result csv = tridem_test::run_tridem(
      s.path, "fit --pairs " + file_in(s, "none.csv") + " --observe horizons");
  CHECK(csv.status == 2);
  const Result bench =
      tridem_test::run_tridem(s.path, "fit-benchmark -o " + file_in(s, "missing-dir"));
  CHECK(bench.status == 2);
  CHECK(bench.err.find("-o") != std::string::npos);
}
