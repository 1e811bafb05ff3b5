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

namespace fs = std::filesystem;
using namespace tridem::app;

namespace {

struct Scratch {
  fs::path dir =
      fs::temp_directory_path() / ("tridem_estimators_cli_" + std::to_string(::getpid()));
  Scratch() { fs::create_directories(dir); }
  ~Scratch() { fs::remove_all(dir); }
  [[nodiscard]] std::string path(const std::string& name) const { return (dir / name).string(); }
};

struct Result {
  int status;
  std::string out, err;
};

Result run_tridem(const std::string& args, const Scratch& s) {
  const std::string out = s.path("stdout.txt"), err = s.path("stderr.txt");
  const std::string cmd =
      std::string("OMP_NUM_THREADS=1 ") + TRIDEM_EXE + " " + args + " >" + out + " 2>" + err;
  const int raw = std::system(cmd.c_str());
  auto slurp = [](const std::string& p) {
    std::ifstream f(p);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  };
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out), slurp(err)};
}

// Every 4th disc of the shipped assembly, p/s 1.5, noise 0.05, nothing carried, as a run file.
std::string write_synthetic_run(const Scratch& s) {
  AssemblyCacheOptions cache;
  cache.quiet = true;
  const tridem::dem::Params params;
  SyntheticRunOptions o;
  o.ps = 1.5;
  o.noise = 0.05;
  o.stride = 4;
  RunData run = synthetic_run(params, load_or_build_assembly(params, cache), o).run;
  run.config = "# synthetic run for tests/apps/test_fit_estimators_cli";
  run.mass = Eigen::VectorXd::Ones(run.radius.size());
  for (auto& [step, f] : run.frames) f.velocity = Eigen::Matrix2Xd::Zero(2, f.position.cols());
  const std::string path = s.path("run.h5");
  write_run_file(path, run);
  return path;
}

}  // namespace

TEST_CASE("tridem fit --observe horizons and --robust huber:noise-floor on a run file",
          "[apps][fit][estimators][cli]") {
  Scratch s;
  const std::string run = write_synthetic_run(s);

  const Result h = run_tridem("fit " + run + " --observe horizons --map 0 --no-store --json", s);
  INFO(h.err);
  REQUIRE(h.status == 0);
  const auto hj = nlohmann::json::parse(h.out);
  CHECK(hj["observe"] == "horizons");
  CHECK(hj["mode"] == "traces");
  CHECK(hj["horizons"]["beds"] == 10);
  CHECK(hj["horizons"]["points"] == hj["n_obs"]);
  CHECK(std::abs(hj["ps"].get<double>() - 1.5) < 0.25);

  const Result r = run_tridem(
      "fit " + run + " --frame all --robust huber:noise-floor --map 0 --no-store --json", s);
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
  const Result several = run_tridem("fit " + run + " --observe horizons --frame all --no-store", s);
  CHECK(several.status == 2);
  CHECK(several.err.find("--observe") != std::string::npos);
  const Result csv = run_tridem("fit --pairs " + s.path("none.csv") + " --observe horizons", s);
  CHECK(csv.status == 2);
  const Result bench = run_tridem("fit-benchmark -o " + s.path("missing-dir"), s);
  CHECK(bench.status == 2);
  CHECK(bench.err.find("-o") != std::string::npos);
}
