// Bad input to every subcommand (issue 12 part 3): NaN, inf, huge and empty values, wrong
// columns, non-numeric cells, missing groups, damaged files, a checkpoint of another config,
// unwritable folders, two sweeps on one folder. The rule for each: exit status 2, one line
// naming the field, the value and the rule, no crash, no hang (a time limit), and no file left
// behind (the folder's listing, names and sizes, is unchanged).
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "io/run_file.hpp"
#include "io/run_reader.hpp"
#include "simulate_test_util.hpp"

namespace fs = std::filesystem;
using tridem_test::slurp;
using tridem_test::TempDir;

namespace {

struct Result {
  int status;
  std::string err;
};

// `tridem <args>` in `dir`, killed after two minutes (status 124: a hang).
Result run(const fs::path& dir, const std::string& args) {
  const fs::path err = dir.parent_path() / (dir.filename().string() + ".stderr");
  const std::string cmd = "cd '" + dir.string() + "' && timeout 120 '" TRIDEM_EXE "' " + args +
                          " > /dev/null 2> '" + err.string() + "' < /dev/null";
  const int raw = std::system(cmd.c_str());
  Result r{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(err)};
  fs::remove(err);
  return r;
}

// Every file below `dir` with its size.
std::map<std::string, std::uintmax_t> listing(const fs::path& dir) {
  std::map<std::string, std::uintmax_t> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    out[fs::relative(e.path(), dir).string()] = e.is_regular_file() ? e.file_size() : 0;
  return out;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

struct Bad {
  std::string command;  // arguments after `tridem`; the subcommand comes first
  std::string expect;   // part of the one-line message
};

const std::string kTiny =
    "--particles 300 --cover-thickness 10 --steps 4000 --slip-per-step 1e-3 "
    "--frames 1000,2000,4000 --windows 1000_2000 --tip-every 250 -q";
const std::string kSweep =
    "sweep --dip 45 --set particles=300 --set cover-thickness=10 --set steps=4000 "
    "--set slip-per-step=1e-3 --set tip-every=250 --set 'frames=[1000,2000,4000]' "
    "--set 'windows=[\"1000_2000\"]' --no-fit --jobs 1 --threads 1 -q";

// The inputs: good files to break, and broken ones.
void make_inputs(const fs::path& d, const fs::path& cache) {
  const std::string cache_flag = " --assembly-cache '" + cache.string() + "'";
  REQUIRE(run(d, "simulate " + kTiny + cache_flag +
                     " --checkpoint-every 2000 --keep-checkpoint -o run.h5")
              .status == 0);
  REQUIRE(run(d,
              "trishear --dip 45 --ps 2 --apex 60 --slip 5 --tip 0,0 --beds 4,8 --x-range -20,20 "
              "--dx 1 -o fold.csv")
              .status == 0);
  const std::string run_bytes = slurp(d / "run.h5");
  write(d / "truncated.h5", run_bytes.substr(0, run_bytes.size() / 2));
  write(d / "nan.csv", "x0,y0,x,y\n0,0,1,1\n1,0,nan,1\n");
  write(d / "inf.csv", "x0,y0,x,y\n0,0,1,1\n1,0,inf,1\n");
  write(d / "huge.csv", "x0,y0,x,y\n0,0,1,1\n1e308,0,1,1\n");
  write(d / "text.csv", "x0,y0,x,y\n0,0,1,1\n1,0,abc,1\n");
  write(d / "cols.csv", "x0,y0,x\n0,0,1\n");
  write(d / "header.csv", "x0,y0,x,y\n");
  write(d / "empty.csv", "");
  write(d / "samex.csv", "x0,y0,x,y\n3,0,1,1\n3,1,2,2\n");
  write(d / "tnan.csv", "bed,x,y\n0,1,nan\n");
  write(d / "tbed.csv", "bed,x,y\n0.5,1,2\n0,2,2\n");
  write(d / "thuge.csv", "bed,x,y\n0,1,2\n0,2,1e300\n");
  write(d / "tcols.csv", "bed,x\n0,1\n");
  write(d / "syntax.toml", "dip = [30, 60\n");
  write(d / "dup.toml", "dip = [30]\ndip = [40]\n");
  write(d / "type.toml", "[vary]\ndip = \"steep\"\n");
  write(d / "unknown.toml", "colour = 3\n");
  write(d / "layer.toml",
        "[[layer]]\nthickness = 10\nbreaking_strain = 0.1\n[[layer]]\nthickness = "
        "10\nbreaking_strain = -1\n");
  write(d / "layerkey.toml", "[[layer]]\nthickness = 10\nbreaking_strain = 0.1\ncolour = 3\n");
  fs::create_directory(d / "nocase");
}

std::vector<Bad> cases(const fs::path& cache) {
  const std::string cache_flag = "--assembly-cache '" + cache.string() + "' ";
  const std::string sim =
      "simulate --particles 300 --cover-thickness 10 --steps 100 -q " + cache_flag;
  const std::string resume = "simulate " + kTiny + " --checkpoint-every 2000 " + cache_flag;
  return {
      // simulate
      {sim + "--gravity 1e308 -o s.h5", "--gravity = 1e+308: the cover would compact by inf %"},
      {sim + "--gravity 10 -o s.h5", "--gravity = 10: the cover would compact by 488 %"},
      {"simulate --particles 300 --cover-thickness 500 --steps 100 -q " + cache_flag + "-o s.h5",
       "--cover-thickness = 500: must be <= 89.94: 300 discs fill no thicker"},
      {"simulate --particles 1e9 -o s.h5", "--particles = 1e9: must be an integer"},
      {"simulate --particles 100000000 -o s.h5", "--particles = 100000000: must be <= 1e+07"},
      {sim + "--slip-per-step 1 -o s.h5", "--slip-per-step = 1: must lie in [0, 0.05]"},
      {sim + "--dt inf -o s.h5", "--dt = inf: must be a finite number"},
      {sim + "--dt 10 -o s.h5", "--dt = 10: unstable"},
      {sim + "--seed -1 -o s.h5", "--seed = -1: must be an integer >= 0"},
      {sim + "--steps '' -o s.h5", "--steps = \"\": must not be empty"},
      {sim + "--density nan -o s.h5", "--density = nan: must be a finite number"},
      {sim + "--equilibrium loose -o s.h5",
       "--equilibrium = loose: must be one of contact, radii, settled"},
      {sim + "--config syntax.toml -o s.h5", "syntax.toml:1:15: not valid TOML"},
      {sim + "--config dup.toml -o s.h5", "dup.toml:2:7: not valid TOML"},
      {sim + "--config missing.toml -o s.h5", "--config: File does not exist: missing.toml"},
      {sim + "--config layer.toml -o s.h5",
       "layer.toml:6:19: layer[1].breaking_strain = -1: must be > 0"},
      {sim + "--config layerkey.toml -o s.h5",
       "layerkey.toml:4:1: layer[0].colour = 3: unknown key (a layer takes"},
      {sim + "--interface-breaking-strain 0.01 -o s.h5",
       "--interface-breaking-strain = 0.01: needs [[layer]] tables"},
      {sim + "-o /no-such-dir/s.h5", "-o = /no-such-dir/s.h5: its directory does not exist"},
      {sim + "--threads 0 -o s.h5", "--threads = 0: must be >= 1"},
      {sim + "--checkpoint-every -5 -o s.h5", "--checkpoint-every = -5: must be >= 0"},
      {sim + "--frames 1e9 -o s.h5", "--frames = 1e9: must be an integer"},
      {sim + "--tip-every 0 -o s.h5", "--tip-every = 0: must be > 0"},
      {sim + "--growth-rate -1 -o s.h5", "--growth-rate = -1: must be >= 0"},
      {sim + "--growth-rate 0.5 --growth-layer 0 -o s.h5", "--growth-layer = 0: must be > 0"},
      {sim + "--growth-layer -2 -o s.h5", "--growth-layer = -2: must be > 0"},
      {sim + "--growth-rate 0.5 --growth-settle-steps -1 -o s.h5",
       "--growth-settle-steps = -1: must be >= 0"},
      {resume + "--resume --checkpoint run.h5 -o s.h5",
       "--resume = run.h5: not a usable tridem checkpoint: group /checkpoint is missing"},
      {resume + "--dip 50 --resume --checkpoint run.h5.ckpt -o s.h5",
       "--resume = run.h5.ckpt: checkpoint was written for another configuration"},
      {resume + "--resume --checkpoint truncated.h5 -o s.h5", "--resume = truncated.h5: "},
      // fit: pairs
      {"fit --pairs nan.csv",
       "--pairs = nan.csv: line 3, column x: \"nan\" is not a finite number"},
      {"fit --pairs inf.csv",
       "--pairs = inf.csv: line 3, column x: \"inf\" is not a finite number"},
      {"fit --pairs huge.csv",
       "--pairs = huge.csv: line 3, column x0: 1e+308 must lie within +-1e+06 length units"},
      {"fit --pairs text.csv", "--pairs = text.csv: line 3, column x: \"abc\" is not a number"},
      {"fit --pairs cols.csv", "--pairs = cols.csv: line 1: missing column 'y'"},
      {"fit --pairs header.csv", "--pairs = header.csv: the file has no data rows"},
      {"fit --pairs empty.csv", "--pairs = empty.csv: the file is empty"},
      {"fit --pairs samex.csv", "--pairs = samex.csv: every point has the same x0"},
      {"fit --pairs missing.csv", "--pairs = missing.csv: cannot be opened for reading"},
      {"fit --pairs fold.csv --dip nan", "--dip = nan: must lie in (0, 90] degrees"},
      {"fit --pairs fold.csv --s inf", "--s = inf: concentration factor must be > 0"},
      {"fit --pairs fold.csv --fix ps=1e308", "--fix ps = 1e308: must lie within +-1e6"},
      {"fit --pairs fold.csv --bounds ps=5:1",
       "--bounds = ps=5:1: lower bound must be below the upper bound"},
      {"fit --pairs fold.csv --free nothing", "--free = nothing: unknown parameter"},
      {"fit --pairs fold.csv --evaluations 1e9", "--evaluations = 1e9: must be an integer"},
      {"fit --pairs fold.csv --increments 100000", "--increments = 100000: must lie in [1, 10000]"},
      {"fit --pairs fold.csv --robust huber:-1",
       "--robust = huber:-1: the scale must be a finite number > 0"},
      {"fit --pairs fold.csv --robust rubber:1", "--robust = rubber:1: expected none or"},
      {"fit --pairs fold.csv --robust ''", "--robust = \"\": must not be empty"},
      {"fit --pairs fold.csv --map 0x5", "--map = 0x5: grid sizes must be integers in [2, 1000]"},
      {"fit --pairs fold.csv -o out.txt", "-o = out.txt: must end in .json, .h5 or .hdf5"},
      {"fit --pairs fold.csv -o /no-such-dir/fit.json",
       "-o = /no-such-dir/fit.json: its directory does not exist"},
      {"fit --pairs fold.csv --plot out.jpg",
       "--plot = out.jpg: a figure must end in .png, .svg or .pdf"},
      // fit: traces
      {"fit --traces tnan.csv",
       "--traces = tnan.csv: line 2, column y: \"nan\" is not a finite number"},
      {"fit --traces tbed.csv", "--traces = tbed.csv: line 2: column bed must hold integers"},
      {"fit --traces thuge.csv",
       "--traces = thuge.csv: line 3, column y: 1e+300 must lie within +-1e+06 length units"},
      {"fit --traces tcols.csv", "--traces = tcols.csv: line 1: missing column 'y'"},
      {"fit --traces fold.csv --bed-elevations 0=abc",
       "--bed-elevations 0 = abc: must be a finite number"},
      {"fit --traces fold.csv --bed-elevations 7=4",
       "--bed-elevations = 7: no trace in fold.csv has this bed id"},
      {"fit --traces fold.csv --bed-elevations 0=1e300",
       "--bed-elevations 0 = 1e300: must lie within +-1e6 length units"},
      // fit: run file
      {"fit run.h5 --frame 1234 --no-store",
       "--frame = 1234: no such frame in run.h5 (frames: 1000, 2000, 4000)"},
      {"fit run.h5 --frame abc --no-store", "--frame = abc: must be a step number >= 0"},
      {"fit run.h5 --frame -5 --no-store", "--frame = -5: must be a step number >= 0"},
      {"fit fold.csv", "RUN = fold.csv: not a readable HDF5 file (truncated or another format)"},
      {"fit truncated.h5 --no-store", "RUN = truncated.h5: "},
      {"fit nothing.h5", "RUN = nothing.h5: file does not exist"},
      {"fit", "input = (none): give exactly one of RUN.h5, --pairs f.csv, --traces f.csv"},
      // fit: velocity
      {"fit run.h5 --velocity 1000_3000 --no-store",
       "--velocity = 1000_3000: no such displacement window in run.h5"},
      {"fit run.h5 --velocity abc --no-store", "--velocity = abc: expected a window a_b"},
      {"fit run.h5 --velocity 2000_1000 --no-store",
       "--velocity = 2000_1000: no such displacement window"},
      // plot
      {"plot run.h5 --frame 1234 -o p.png", "--frame = 1234: must be a stored frame step or last"},
      {"plot run.h5 --frame abc -o p.png", "--frame = abc: must be a stored frame step or last"},
      {"plot run.h5 -o p.gif", "-o = p.gif: a figure must end in .png, .svg or .pdf"},
      {"plot fold.csv -o p.png", "input = fold.csv: not a file tridem can plot"},
      {"plot empty.csv -o p.png", "input = empty.csv: not a file tridem can plot"},
      {"plot truncated.h5 -o p.png", "input = truncated.h5: not a file tridem can plot"},
      {"plot missing.h5 -o p.png", "input = missing.h5: file does not exist"},
      {"plot run.h5 --figure nonsense -o p.png",
       "--figure = nonsense: must be one of auto, frames, vectors, fit, misfit"},
      {"plot run.h5 --figure vectors --window 5_6 -o p.png",
       "--window = 5_6: not a stored displacement window"},
      {"plot run.h5 --figure fit -o p.png", "--fit = (none): no fit found"},
      {"plot run.h5 --figure fit --fit missing.json -o p.png",
       "--fit = missing.json: fit JSON file does not exist"},
      {"plot run.h5 -o /no-such-dir/p.png",
       "-o = /no-such-dir/p.png: its directory does not exist"},
      // sweep
      {"sweep --study syntax.toml -o sw", "syntax.toml:1:15: not valid TOML"},
      {"sweep --study dup.toml -o sw", "dup.toml:2:7: not valid TOML"},
      {"sweep --study type.toml -o sw", "type.toml:2:7: dip = \"steep\": must be a number"},
      {"sweep --study unknown.toml -o sw", "unknown.toml:1:1: config key = colour: unknown key"},
      {"sweep --study missing.toml -o sw", "--study = missing.toml: cannot read the study file"},
      {"sweep --dip 30,95 -o sw", "--dip = 95"},
      {"sweep --vary dip -o sw", "--vary = dip: expected key=v1,v2,..."},
      {"sweep --dip 30 --jobs -1 -o sw", "--jobs = -1: must be >= 1"},
      {"sweep --dip 30 --zone-threshold nan -o sw", "--zone-threshold = nan: must be > 0"},
      {"sweep --dip 30 --set particles=1e9 -o sw", "--particles = 1000000000: must be <= 1e+07"},
      {"sweep --dip 30 -o /no-such-dir/sw", "-o = /no-such-dir/sw: its directory does not exist"},
      {"sweep --dip 30 -o /proc/sw",
       "-o = /proc/sw: cannot create the sweep folder"},  // unwritable, even by root
      {"sweep --dip 30 -o fold.csv", "-o = fold.csv: cannot create the sweep folder"},
      {"sweep --tables-only -o missing-folder", "-o = missing-folder: not a sweep folder"},
      // trishear: finite but absurd values
      {"trishear --dip 45 --ps 2 --apex 60 --slip 1e308 --beds 4 -o t.csv",
       "--slip = 1e+308: must lie within +-1e+06 length units"},
      {"trishear --dip 45 --ps 2 --apex 60 --slip 5 --tip 1e308,0 --beds 4 -o t.csv",
       "--tip = 1e+308,0: must lie within"},
      {"trishear --dip 45 --ps 2 --apex 60 --slip 5 --beds 1e300 -o t.csv",
       "--beds = 1e+300: must lie within"},
      {"trishear --dip 45 --ps 2 --apex 60 --slip 5 --beds 4 --x-range -1e308,1e308 -o t.csv",
       "--x-range = -1e+308,1e+308"},
      {"trishear --dip 45 --ps 2 --apex 60 --slip 5 --beds 4 --x-range -100,100 --dx 1e-9 -o t.csv",
       "--dx = 1e-09: gives more than 1e7 points per bed"},
      {"trishear --dip 45 --ps 1e300 --apex 60 --slip 5 --beds 4 -o t.csv",
       "--ps = 1e+300: p/s x |--slip|"},
      {"trishear --dip 45 --ps 2 --apex 60 --slip 5 --s 1e300 --beds 4 -o t.csv",
       "--s = 1e+300: the concentration factor must be <= 1e6"},
      {"trishear --dip 45 --ps 2 --apex 60 --slip 5 --increments 1000000 --beds 4 -o t.csv",
       "--increments = 1000000: must be at most 10000"},
      // bench
      {"bench --particles 0", "--particles = 0: must be > 0"},
      {"bench --steps -1", "--steps = -1: must be > 0"},
      {"bench --dip 95", "--dip = 95: must lie in (0, 90) degrees"},
      {"bench --threads 0", "--threads = 0: must be > 0"},
      {"bench --cover-thickness 1e308", "--cover-thickness = 1e+308: must be <= 1776"},
      {"bench --tile 0", "--tile = 0: must be in [1, 1024]"},
      {"bench --tile 2000", "--tile = 2000: must be in [1, 1024]"},
      {"bench --tile 2 --stats", "--tile = 2: cannot be combined with --stats"},
      {"bench --warmup -5", "--warmup = -5: must be >= 0"},
      {"bench --warmup 9223372036854775807",
       "--warmup = 9223372036854775807: must leave warmup + steps representable"},
      {"bench --gravity 10", "--gravity = 10: the cover would compact by"},
      {"bench --particles 300 --dt nan", "--dt = nan: must be a finite number"},
      // report
      {"report nocase -o r.html", "STUDY_FOLDER = nocase: holds no case"},
      {"report missing-dir -o r.html",
       "STUDY_FOLDER = missing-dir: not a sweep folder (no such directory)"},
      {"report nocase -o r.txt", "-o = r.txt: the report must end in .html or .htm"},
      {"report nocase -o /no-such-dir/r.html",
       "-o = /no-such-dir/r.html: its directory does not exist"},
  };
}

std::string subcommand(const std::string& command) {
  return command.substr(0, command.find(' '));
}

}  // namespace

TEST_CASE(
    "bad input to every subcommand: exit 2, one line naming field, value and rule, nothing left",
    "[apps][input]") {
  TempDir dir("bad-input-all"), cache("bad-input-cache");
  make_inputs(dir.path, cache.path);
  const auto before = listing(dir.path);
  std::map<std::string, int> by_subcommand;
  for (const Bad& c : cases(cache.path)) {
    const Result r = run(dir.path, c.command);
    INFO("tridem " << c.command << "\nstderr: " << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(c.expect) != std::string::npos);
    CHECK(r.err.rfind("tridem: error: ", 0) == 0);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(listing(dir.path) == before);
    ++by_subcommand[subcommand(c.command)];
  }
  CHECK_FALSE(fs::exists("/no-such-dir"));
  int total = 0;
  std::cout << "bad-input cases by subcommand:";
  for (const auto& [name, n] : by_subcommand) {
    std::cout << ' ' << name << ' ' << n;
    total += n;
  }
  std::cout << " (" << total << " in all)\n";
  CHECK(by_subcommand.size() == 7);
  CHECK(total >= 60);
}

TEST_CASE("bad input to sweep and report: a busy folder, a damaged run file",
          "[apps][input][sweep]") {
  TempDir dir("bad-input-sweep"), cache("bad-input-sweep-cache");
  const std::string sweep =
      kSweep + " --set 'assembly-cache=\"" + cache.path.string() + "\"' -o study";
  REQUIRE(run(dir.path, sweep).status == 0);

  // Two sweeps on one folder: the second refuses before it writes anything. A child holding the
  // case's lock stands for the running sweep.
  const auto finished = listing(dir.path);
  const std::string hold =
      "flock '" + (dir.path / "study/dip=45/.lock").string() + "' sleep 30 & holder=$!; ";
  const std::string cmd = "cd '" + dir.path.string() + "' && { " + hold +
                          "sleep 0.5; timeout 120 '" TRIDEM_EXE "' " + sweep +
                          " 2> busy.stderr; echo $? > busy.status; kill $holder; wait; }";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string err = slurp(dir.path / "busy.stderr");
  INFO(err);
  CHECK(slurp(dir.path / "busy.status") == "2\n");
  CHECK(err.find(
            "-o = study: another sweep is running in this folder (it holds study/dip=45/.lock)") !=
        std::string::npos);
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  fs::remove(dir.path / "busy.stderr");
  fs::remove(dir.path / "busy.status");
  CHECK(listing(dir.path) == finished);

  // A damaged run file in a finished case (a byte flipped in a dataset the report reads: the
  // header or a frame it draws, found by reading them as it does): the report refuses it, naming
  // the case and the dataset, and writes no page.
  const fs::path case_run = dir.path / "study/dip=45/run.h5";
  const std::string good = slurp(case_run);
  std::string where;
  for (std::size_t at = good.size() / 2; at < good.size() && where.empty(); at += 97) {
    std::string bad = good;
    bad[at] = static_cast<char>(bad[at] ^ 0x5a);
    write(case_run, bad);
    try {
      const tridem::app::RunReader reader(case_run);
      (void)reader.load(reader.frame_steps(), tridem::app::kDrawnFrameParts, reader.windows());
    } catch (const tridem::app::InputError& e) {
      const std::string what = e.what();
      if (const auto d = what.find("damaged file: /"); d != std::string::npos)
        where = what.substr(d);
    }
  }
  REQUIRE_FALSE(where.empty());
  const auto damaged = listing(dir.path);
  const Result report = run(dir.path, "report study -o report.html");
  INFO(report.err);
  CHECK(report.status == 2);
  CHECK(report.err.find("case dip=45 = study/dip=45/run.h5: " + where) != std::string::npos);
  CHECK(std::count(report.err.begin(), report.err.end(), '\n') == 1);
  CHECK(listing(dir.path) == damaged);
}
