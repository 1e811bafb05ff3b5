// `tridem simulate` end to end through the built executable, and the run-file API: every path of
// the binding layout exists, a resumed run equals an uninterrupted one bit for bit, the HDF5
// round trip is exact, and bad input gives exit 2, a message naming field and value, and no file.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <tuple>

#include <nlohmann/json.hpp>

#include "config/simulate_config.hpp"
#include "dem/assembly.hpp"
#include "io/assembly_cache.hpp"
#include "io/hdf5.hpp"
#include "io/run_file.hpp"
#include "simulate_test_util.hpp"

namespace fs = std::filesystem;
using tridem::app::RunData;
using tridem_test::cache_dir;
using tridem_test::Result;
using tridem_test::run_tridem;
using tridem_test::slurp;
using tridem_test::small_run;
using tridem_test::TempDir;

namespace {

template <class M>
bool same_bits(const M& a, const M& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

// Every number of two run files, bit for bit (config text excepted: it names paths).
void require_same_run(const RunData& a, const RunData& b) {
  REQUIRE(a.particles == b.particles);
  REQUIRE(a.steps == b.steps);
  REQUIRE(a.complete == b.complete);
  REQUIRE(a.seed == b.seed);
  REQUIRE(a.width == b.width);
  REQUIRE(a.tip_x == b.tip_x);
  REQUIRE(a.tip_y == b.tip_y);
  REQUIRE(same_bits(a.radius, b.radius));
  REQUIRE(same_bits(a.mass, b.mass));
  REQUIRE(same_bits(a.initial_position, b.initial_position));
  REQUIRE(a.kind == b.kind);
  REQUIRE(a.bed == b.bed);
  REQUIRE(a.bond_i == b.bond_i);
  REQUIRE(a.bond_j == b.bond_j);
  REQUIRE(a.rest_length == b.rest_length);
  REQUIRE(a.break_step == b.break_step);
  REQUIRE(a.frames.size() == b.frames.size());
  for (const auto& [step, fa] : a.frames) {
    REQUIRE(b.frames.count(step) == 1);
    const auto& fb = b.frames.at(step);
    REQUIRE(fa.slip == fb.slip);
    REQUIRE(fa.time == fb.time);
    REQUIRE(same_bits(fa.position, fb.position));
    REQUIRE(same_bits(fa.velocity, fb.velocity));
    REQUIRE(same_bits(fa.hanging_wall_outline, fb.hanging_wall_outline));
    REQUIRE(fa.bond_intact == fb.bond_intact);
  }
  REQUIRE(a.displacement.size() == b.displacement.size());
  for (const auto& [w, da] : a.displacement) REQUIRE(same_bits(da, b.displacement.at(w)));
  REQUIRE(a.tip.step == b.tip.step);
  REQUIRE(a.tip.x == b.tip.x);
  REQUIRE(a.tip.y == b.tip.y);
  REQUIRE(a.surface.size() == b.surface.size());
  for (const auto& [s, pa] : a.surface) {
    REQUIRE(pa.x == b.surface.at(s).x);
    REQUIRE(pa.y == b.surface.at(s).y);
  }
}

// The files left in `dir` (temporaries included).
std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

TEST_CASE("simulate writes every path of the run-file layout", "[apps][simulate]") {
  TempDir dir("layout");
  const Result r = run_tridem(dir.path, small_run() + " -o run.h5");
  INFO(r.err);
  REQUIRE(r.status == 0);
  REQUIRE(fs::exists(dir.path / "run.h5"));
  REQUIRE(fs::exists(dir.path / "run.xdmf"));
  REQUIRE(listing(dir.path) ==
          std::vector<std::string>{"run.h5", "run.xdmf"});  // no temporaries, no checkpoint

  std::optional<tridem::app::h5::File> opened;
  REQUIRE_NOTHROW(
      opened.emplace((dir.path / "run.h5").string(), tridem::app::h5::File::Mode::read));
  const tridem::app::h5::File& file = *opened;
  for (const char* attr :
       {"version", "config", "seed", "units", "fault_dip_deg", "breaking_strain", "slip_per_step",
        "tip_x", "tip_y", "basement_top_y", "width", "particles", "steps", "complete"})
    CHECK(file.has_attr(attr));
  for (const char* path : {"/particles/radius",
                           "/particles/mass",
                           "/particles/kind",
                           "/particles/bed",
                           "/particles/initial_position",
                           "/particles/id",
                           "/bonds/pairs",
                           "/bonds/rest_length",
                           "/bonds/break_step",
                           "/frames/1000/position",
                           "/frames/1000/velocity",
                           "/frames/3000/position",
                           "/frames/4000/position",
                           "/frames/4000/velocity",
                           "/displacement/500_2500",
                           "/displacement/3000_4000",
                           "/tip/step",
                           "/tip/x",
                           "/tip/y",
                           "/tip/slip",
                           "/surface/1000",
                           "/surface/4000"})
    CHECK(file.exists(path));
  const tridem::app::h5::Group frame = file.open_group("/frames/3000");
  for (const char* attr : {"step", "slip", "time"}) CHECK(frame.has_attr(attr));

  const RunData d = tridem::app::read_run_file(dir.path / "run.h5");
  CHECK(d.complete);
  CHECK(d.particles == 300);
  CHECK(d.steps == 4000);
  CHECK(d.units == "1 length unit = 250 m (Finch et al. 2003)");
  CHECK(d.frames.at(3000).slip == Approx(3000 * 5e-4));
  CHECK(d.frames.at(3000).time == Approx(3000 * 0.05));
  // -1 while intact, otherwise the step it broke at; the frames' intact flags agree with it.
  long broken = 0;
  for (std::size_t k = 0; k < d.break_step.size(); ++k) {
    CHECK((d.break_step[k] == -1 || (d.break_step[k] > 0 && d.break_step[k] <= 4000)));
    if (d.break_step[k] >= 0) ++broken;
    CHECK(d.frames.at(4000).bond_intact[k] == (d.break_step[k] < 0 ? 1 : 0));
    CHECK(d.frames.at(1000).bond_intact[k] ==
          (d.break_step[k] < 0 || d.break_step[k] > 1000 ? 1 : 0));
  }
  CHECK(d.frames.at(4000).broken_bonds == broken);
  CHECK(broken > 0);  // the small model is loaded hard enough to break bonds
  // Displacement window = position difference between its frames, where both are stored.
  // (window 3000_4000: frames 3000 and 4000 exist)
  const Eigen::Matrix2Xd expected = d.frames.at(4000).position - d.frames.at(3000).position;
  CHECK((d.displacement.at({3000, 4000}) - expected).cwiseAbs().maxCoeff() == 0.0);
  // The sidecar points ParaView at the frames of this file.
  const std::string xdmf = slurp(dir.path / "run.xdmf");
  CHECK(xdmf.find("run.h5:/frames/3000/position") != std::string::npos);
  CHECK(xdmf.find("run.h5:/particles/id") != std::string::npos);
  CHECK(xdmf.find("CollectionType=\"Temporal\"") != std::string::npos);
}

TEST_CASE("a resumed run equals an uninterrupted run, bit for bit", "[apps][simulate][resume]") {
  TempDir a("uninterrupted"), b("resumed");
  const std::string args = small_run() + " --checkpoint-every 1000 -o run.h5";
  REQUIRE(run_tridem(a.path, args).status == 0);

  // Stop right after the checkpoint at step 2000 (inside window 500_2500): no run file yet.
  const Result stopped = run_tridem(b.path, args + " --stop-after 2000");
  INFO(stopped.err);
  REQUIRE(stopped.status == 0);
  REQUIRE_FALSE(fs::exists(b.path / "run.h5"));
  REQUIRE(fs::exists(b.path / "run.h5.ckpt"));
  const tridem::app::RunData partial = tridem::app::read_run_file(b.path / "run.h5.ckpt");
  CHECK_FALSE(partial.complete);
  CHECK(partial.frames.size() == 1);  // frame 1000 only

  const Result resumed = run_tridem(b.path, args + " --resume --threads 2");
  INFO(resumed.err);
  REQUIRE(resumed.status == 0);
  REQUIRE_FALSE(fs::exists(b.path / "run.h5.ckpt"));  // removed once the run is complete
  require_same_run(tridem::app::read_run_file(a.path / "run.h5"),
                   tridem::app::read_run_file(b.path / "run.h5"));

  // Same command line (threads aside, which only the config text records): identical bytes.
  TempDir c("resumed-same-threads");
  REQUIRE(run_tridem(c.path, args + " --stop-after 3000 -q").status == 0);
  REQUIRE(run_tridem(c.path, args + " --resume -q").status == 0);
  CHECK(slurp(a.path / "run.h5") == slurp(c.path / "run.h5"));
  CHECK(slurp(a.path / "run.xdmf") == slurp(c.path / "run.xdmf"));
}

TEST_CASE("resume without a usable checkpoint is an error, never a fresh start",
          "[apps][simulate][resume]") {
  TempDir dir("bad-resume");
  const std::string args = small_run() + " --checkpoint-every 1000 -o run.h5 -q";
  const fs::path ckpt = dir.path / "run.h5.ckpt";
  auto resume_fails = [&](const std::string& why) {
    INFO(why);
    const Result r = run_tridem(dir.path, args + " --resume");
    CHECK(r.status == 2);
    CHECK(r.err.find("--resume") != std::string::npos);
    CHECK(r.err.find("run.h5.ckpt") != std::string::npos);
    CHECK_FALSE(fs::exists(dir.path / "run.h5"));
  };
  resume_fails("missing");

  REQUIRE(run_tridem(dir.path, args + " --stop-after 2000").status == 0);
  const std::string good = slurp(ckpt);
  REQUIRE(good.size() > 1000);
  std::ofstream(ckpt, std::ios::binary | std::ios::trunc) << good.substr(0, good.size() / 2);
  resume_fails("truncated");
  std::ofstream(ckpt, std::ios::binary | std::ios::trunc) << "not an HDF5 file\n";
  resume_fails("foreign bytes");
  // a foreign HDF5 file: valid HDF5, no checkpoint in it
  REQUIRE_NOTHROW(tridem::app::h5::File(ckpt.string(), tridem::app::h5::File::Mode::truncate));
  resume_fails("foreign HDF5");
  std::ofstream(ckpt, std::ios::binary | std::ios::trunc) << good;
  const Result other = run_tridem(dir.path, args + " --dip 50 --resume");
  CHECK(other.status == 2);
  CHECK(other.err.find("another configuration") != std::string::npos);
  // The good checkpoint still resumes.
  CHECK(run_tridem(dir.path, args + " --resume").status == 0);
  CHECK(fs::exists(dir.path / "run.h5"));
}

TEST_CASE("bad input: exit 2, one message naming field and value, no file left",
          "[apps][simulate][input]") {
  TempDir dir("bad-input");
  const std::string base =
      "simulate --cover-thickness 10 -q --assembly-cache '" + cache_dir().string() + "'";
  struct Case {
    std::string args, field, value;
  };
  const std::vector<Case> cases = {
      {"--particles 300 --breaking-strain 0", "--breaking-strain", "0"},
      {"--particles 300 --breaking-strain -0.1", "--breaking-strain", "-0.1"},
      {"--particles 300 --dip 0", "--dip", "0"},
      {"--particles 300 --dip 90", "--dip", "90"},
      {"--particles 300 --dip 120", "--dip", "120"},
      {"--particles 300 --K -1", "--K", "-1"},
      {"--particles 300 --viscosity -3", "--viscosity", "-3"},
      {"--particles 300 --steps 0", "--steps", "0"},
      {"--particles 0", "--particles", "0"},
      {"--particles -5", "--particles", "-5"},
      {"--particles 300 --dip nan", "--dip", "nan"},
      {"--particles 300 --breaking-strain NaN", "--breaking-strain", "nan"},
      {"--particles 300 --dip steep", "--dip", "steep"},
      {"--particles 300 --frames 500", "--frames", "500"},
      {"--particles 300 --windows 50-60", "--windows", "50-60"},
  };
  for (const Case& c : cases) {
    INFO(c.args);
    const std::string steps = c.args.find("--steps") == std::string::npos ? " --steps 100" : "";
    const Result r = run_tridem(dir.path, base + steps + " " + c.args + " -o run.h5");
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(c.field) != std::string::npos);
    CHECK(r.err.find(c.value) != std::string::npos);
    CHECK(listing(dir.path).empty());
  }
  // Config files: unknown key, wrong type, NaN, sections.
  const std::vector<std::pair<std::string, std::string>> configs = {
      {"particles = 300\nfrequency = 3\n", "frequency"},
      {"particles = 300\ndip = \"steep\"\n", "steep"},
      {"particles = 300\nbreaking-strain = nan\n", "--breaking-strain"},
      {"particles = 300\n[simulate]\ndip = 30\n", "[simulate]"},
  };
  for (const auto& [text, needle] : configs) {
    INFO(text);
    const fs::path conf =
        dir.path.parent_path() / ("tridem-test-simulate-" + std::to_string(::getpid()) + ".toml");
    std::ofstream(conf) << text;
    const Result r =
        run_tridem(dir.path, base + " --steps 100 --config '" + conf.string() + "' -o run.h5");
    fs::remove(conf);
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(needle) != std::string::npos);
    CHECK(listing(dir.path).empty());
  }
  // No output named.
  const Result no_output = run_tridem(dir.path, base + " --steps 100 --particles 300");
  CHECK(no_output.status == 2);
  CHECK(no_output.err.find("-o") != std::string::npos);
}

TEST_CASE("config file errors name file, line and column, exit 2 and leave no file",
          "[apps][simulate][config]") {
  TempDir dir("config-errors");
  const std::string base =
      "simulate --cover-thickness 10 -q --assembly-cache '" + cache_dir().string() + "'";
  struct Case {
    std::string kind, text, where, needle;
  };
  const std::vector<Case> cases = {
      {"syntax error", "particles = 300\nsteps = [100\n", ":2:", "not valid TOML"},
      {"wrong type", "particles = 300\nsteps = 1.5\n", ":2:9: steps = 1.5: must be an integer",
       "steps"},
      {"wrong type (string for a number)", "dip = \"steep\"\n",
       ":1:7: dip = \"steep\": must be a number", "steep"},
      {"wrong type (number for a flag)", "quiet = 1\n", ":1:9: quiet = 1: must be true or false",
       "quiet"},
      {"unknown key", "particles = 300\n\nfrequency = 3\n",
       ":3:1: config key = frequency: unknown key", "frequency"},
      {"duplicate key", "particles = 300\ndip = 30\ndip = 40\n", ":3:", "cannot redefine"},
      {"section", "particles = 300\n[simulate]\ndip = 30\n", ":2:2: config section = [simulate]",
       "[simulate]"},
      {"refused value", "equilibrium = \"tight\"\n", ":1:15: equilibrium = \"tight\"", "tight"},
  };
  const fs::path conf =
      dir.path.parent_path() / ("tridem-test-errors-" + std::to_string(::getpid()) + ".toml");
  for (const Case& c : cases) {
    INFO(c.kind);
    std::ofstream(conf) << c.text;
    const Result r =
        run_tridem(dir.path, base + " --steps 100 --config '" + conf.string() + "' -o run.h5");
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(conf.string() + c.where) != std::string::npos);
    CHECK(r.err.find(c.needle) != std::string::npos);
    CHECK(listing(dir.path).empty());
  }
  fs::remove(conf);
}

TEST_CASE("config file: keys are flags, the command line wins, the resolved config reads back",
          "[apps][simulate][config]") {
  TempDir a("config-a"), b("config-b");
  const fs::path conf = a.path / "run.toml";
  std::ofstream(conf)
      << "# a small run\nparticles = 300\ncover-thickness = 10\nsteps = 1500\ndip = 30\n"
         "breaking-strain = 0.025\nslip-per-step = 5e-4\nframes = [500, 1000]\nquiet = true\n"
         "assembly-cache = \""
      << cache_dir().string() << "\"\n";
  REQUIRE(run_tridem(a.path, "simulate --config run.toml --dip 60 -o run.h5").status == 0);
  const RunData d = tridem::app::read_run_file(a.path / "run.h5");
  CHECK(d.fault_dip_deg == 60.0);     // command line over config
  CHECK(d.breaking_strain == 0.025);  // from the config
  CHECK(d.steps == 1500);
  CHECK(d.frames.size() == 3);  // 500, 1000 and the final step
  CHECK(d.config.find("dip = 60\n") != std::string::npos);

  // The stored resolved config alone reproduces the run, to the byte (it names the same -o).
  std::ofstream(b.path / "resolved.toml") << d.config;
  const Result again = run_tridem(b.path, "simulate --config resolved.toml -q");
  INFO(again.err);
  REQUIRE(again.status == 0);
  CHECK(slurp(a.path / "run.h5") == slurp(b.path / "run.h5"));
}

TEST_CASE("a cached assembly gives the same run as a freshly settled one",
          "[apps][simulate][cache]") {
  TempDir a("cache-a"), b("cache-b"), own_cache("cache-dir");
  const std::string args =
      "simulate --particles 200 --seed 7 --cover-thickness 8 --steps 500 -q -o run.h5 ";
  REQUIRE(run_tridem(a.path, args + "--assembly-cache none").status == 0);
  REQUIRE(run_tridem(b.path, args + "--assembly-cache '" + own_cache.path.string() + "'").status ==
          0);
  REQUIRE(listing(own_cache.path).size() == 1);  // stored
  require_same_run(tridem::app::read_run_file(a.path / "run.h5"),
                   tridem::app::read_run_file(b.path / "run.h5"));
  fs::remove(b.path / "run.h5");
  REQUIRE(run_tridem(b.path, args + "--assembly-cache '" + own_cache.path.string() + "'").status ==
          0);  // loaded
  require_same_run(tridem::app::read_run_file(a.path / "run.h5"),
                   tridem::app::read_run_file(b.path / "run.h5"));
}

TEST_CASE("run-file HDF5 round trip is exact", "[apps][run_file]") {
  TempDir dir("roundtrip");
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  const int n = 37, m = 53;
  RunData d;
  d.config = "dip = 45\n";
  d.seed = 0xFFFFFFFFull + 5;
  d.fault_dip_deg = 45.0;
  d.breaking_strain = 0.05;
  d.slip_per_step = 2.5e-5;
  d.tip_x = u(rng);
  d.tip_y = 0.0;
  d.width = 1e-300;  // extreme values survive
  d.particles = n;
  d.steps = 1056000;
  d.mean_bonds_per_particle = 5.123456789012345;
  d.complete = true;
  d.radius = Eigen::VectorXd::NullaryExpr(n, [&] { return u(rng); });
  d.mass = Eigen::VectorXd::NullaryExpr(n, [&] { return u(rng); });
  d.initial_position = Eigen::Matrix2Xd::NullaryExpr(2, n, [&] { return u(rng); });
  for (int k = 0; k < n; ++k) {
    d.kind.push_back(static_cast<std::int8_t>(k % 3));
    d.bed.push_back(k % 10);
  }
  for (int k = 0; k < m; ++k) {
    d.bond_i.push_back(k % n);
    d.bond_j.push_back((k * 7 + 1) % n);
    d.rest_length.push_back(u(rng));
    d.break_step.push_back(k % 4 == 0 ? -1 : k * 1000);
  }
  for (long step : {330000L, 1056000L}) {
    tridem::app::RunFrame f;
    f.step = step;
    f.slip = step * 2.5e-5;
    f.time = step * 0.05;
    f.broken_bonds = 3;
    f.position = Eigen::Matrix2Xd::NullaryExpr(2, n, [&] { return u(rng); });
    f.velocity = Eigen::Matrix2Xd::NullaryExpr(2, n, [&] { return u(rng); });
    f.hanging_wall_outline = Eigen::Matrix2Xd::NullaryExpr(2, 5, [&] { return u(rng); });
    f.footwall_outline = Eigen::Matrix2Xd::NullaryExpr(2, 4, [&] { return u(rng); });
    f.bond_intact.assign(m, 1);
    d.frames[step] = f;
    d.surface[step] = {{1.5, 2.5, 3.5}, {u(rng), u(rng), u(rng)}, 33.0};
  }
  d.displacement[{132000, 165000}] = Eigen::Matrix2Xd::NullaryExpr(2, n, [&] { return u(rng); });
  d.tip = {{1000, 2000}, {0.025, 0.05}, {u(rng), u(rng)}, {u(rng), u(rng)}};

  const fs::path path = dir.path / "roundtrip.h5";
  tridem::app::write_run_file(path, d);
  REQUIRE(tridem::app::is_run_file(path));
  const RunData back = tridem::app::read_run_file(path);
  require_same_run(d, back);
  CHECK(back.config == d.config);
  CHECK(back.mean_bonds_per_particle == d.mean_bonds_per_particle);
  CHECK(back.seed == d.seed);
  CHECK(back.surface.at(330000).forelimb_dip_deg == 33.0);
  CHECK(same_bits(back.frames.at(330000).footwall_outline, d.frames.at(330000).footwall_outline));
  CHECK(back.tip.slip == d.tip.slip);

  // A foreign or broken file is a clear InputError naming the field, never a crash.
  std::ofstream(dir.path / "foreign.h5") << "plain text";
  CHECK_FALSE(tridem::app::is_run_file(dir.path / "foreign.h5"));
  CHECK_THROWS_WITH(tridem::app::read_run_file(dir.path / "foreign.h5", "--input"),
                    Catch::Contains("--input") && Catch::Contains("foreign.h5"));
  CHECK_THROWS_AS(tridem::app::read_run_file(dir.path / "missing.h5"), std::invalid_argument);
}

TEST_CASE("every shipped scenario is a valid config of its paper run", "[apps][simulate][config]") {
  TempDir dir("scenarios");
  const std::vector<std::tuple<std::string, std::string, std::string>> scenarios = {
      {"standard-30", "dip = 30\n", "breaking-strain = 0.05\n"},
      {"standard-45", "dip = 45\n", "breaking-strain = 0.05\n"},
      {"standard-60", "dip = 60\n", "breaking-strain = 0.05\n"},
      {"standard-80", "dip = 80\n", "breaking-strain = 0.05\n"},
      {"strength-0.01", "dip = 45\n", "breaking-strain = 0.01\n"},
      {"strength-0.025", "dip = 45\n", "breaking-strain = 0.025\n"},
      {"strength-0.10", "dip = 45\n", "breaking-strain = 0.1\n"},
  };
  for (const auto& [name, dip, strain] : scenarios) {
    INFO(name);
    const Result r = run_tridem(dir.path, "simulate --print-config --config '" TRIDEM_SOURCE_DIR
                                          "/data/scenarios/" +
                                              name + ".toml'");
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(r.out.find(dip) != std::string::npos);
    CHECK(r.out.find(strain) != std::string::npos);
    CHECK(r.out.find("steps = 1056000\n") != std::string::npos);
    CHECK(r.out.find("particles = 5925\n") != std::string::npos);
    CHECK(r.out.find("frames = [330000, 660000, 858000, 1056000]\n") != std::string::npos);
    CHECK(r.out.find("windows = [\"132000_165000\", \"660000_693000\"]\n") != std::string::npos);
  }
  CHECK(listing(dir.path).empty());
}

TEST_CASE("docs/run-file.md lists every parameter of the table", "[apps][simulate][config]") {
  // One row per keyed dem::kParamTable row: flag, default as the resolved config writes it, help.
  const std::string doc = slurp(fs::path(TRIDEM_SOURCE_DIR) / "docs/run-file.md");
  std::istringstream defaults(tridem::app::params_toml(tridem::app::ParamInput{}, false));
  int rows = 0;
  for (std::string line; std::getline(defaults, line); ++rows) {
    const std::size_t eq = line.find(" = ");
    REQUIRE(eq != std::string::npos);
    const std::string key = line.substr(0, eq);
    std::string help = tridem::app::param_help(key);
    for (std::size_t at = help.find('|'); at != std::string::npos; at = help.find('|', at + 2))
      help.insert(at, "\\");
    const std::string row = "| `--" + key + "` | `" + line.substr(eq + 3) + "` | " + help + " |\n";
    INFO(row);
    CHECK(doc.find(row) != std::string::npos);
  }
  CHECK(rows > 0);
}

TEST_CASE("the standard assembly keeps its cache file name", "[apps][cache]") {
  // data/assemblies ships this file; the key text (hence the name) must not change.
  CHECK(tridem::app::assembly_file_name(tridem::dem::Params{}) ==
        "assembly-n5925-seed1-7c2c85cbbced3e16.h5");
}

TEST_CASE("the shipped standard assembly equals a fresh deposition", "[.slow][apps][cache]") {
  // Guards data/assemblies against changes of dem/src/assembly.cpp (regenerate: docs/run-file.md).
  const tridem::dem::Params standard;
  const fs::path shipped =
      tridem::app::shipped_assembly_dir() / tridem::app::assembly_file_name(standard);
  INFO(shipped.string());
  REQUIRE(fs::exists(shipped));
  const tridem::app::AssemblyFile stored =
      tridem::app::read_assembly_file(shipped, "shipped assembly");
  const tridem::dem::Assembly fresh = tridem::dem::build_assembly(standard);
  CHECK(stored.key == tridem::app::assembly_cache_key(standard));
  CHECK(same_bits(stored.position, fresh.position));
  CHECK(same_bits(stored.radius, fresh.radius));
  CHECK(stored.width == fresh.width);
  CHECK(stored.thickness == fresh.thickness);
}

TEST_CASE("progress line on a terminal only", "[apps][simulate][progress]") {
  TempDir dir("progress");
  const std::string args = small_run() + " --progress-every 500 -o run.h5";
  REQUIRE(run_tridem(dir.path, args).status == 0);  // settles (and caches) the assembly if needed
  fs::remove(dir.path / "run.h5");
  const Result piped = run_tridem(dir.path, args);  // stderr is a file here: no progress line
  REQUIRE(piped.status == 0);
  CHECK(piped.err.empty());
  CHECK(piped.out.find("wrote run.h5") != std::string::npos);
  fs::remove(dir.path / "run.h5");

  if (std::system("command -v script > /dev/null 2>&1") != 0)
    return;  // util-linux script fakes a terminal
  const std::string inner = "'" TRIDEM_EXE "' " + args;
  const Result tty =
      run_tridem(dir.path, "--version > /dev/null; script -qec \"" + inner + "\" /dev/null");
  // run_tridem prefixes the executable; the command after ';' runs under script's pseudo-terminal.
  INFO(tty.out);
  CHECK(tty.status == 0);
  CHECK(tty.out.find("steps/s") != std::string::npos);
  CHECK(tty.out.find("ETA") != std::string::npos);
  CHECK(tty.out.find("broken bonds") != std::string::npos);
  fs::remove(dir.path / "run.h5");
  const Result quiet =
      run_tridem(dir.path, "--version > /dev/null; script -qec \"" + inner + " -q\" /dev/null");
  CHECK(quiet.out.find("steps/s") == std::string::npos);
}

namespace {

// `tridem bench` of a 300-disc cover for `steps` steps with `extra` flags, its JSON line.
nlohmann::json small_bench(const TempDir& dir, int steps, const std::string& extra) {
  const Result r = run_tridem(dir.path, "bench --particles 300 --cover-thickness 10 --steps " +
                                            std::to_string(steps) + " --json --assembly-cache '" +
                                            cache_dir().string() + "'" + extra);
  INFO(r.err);
  REQUIRE(r.status == 0);
  return nlohmann::json::parse(r.out);
}

}  // namespace

TEST_CASE("bench --tile K times K copies of the assembly and reports its memory", "[apps][bench]") {
  TempDir dir("bench-tile");
  const nlohmann::json a = small_bench(dir, 50, ""), b = small_bench(dir, 50, " --tile 3");
  CHECK(a["particles"] == 300);
  CHECK(a["tile"] == 1);
  CHECK(b["particles"] == 900);
  CHECK(b["tile"] == 3);
  CHECK(b["steps"] == 50);
  CHECK(b["particle_steps_per_s"].get<double>() > 0);
  CHECK(a["peak_resident_mb"].get<double>() > 1.0);
}

TEST_CASE("bench --warmup advances the model untimed and times the steps after it",
          "[apps][bench]") {
  TempDir dir("bench-warmup");
  const nlohmann::json a = small_bench(dir, 60, ""), b = small_bench(dir, 60, " --warmup 400");
  CHECK(a["warmup"] == 0);
  CHECK(b["warmup"] == 400);
  CHECK(b["steps"] == 60);  // the timed steps, not warmup + steps
  CHECK(a["rebuilds"].get<long>() >= 0);
  CHECK(b["rebuilds"].get<long>() >= 0);
  // the settled cover's start-up rebuilds fall in the cold run's first steps, not after 400 steps
  CHECK(b["rebuilds"].get<long>() <= a["rebuilds"].get<long>());
}
