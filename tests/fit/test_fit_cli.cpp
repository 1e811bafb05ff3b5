// `tridem fit` end to end: correspondences CSV, a small run file written with the documented
// layout (frame and displacement-window modes, /fit/<frame> stored without touching the run's
// data), and bad input: one clear message, exit status 2, nothing written.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <trishear/trishear.hpp>

#include "io/hdf5.hpp"
#include "io/run_file.hpp"

namespace fs = std::filesystem;
using tridem::app::RunData;

namespace {

double deg(double d) {
  return d * std::numbers::pi / 180.0;
}

struct Scratch {
  fs::path dir;
  Scratch() {
    dir = fs::temp_directory_path() /
          ("tridem_fit_cli_" + std::to_string(::getpid()) + "_" + std::to_string(std::rand()));
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
  [[nodiscard]] std::string path(const std::string& name) const { return (dir / name).string(); }
};

struct Run {
  int status;
  std::string out, err;
};

Run run_fit(const std::string& args, const Scratch& s) {
  const std::string out = s.path("stdout.txt"), err = s.path("stderr.txt");
  const std::string cmd =
      std::string("OMP_NUM_THREADS=1 ") + TRIDEM_EXE + " fit " + args + " >" + out + " 2>" + err;
  const int raw = std::system(cmd.c_str());
  auto slurp = [](const std::string& p) {
    std::ifstream f(p);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  };
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out), slurp(err)};
}

const tridem::trishear::Params<double> kTruth{deg(45), deg(60), 2.0, 1.0, 0.0, 0.0};

void write_pairs_csv(const std::string& path) {
  const auto beds = tridem::trishear::flat_beds({2, 6, 10, 14}, -30, 30, 2.0);
  const Eigen::Matrix2Xd x =
      tridem::trishear::forward(kTruth, 20.0, beds.xy, tridem::trishear::Integration{400});
  std::ofstream f(path);
  f.precision(17);
  f << "x0,y0,x,y\n";
  for (Eigen::Index k = 0; k < x.cols(); ++k)
    f << beds.xy(0, k) << ',' << beds.xy(1, k) << ',' << x(0, k) << ',' << x(1, k) << '\n';
}

// A run whose "DEM" is the trishear model itself: free cover discs on flat beds, two welded
// basement discs, frame 800 at slip 20 (slip_per_step 0.025), a displacement window 400_440.
RunData synthetic_run(bool with_frames) {
  RunData d;
  d.config = "# synthetic run for tests/fit";
  d.fault_dip_deg = 45;
  d.slip_per_step = 0.025;
  d.tip_x = 0;
  d.tip_y = 0;
  d.basement_top_y = 0;
  d.width = 60;
  d.steps = 800;
  d.complete = true;
  const auto beds = tridem::trishear::flat_beds({2, 6, 10, 14, 18, 22}, -30, 30, 2.0);
  const Eigen::Index n = beds.xy.cols() + 2;
  d.particles = n;
  d.initial_position.resize(2, n);
  d.initial_position.leftCols(beds.xy.cols()) = beds.xy;
  d.initial_position.col(n - 2) << -10, -1;
  d.initial_position.col(n - 1) << 10, -1;
  d.radius = Eigen::VectorXd::Constant(n, 0.5);
  d.mass = Eigen::VectorXd::Constant(n, 1.0);
  d.kind.assign(static_cast<std::size_t>(n), 0);
  d.kind[static_cast<std::size_t>(n - 2)] = 2;
  d.kind[static_cast<std::size_t>(n - 1)] = 1;
  d.bed.assign(static_cast<std::size_t>(n), 0);
  if (with_frames) {
    tridem::app::RunFrame f;
    f.step = 800;
    f.slip = 20;
    f.time = 800;
    // Welded discs are put far off so that including them would spoil the fit.
    f.position = d.initial_position;
    f.position.leftCols(beds.xy.cols()) =
        tridem::trishear::forward(kTruth, 20.0, beds.xy, tridem::trishear::Integration{400});
    f.position.col(n - 2) << 100, 100;
    f.velocity = Eigen::Matrix2Xd::Zero(2, n);
    d.frames.emplace(800, f);
    tridem::app::RunFrame mid = f;
    mid.step = 400;
    mid.slip = 10;
    mid.position = tridem::trishear::forward(kTruth, 10.0, d.initial_position,
                                             tridem::trishear::Integration{400});
    d.frames.emplace(400, mid);
    // Window 400_440: slip 10 -> 11; the tip is then at ps * 10 along the fault.
    const Eigen::Matrix2Xd a = tridem::trishear::forward(kTruth, 10.0, d.initial_position,
                                                         tridem::trishear::Integration{400});
    const Eigen::Matrix2Xd b = tridem::trishear::forward(kTruth, 11.0, d.initial_position,
                                                         tridem::trishear::Integration{400});
    d.displacement[{400, 440}] = b - a;
  }
  return d;
}

}  // namespace

TEST_CASE("tridem fit --pairs recovers the parameters and writes JSON", "[fit][cli]") {
  Scratch s;
  write_pairs_csv(s.path("pairs.csv"));
  const Run r =
      run_fit("--pairs " + s.path("pairs.csv") + " --map 5x5 --json -o " + s.path("fit.json"), s);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["ps"].get<double>() == Approx(2.0).epsilon(0.02));
  CHECK(j["apex_deg"].get<double>() == Approx(60.0).epsilon(0.02));
  CHECK(j["slip"].get<double>() == Approx(20.0).epsilon(0.01));
  CHECK(j["fault_deg"].get<double>() == Approx(45.0));
  for (const char* key : {"tip_x", "tip_y", "s", "rms", "n_obs", "evaluations", "seconds"})
    CHECK(j.contains(key));
  CHECK(j["sigma"].contains("ps"));
  CHECK(j["misfit_map"]["rms"].size() == 5);
  const auto file = nlohmann::json::parse(std::ifstream(s.path("fit.json")));
  CHECK(file["ps"] == j["ps"]);
  CHECK(j["at_bound"].empty());
  // A box that excludes the truth (p/s 2) leaves p/s on its bound, and the output says so.
  const Run b = run_fit("--pairs " + s.path("pairs.csv") +
                            " --map 0 --json --bounds ps=0:1,tip_x=-0.5:0.5,tip_y=-0.5:0.5",
                        s);
  REQUIRE(b.status == 0);
  INFO(b.out);
  const auto bj = nlohmann::json::parse(b.out)["at_bound"];
  CHECK(std::find(bj.begin(), bj.end(), "ps") != bj.end());
  const Run bt = run_fit(
      "--pairs " + s.path("pairs.csv") + " --map 0 --bounds ps=0:1,tip_x=-0.5:0.5,tip_y=-0.5:0.5",
      s);
  CHECK(bt.out.find("ps sits on its bound") != std::string::npos);
  // HDF5 output: group /fit with the same scalars and the misfit map.
  const Run h = run_fit("--pairs " + s.path("pairs.csv") + " --map 4x3 -o " + s.path("fit.h5"), s);
  REQUIRE(h.status == 0);
  CHECK(h.out.find("apex_deg") != std::string::npos);  // the summary table
  tridem::app::h5::File f(s.path("fit.h5"), tridem::app::h5::File::Mode::read);
  const auto g = f.open_group("fit");
  CHECK(g.attr_double("ps") == Approx(2.0).epsilon(0.02));
  CHECK(g.shape("misfit_map/rms") == std::vector<std::size_t>{4, 3});
  // Figures: data with the best-fit model, and the misfit map.
  const Run p = run_fit("--pairs " + s.path("pairs.csv") + " --map 4x4 --plot " +
                            s.path("fit.png") + " --plot-map " + s.path("map.svg"),
                        s);
  INFO(p.err);
  REQUIRE(p.status == 0);
  CHECK(fs::file_size(s.path("fit.png")) > 1000);
  CHECK(fs::file_size(s.path("map.svg")) > 1000);
}

TEST_CASE("tridem fit --bootstrap 20 --json writes minima, ambiguous and the bootstrap",
          "[fit][cli][bootstrap]") {
  Scratch s;
  write_pairs_csv(s.path("pairs.csv"));
  const Run r = run_fit("--pairs " + s.path("pairs.csv") +
                            " --map 5x5 --profile-ps 5 --bootstrap 20 --bootstrap-seed 3 --json",
                        s);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["minima"].size() >= 1);
  for (const char* key : {"ps", "apex_deg", "tip_x", "tip_y", "slip", "rms", "converged"})
    CHECK(j["minima"][0].contains(key));
  CHECK(j["minima"][0]["ps"] == j["ps"]);
  CHECK(j["ambiguous"].is_boolean());
  CHECK(j.contains("second_minimum_rms_ratio"));
  CHECK(j["map_restarted"].is_boolean());
  CHECK(j["map_improved"].is_boolean());
  const auto& b = j["bootstrap"];
  CHECK(b["resamples"] == 20);
  CHECK(b["method"] == "linearized");
  CHECK(b["seed"] == 3);
  CHECK(b["groups"].get<int>() > 0);
  CHECK(b["ps_samples"].size() == 20);
  CHECK(b["basin_fraction"].size() == j["minima"].size());
  for (const char* p : {"ps", "apex_deg", "slip"}) {
    INFO(p);
    CHECK(b[p]["ci68"].size() == 2);
    CHECK(b[p]["ci95"].size() == 2);
    CHECK(b[p]["ci95"][0].get<double>() <= b[p]["median"].get<double>());
    CHECK(b[p]["median"].get<double>() <= b[p]["ci95"][1].get<double>());
  }
  // Without --bootstrap there is no bootstrap object.
  const Run plain = run_fit("--pairs " + s.path("pairs.csv") + " --map 0 --json", s);
  REQUIRE(plain.status == 0);
  CHECK(!nlohmann::json::parse(plain.out).contains("bootstrap"));
}

TEST_CASE("tridem fit RUN.h5: free discs of the last frame, /fit/<frame> added safely",
          "[fit][cli][run]") {
  Scratch s;
  const std::string run = s.path("run.h5");
  tridem::app::write_run_file(run, synthetic_run(true));
  const Run r = run_fit(run + " --json --map 0", s);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["ps"].get<double>() == Approx(2.0).epsilon(0.02));
  CHECK(j["apex_deg"].get<double>() == Approx(60.0).epsilon(0.02));
  CHECK(j["n_obs"].get<int>() ==
        static_cast<int>(synthetic_run(false).initial_position.cols()) - 2);
  const RunData back = tridem::app::read_run_file(run);
  const RunData orig = synthetic_run(true);
  CHECK(back.initial_position == orig.initial_position);
  CHECK(back.frames.at(800).position == orig.frames.at(800).position);
  {  // closed before the next fit: the record is stored in the run file in place, and HDF5
     // locks a file another program holds open
    tridem::app::h5::File f(run, tridem::app::h5::File::Mode::read);
    REQUIRE(f.exists("fit/800"));
    CHECK(f.open_group("fit/800").attr_double("ps") == Approx(2.0).epsilon(0.02));
  }
  // Fitting again replaces the group.
  REQUIRE(run_fit(run + " --frame 800 --map 0 --fix slip=20", s).status == 0);
}

TEST_CASE("tridem fit RUN.h5 --frame all: the frames fitted together, with a p/s profile",
          "[fit][cli][run][frames]") {
  Scratch s;
  const std::string run = s.path("run.h5");
  tridem::app::write_run_file(run, synthetic_run(true));
  const Run r = run_fit(run + " --frame all --profile-ps 6 --json --map 0", s);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  const int discs = static_cast<int>(synthetic_run(false).initial_position.cols()) - 2;
  CHECK(j["n_obs"].get<int>() == 2 * discs);
  CHECK(j["frames"] == nlohmann::json({400, 800}));
  CHECK(j["frame"].get<long>() == 800);
  CHECK(j["ps"].get<double>() == Approx(2.0).epsilon(0.02));
  CHECK(j["apex_deg"].get<double>() == Approx(60.0).epsilon(0.02));
  CHECK(j["slip"].get<double>() == Approx(20.0).epsilon(0.01));  // the last frame's slip
  const auto& prof = j["ps_profile"];
  REQUIRE(prof["ps"].size() == 6);  // 0, 1, ..., 5
  const std::vector<double> rms = prof["rms"].get<std::vector<double>>();
  CHECK(std::min_element(rms.begin(), rms.end()) - rms.begin() == 2);
  CHECK(rms[2] < 0.01);
  CHECK(prof["refitted"][2]["tip_x"].get<double>() == Approx(0.0).margin(0.1));
  tridem::app::h5::File f(run, tridem::app::h5::File::Mode::read);
  REQUIRE(f.exists("fit/frames_400_800"));
  const auto g = f.open_group("fit/frames_400_800");
  CHECK(g.attr_double("ps") == Approx(2.0).epsilon(0.02));
  CHECK(g.shape("ps_profile/rms") == std::vector<std::size_t>{6});
  // A comma list selects the same frames.
  const Run list = run_fit(run + " --frame 400,last --json --map 0 --no-store", s);
  REQUIRE(list.status == 0);
  CHECK(nlohmann::json::parse(list.out)["n_obs"].get<int>() == 2 * discs);
}

TEST_CASE(
    "tridem fit RUN.h5: tip held at the basement corner, convergence reported, --ps-min, fault "
    "free",
    "[fit][cli][run]") {
  Scratch s;
  const std::string run = s.path("run.h5");
  tridem::app::write_run_file(run, synthetic_run(true));
  const Run r = run_fit(run + " --json --map 0 --no-store", s);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["free"] == nlohmann::json({"ps", "apex", "slip"}));  // the tip is the run's corner
  CHECK(j["tip_x"].get<double>() == 0.0);
  CHECK(j["tip_y"].get<double>() == 0.0);
  CHECK(j["converged"].get<bool>());
  CHECK(j["iterations"].get<int>() > 0);
  CHECK_FALSE(j["termination"].get<std::string>().empty());
  CHECK(j["ps"].get<double>() == Approx(2.0).epsilon(0.02));
  // The summary says so.
  const Run summary = run_fit(run + " --map 0 --no-store", s);
  REQUIRE(summary.status == 0);
  CHECK(summary.out.find("converged after") != std::string::npos);
  // The paper's bound p/s >= 1: the lower bound moves, the truth (2) stays inside.
  const Run bounded = run_fit(run + " --json --map 0 --no-store --ps-min 1", s);
  REQUIRE(bounded.status == 0);
  const auto b = nlohmann::json::parse(bounded.out);
  CHECK(b["bounds"]["ps"][0].get<double>() == 1.0);
  CHECK(b["ps"].get<double>() == Approx(2.0).epsilon(0.02));
  CHECK(run_fit(run + " --map 0 --no-store --ps-min 6", s).status == 2);
  // The fault's dip in the cover free: the truth's 45 deg comes back.
  const Run fault = run_fit(run + " --json --map 0 --no-store --free ps,apex,slip,fault", s);
  INFO(fault.err);
  REQUIRE(fault.status == 0);
  CHECK(nlohmann::json::parse(fault.out)["fault_deg"].get<double>() == Approx(45.0).margin(0.5));
}

TEST_CASE("tridem fit RUN.h5 --velocity a_b: tip and apex of the instantaneous field",
          "[fit][cli][run]") {
  Scratch s;
  const std::string run = s.path("run.h5");
  tridem::app::write_run_file(run, synthetic_run(true));
  const Run r = run_fit(run + " --velocity 400_440 --json", s);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  // The window runs from slip 10 to 11 (frame 400 holds its start positions); in between the
  // tip moves from ps * 10 = 20 to 22 up the 45 deg fault, and the field seen is that of the
  // mid-window tip, 21 up the fault. A finite window is not quite instantaneous: slack 0.3.
  const double d = 21.0 / std::sqrt(2.0);
  INFO(r.out);
  CHECK(j["tip_x"].get<double>() == Approx(d).margin(0.3));
  CHECK(j["tip_y"].get<double>() == Approx(d).margin(0.3));
  CHECK(j["apex_deg"].get<double>() == Approx(60.0).margin(3.0));
  tridem::app::h5::File f(run, tridem::app::h5::File::Mode::read);
  CHECK(f.exists("fit/velocity_400_440"));
}

TEST_CASE("tridem fit: bad input gives one message, exit 2, nothing written",
          "[fit][cli][errors]") {
  Scratch s;
  write_pairs_csv(s.path("pairs.csv"));
  const std::string out = s.path("out.json");
  auto expect_error = [&](const std::string& args, const std::string& needle) {
    const Run r = run_fit(args + " -o " + out, s);
    INFO(args << "\n" << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(needle) != std::string::npos);
    CHECK(!fs::exists(out));
  };
  { std::ofstream(s.path("empty.csv")) << "x0,y0,x,y\n"; }
  { std::ofstream(s.path("bad.csv")) << "x0,y0,x,y\n1,2,abc,4\n"; }
  { std::ofstream(s.path("cols.csv")) << "a,b\n1,2\n"; }
  expect_error("--pairs " + s.path("empty.csv"), "--pairs");
  expect_error("--pairs " + s.path("bad.csv"), "line 2");
  expect_error("--pairs " + s.path("cols.csv"), "--pairs");
  expect_error("--pairs " + s.path("missing.csv"), "--pairs");
  expect_error("--pairs " + s.path("pairs.csv") + " --bounds ps=3:1", "lower bound must be below");
  expect_error("--pairs " + s.path("pairs.csv") + " --fix apex=200", "apex = 200");
  expect_error("--pairs " + s.path("pairs.csv") + " --free ps,dip", "unknown parameter");
  expect_error("--pairs " + s.path("pairs.csv") + " --robust gauss:1", "--robust");
  expect_error("--pairs " + s.path("pairs.csv") + " --fix ps=1 --free ps,apex",
               "also given to --fix");
  expect_error("", "give exactly one of");
  expect_error("--pairs " + s.path("pairs.csv") + " --bootstrap -1", "--bootstrap = -1");
  expect_error("--pairs " + s.path("pairs.csv") + " --bootstrap 5 --bootstrap-method newton",
               "--bootstrap-method = newton");
  expect_error("--pairs " + s.path("pairs.csv") + " --bootstrap-seed -2", "--bootstrap-seed");
  expect_error("--pairs " + s.path("pairs.csv") + " --plot fig.bmp", "--plot");
  { std::ofstream(s.path("traces.csv")) << "bed,x,y\n0.5,1,2\n"; }
  expect_error("--traces " + s.path("traces.csv"), "integers");

  tridem::app::write_run_file(s.path("noframes.h5"), synthetic_run(false));
  expect_error(s.path("noframes.h5"), "no frames");
  tridem::app::write_run_file(s.path("run.h5"), synthetic_run(true));
  const auto before = fs::file_size(s.path("run.h5"));
  expect_error(s.path("run.h5") + " --frame 123", "no such frame");
  expect_error(s.path("run.h5") + " --frame 400,123", "no such frame");
  expect_error(s.path("run.h5") + " --frame ,", "expected last, all");
  expect_error(s.path("run.h5") + " --profile-ps 1", "--profile-ps");
  expect_error(s.path("run.h5") + " --velocity 1_2", "no such displacement window");
  CHECK(fs::file_size(s.path("run.h5")) == before);
  tridem::app::h5::File f(s.path("run.h5"), tridem::app::h5::File::Mode::read);
  CHECK(!f.exists("fit"));
}
