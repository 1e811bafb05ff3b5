// `tridem trishear` end to end through the built binary: CSV/HDF5/figure outputs, the
// --points / --backward round trip, and bad input (exit status 2, one message naming the
// field, the value and the rule, no output left behind).
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "io/csv.hpp"
#include "io/hdf5.hpp"

namespace fs = std::filesystem;

namespace {

struct Run {
  int status;
  std::string err;
};

// A fresh scratch directory per test case.
fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("tridem_trishear_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Run run_tridem(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd =
      std::string(TRIDEM_EXE) + " trishear " + args + " 2> " + err.string() + " > /dev/null";
  const int raw = std::system(cmd.c_str());
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, ss.str()};
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

const std::string kFold = "--dip 30 --ps 1.5 --apex 60 --slip 10 ";

}  // namespace

TEST_CASE("trishear CLI: flat beds to CSV, one row per point in input order", "[apps][trishear]") {
  const fs::path d = scratch("beds");
  const Run r =
      run_tridem(kFold + "--beds 2,4,6 --x-range -50,50 --dx 1 -o " + (d / "out.csv").string(), d);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto t = tridem::app::read_csv(d / "out.csv", {"bed", "x0", "y0", "x", "y"}, "out");
  REQUIRE(t.header == std::vector<std::string>{"bed", "x0", "y0", "x", "y"});
  REQUIRE(t.rows() == 303);
  CHECK(t.column("bed")[0] == 0);
  CHECK(t.column("bed")[302] == 2);
  CHECK(t.column("x0")[0] == -50);
  CHECK(t.column("y0")[101] == 4);
  // Far behind the tip the hanging wall moved by the slip vector (10 cos 30, 10 sin 30).
  CHECK(t.column("x")[0] == Approx(-50 + 10 * std::cos(M_PI / 6)));
  CHECK(t.column("y")[0] == Approx(2 + 5.0));
  // Ahead of the tip the bed is folded: it rose, but by less than the hanging wall's 5.
  CHECK(t.column("y")[100] > 2);
  CHECK(t.column("y")[100] < 7);
}

TEST_CASE("trishear CLI: forward through --points then --backward restores the input",
          "[apps][trishear]") {
  const fs::path d = scratch("roundtrip");
  write(d / "in.csv", "x,y,bed\n-20,3,0\n0.5,1,1\n4,0.2,1\n8,-1,2\n12.25,6,3\n30,-5,4\n");
  const Run f = run_tridem(kFold + "--s 1.5 --tip 1,-1 --points " + (d / "in.csv").string() +
                               " -o " + (d / "fwd.csv").string(),
                           d);
  INFO(f.err);
  REQUIRE(f.status == 0);
  // The forward output (bed,x0,y0,x,y) is itself a valid --points file: x,y are the deformed
  // points.
  const Run b = run_tridem(kFold + "--s 1.5 --tip 1,-1 --backward --points " +
                               (d / "fwd.csv").string() + " -o " + (d / "back.csv").string(),
                           d);
  INFO(b.err);
  REQUIRE(b.status == 0);
  const auto in = tridem::app::read_csv(d / "in.csv", {"x", "y", "bed"}, "in");
  const auto fwd = tridem::app::read_csv(d / "fwd.csv", {"bed", "x0", "y0", "x", "y"}, "fwd");
  const auto back = tridem::app::read_csv(d / "back.csv", {"bed", "x0", "y0", "x", "y"}, "back");
  REQUIRE(back.rows() == in.rows());
  bool some_moved = false;
  for (std::size_t i = 0; i < in.rows(); ++i) {
    CHECK(fwd.column("x0")[i] == in.column("x")[i]);  // written exactly (shortest round-trip text)
    CHECK(back.column("bed")[i] == in.column("bed")[i]);
    CHECK(back.column("x")[i] == Approx(in.column("x")[i]).margin(1e-6));
    CHECK(back.column("y")[i] == Approx(in.column("y")[i]).margin(1e-6));
    some_moved = some_moved || std::abs(fwd.column("x")[i] - in.column("x")[i]) > 0.1;
  }
  CHECK(some_moved);
}

TEST_CASE("trishear CLI: HDF5 output holds the arrays and the parameters", "[apps][trishear]") {
  const fs::path d = scratch("hdf5");
  const Run r = run_tridem(kFold + "--beds 2,4 --x-range -10,10 --dx 2 --increments 50 -o " +
                               (d / "fold.h5").string() + " --plot " + (d / "fold.svg").string(),
                           d);
  INFO(r.err);
  REQUIRE(r.status == 0);
  tridem::app::h5::File f((d / "fold.h5").string(), tridem::app::h5::File::Mode::read);
  CHECK(f.read_int32("bed").size() == 22);
  CHECK(f.read_doubles("x0").size() == 22);
  CHECK(f.read_doubles("y").size() == 22);
  CHECK(f.attr_double("dip_deg") == 30);
  CHECK(f.attr_double("apex_deg") == 60);
  CHECK(f.attr_double("ps") == 1.5);
  CHECK(f.attr_double("slip") == 10);
  CHECK(f.attr_int64("increments") == 50);
  CHECK(f.attr_string("direction") == "forward");
  CHECK(f.attr_double("final_tip_x") == Approx(15 * std::cos(M_PI / 6)));
  CHECK(fs::file_size(d / "fold.svg") > 1000);
  CHECK(entries(d) == 3);  // fold.h5, fold.svg, stderr.txt: no temporaries left
}

TEST_CASE("trishear CLI: figures in PNG and PDF", "[apps][trishear]") {
  const fs::path d = scratch("plots");
  for (const char* ext : {".png", ".pdf"}) {
    const fs::path fig = d / (std::string("fold") + ext);
    const Run r = run_tridem(kFold + "--beds 1,3,5 --x-range -30,30 --dx 0.5 -o " +
                                 (d / "o.csv").string() + " --plot " + fig.string(),
                             d);
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(fs::file_size(fig) > 1000);
  }
}

TEST_CASE("trishear CLI: bad input -> exit 2, one clear message, no output", "[apps][trishear]") {
  const fs::path d = scratch("bad");
  write(d / "nocol.csv", "x,z\n1,2\n");
  write(d / "nan.csv", "x,y\n1,2\n3,abc\n");
  write(d / "empty.csv", "");
  write(d / "ragged.csv", "x,y\n1,2\n3\n");
  write(d / "badbed.csv", "x,y,bed\n1,2,0.5\n");
  const std::string out = (d / "out.csv").string();
  const std::string beds = "--beds 2,4 ";
  struct Bad {
    std::string args, expect;
  };
  const std::vector<Bad> cases = {
      {"--dip 30 --ps 1.5 --apex 0 --slip 10 " + beds + "-o " + out,
       "--apex = 0: must lie in (0, 180)"},
      {"--dip 30 --ps 1.5 --apex 180 --slip 10 " + beds + "-o " + out, "--apex = 180"},
      {"--dip 0 --ps 1.5 --apex 60 --slip 10 " + beds + "-o " + out,
       "--dip = 0: must lie in (0, 90]"},
      {"--dip 90.5 --ps 1.5 --apex 60 --slip 10 " + beds + "-o " + out, "--dip = 90.5"},
      {"--dip 30 --ps -1 --apex 60 --slip 10 " + beds + "-o " + out,
       "--ps = -1: the propagation-to-slip ratio must be >= 0"},
      {"--dip 30 --ps 1.5 --apex 60 --slip inf " + beds + "-o " + out,
       "--slip = inf: must be a finite number"},
      {"--dip 30 --ps nan --apex 60 --slip 1 " + beds + "-o " + out,
       "--ps = nan: must be a finite number"},
      {"--dip 30 --ps 1.5 --apex 60 --slip 10 --s 0 " + beds + "-o " + out, "--s = 0"},
      {kFold + "--increments 0 " + beds + "-o " + out, "--increments = 0: must be at least 1"},
      {kFold + beds + "--dx 0 -o " + out, "--dx = 0: must be > 0"},
      {kFold + beds + "--x-range 5,-5 -o " + out, "--x-range = 5,-5"},
      {kFold + "-o " + out, "give --points FILE or --beds LIST"},
      {kFold + "--points " + (d / "nocol.csv").string() + " -o " + out, "missing column 'y'"},
      {kFold + "--points " + (d / "nan.csv").string() + " -o " + out,
       "line 3, column y: \"abc\" is not a number"},
      {kFold + "--points " + (d / "empty.csv").string() + " -o " + out, "the file is empty"},
      {kFold + "--points " + (d / "ragged.csv").string() + " -o " + out,
       "line 3: has 1 fields, the header has 2"},
      {kFold + "--points " + (d / "badbed.csv").string() + " -o " + out,
       "column bed: must be an integer"},
      {kFold + "--points " + (d / "missing.csv").string() + " -o " + out, "cannot be opened"},
      {kFold + beds + "-o /nonexistent-dir/out.csv",
       "-o = /nonexistent-dir/out.csv: its directory does not exist"},
      {kFold + beds + "-o " + (d / "out.txt").string(), "must end in .csv, .h5 or .hdf5"},
      {kFold + beds + "-o " + out + " --plot " + (d / "fig.jpg").string(),
       "--plot = " + (d / "fig.jpg").string()},
      {kFold + beds + "-o " + out + " --plot /nonexistent-dir/f.png",
       "--plot = /nonexistent-dir/f.png"},
  };
  write(d / "stderr.txt", "");
  const std::size_t before = entries(d);
  for (const auto& c : cases) {
    const Run r = run_tridem(c.args, d);
    INFO("args: " << c.args << "\nstderr: " << r.err);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains(c.expect));
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);  // one message
    CHECK_FALSE(fs::exists(out));
    CHECK(entries(d) == before);  // nothing written, not even a temporary
  }
  // An unreadable output directory (skipped when running as root, which may write anywhere).
  if (::geteuid() != 0) {
    const fs::path ro = d / "ro";
    fs::create_directory(ro);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
    const Run r = run_tridem(kFold + beds + "-o " + (ro / "x.csv").string(), d);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains("not writable"));
    fs::permissions(ro, fs::perms::owner_all);
  }
}
