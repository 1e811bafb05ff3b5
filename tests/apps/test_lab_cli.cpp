// `tridem lab` (docs/lab.md): bad input exits 2 naming the flag, and writes nothing; a tiny run
// writes its tables.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "simulate_test_util.hpp"

namespace fs = std::filesystem;
using tridem_test::slurp;
using tridem_test::TempDir;

namespace {

// `tridem lab <args> -o out` in `dir` (the shared runner of simulate_test_util.hpp).
tridem_test::Result lab(const fs::path& dir, const std::string& args) {
  return tridem_test::run_tridem(dir, "lab " + args + " -o out");
}

}  // namespace

TEST_CASE("tridem lab refuses bad input with exit 2 naming the flag") {
  const TempDir dir("lab-bad");
  const std::pair<std::string, std::string> cases[] = {
      {"--breaking-strain 0.01,-1", "--breaking-strain = -1: must be a finite number > 0"},
      {"--resolution 1,9", "--resolution = 9: must lie in [1, 8]"},
      {"--seeds 0", "--seeds = 0: must be >= 1"},
      {"--confining 0.1,nan", "--confining = nan"},
      {"--width 4", "--width = 4: must be >= 8"},
      {"--height inf", "--height = inf"},
      {"--rock-density 0", "--rock-density = 0: must be a finite number > 0"},
      {"--equilibrium glue", "--equilibrium"},
  };
  for (const auto& [args, message] : cases) {
    INFO(args);
    const tridem_test::Result r = lab(dir.path, args);
    CHECK(r.status == 2);
    CHECK(r.err.find(message) != std::string::npos);
    CHECK(!fs::exists(dir.path / "out" / "lab.csv"));
  }
}

TEST_CASE("tridem lab writes its tables") {
  const TempDir dir("lab-run");
  const tridem_test::Result r =
      lab(dir.path,
          "--breaking-strain 0.05 --resolution 1 --seeds 1 --confining 0.2 --width 10 "
          "--height 12 --quiet");
  REQUIRE(r.status == 0);
  for (const char* f : {"lab.csv", "lab-summary.csv", "lab-summary.md"})
    CHECK(fs::exists(dir.path / "out" / f));
  const std::string csv = slurp(dir.path / "out" / "lab.csv");
  CHECK(csv.rfind("breaking_strain,resolution,seed,test,confining,peak_stress", 0) == 0);
  CHECK(csv.find(",tension,") != std::string::npos);
  CHECK(csv.find(",compression,") != std::string::npos);
}
