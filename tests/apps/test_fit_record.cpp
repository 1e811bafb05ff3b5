// The fit record (apps/io/fit_record): what tridem fit writes reads back unchanged, from JSON
// (every field) and from an HDF5 group (the fields the group stores), and storing it in a run
// file again replaces the group.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>

#include "fit_record_sample.hpp"
#include "io/fit_record.hpp"
#include "io/hdf5.hpp"

namespace fs = std::filesystem;
using tridem::app::FitRecord;

namespace {

fs::path temp_file(const std::string& name) {
  return fs::temp_directory_path() /
         ("tridem_fit_record_" + std::to_string(::getpid()) + "_" + name);
}

// A finished multi-frame fit with ps, apex, tip and slip free, a map and a profile.
FitRecord sample_record() {
  namespace fit = tridem::fit;
  fit::FitProblem problem;
  problem.mode = fit::Mode::pairs;
  const double deg = std::numbers::pi / 180.0;
  problem.parameters.spec[fit::kPs] = {1.0, 0.0, 5.0, true};
  problem.parameters.spec[fit::kApex] = {60 * deg, 10 * deg, 150 * deg, true};
  problem.parameters.spec[fit::kTipX] = {0.0, -10.0, 10.0, true};
  problem.parameters.spec[fit::kTipY] = {0.0, -10.0, 10.0, true};
  problem.parameters.spec[fit::kSlip] = {5.0, 2.5, 7.5, true};
  problem.parameters.spec[fit::kFaultAngle] = {45 * deg, 15 * deg, 75 * deg, false};
  problem.parameters.spec[fit::kConcentration] = {1.0, 0.3, 5.0, false};
  fit::FitResult r;
  r.values = {2.25, 61.5 * deg, 0.125, -10.0, 5.5, 45 * deg, 1.0};
  r.sigma = {0.1, 0.5 * deg, 0.01, NAN, 0.2, NAN, NAN};
  r.covariance_ok = true;
  r.rms = 0.375;
  r.robust_cost = 1.5;
  r.n_obs = 400;
  r.evaluations = 1234;
  r.seconds = 2.5;
  r.global_seconds = 1.0;
  r.polish_seconds = 1.25;
  r.map_seconds = 0.25;
  r.starts_polished = 3;
  r.termination = "CONVERGENCE";
  r.converged = true;
  r.iterations = 17;
  r.rms_plain = 0.4375;
  r.map.ps = {0.0, 2.5, 5.0};
  r.map.apex = {10 * deg, 150 * deg};
  r.map.rms.resize(3, 2);
  r.map.rms << 1, 2, 3, 4, 5, 6;
  r.map.points = 100;
  r.map.stride = 4;
  r.map.minimum_ps = 2.0;
  r.map.minimum_apex = 62 * deg;
  r.map.minimum_rms = 0.25;
  r.map.minimum_converged = true;
  r.map.best_fit_rms = 0.3125;
  r.profile.ps = {0.0, 5.0};
  r.profile.rms = {0.5, 0.75};
  r.profile.cost = {0.1, 0.2};
  r.profile.values = {r.values, r.values};
  r.profile.points = 200;
  r.profile.stride = 2;
  r.profile.converged = {true, false};
  r.profile.iterations = {5, 50};
  r.profile_seconds = 0.5;
  r.profile_restarted = true;
  return tridem::app::make_fit_record(problem, fit::FitOptions{}, r, "run.h5 frames 400 800",
                                      {400, 800});
}

void check_stored_fields(const FitRecord& a, const FitRecord& b) {
  for (int i = 0; i < tridem::fit::kParamCount; ++i) {
    INFO("parameter " << i);
    CHECK(a.param[i].value == b.param[i].value);
    CHECK(a.param[i].free == b.param[i].free);
    CHECK((a.param[i].lower == b.param[i].lower ||
           (std::isnan(a.param[i].lower) && std::isnan(b.param[i].lower))));
    CHECK((a.param[i].upper == b.param[i].upper ||
           (std::isnan(a.param[i].upper) && std::isnan(b.param[i].upper))));
    CHECK((a.param[i].sigma == b.param[i].sigma ||
           (std::isnan(a.param[i].sigma) && std::isnan(b.param[i].sigma))));
  }
  CHECK(a.at_bound == b.at_bound);
  CHECK(a.mode == b.mode);
  CHECK(a.input == b.input);
  CHECK(a.robust == b.robust);
  CHECK(a.rms == b.rms);
  CHECK(a.n_obs == b.n_obs);
  CHECK(a.evaluations == b.evaluations);
  CHECK(a.covariance_ok == b.covariance_ok);
  CHECK(a.seconds == b.seconds);
  CHECK(a.frame == b.frame);
  CHECK(a.frames == b.frames);
  CHECK(a.map.ps == b.map.ps);
  CHECK(a.map.apex_deg == b.map.apex_deg);
  CHECK(a.map.rms == b.map.rms);
  CHECK(a.map.points == b.map.points);
  CHECK(a.map.stride == b.map.stride);
  CHECK(a.map.minimum_ps == b.map.minimum_ps);
  CHECK(a.map.minimum_apex_deg == Approx(b.map.minimum_apex_deg));
  CHECK(a.map.minimum_rms == b.map.minimum_rms);
  CHECK(a.map.minimum_converged == b.map.minimum_converged);
  CHECK(a.map.best_fit_rms == b.map.best_fit_rms);
  CHECK(a.converged == b.converged);
  CHECK(a.termination == b.termination);
  CHECK(a.iterations == b.iterations);
  CHECK(a.rms_plain == b.rms_plain);
  CHECK(a.profile.converged == b.profile.converged);
  CHECK(a.profile.iterations == b.profile.iterations);
  CHECK(a.profile.stride == b.profile.stride);
  CHECK(a.profile.ps == b.profile.ps);
  CHECK(a.profile.rms == b.profile.rms);
  CHECK(a.profile.cost == b.profile.cost);
  CHECK(a.profile.points == b.profile.points);
  CHECK(a.version == b.version);
}

}  // namespace

TEST_CASE("fit record: JSON round trip keeps every field", "[apps][fit][record]") {
  const FitRecord r = sample_record();
  REQUIRE(r.at_bound == std::vector<std::string>{"tip_y"});
  REQUIRE(r.param[tridem::fit::kApex].value == Approx(61.5));
  const fs::path path = temp_file("fit.json");
  tridem::app::write_fit_file(path, r);
  const FitRecord back = tridem::app::read_fit_json(path, "--fit");
  CHECK(back.present);
  CHECK(back.source == path.string());
  check_stored_fields(r, back);
  CHECK(back.robust_cost == r.robust_cost);
  CHECK(back.starts_polished == r.starts_polished);
  CHECK(back.termination == r.termination);
  CHECK(back.global_seconds == r.global_seconds);
  CHECK(back.polish_seconds == r.polish_seconds);
  CHECK(back.map_seconds == r.map_seconds);
  CHECK(back.profile.seconds == r.profile.seconds);
  CHECK(back.profile.restarted == r.profile.restarted);
  CHECK(back.profile.improved == r.profile.improved);
  REQUIRE(back.profile.refitted.size() == 2);
  CHECK(back.profile.refitted[1][tridem::fit::kTipX] == r.profile.refitted[1][tridem::fit::kTipX]);
  CHECK(std::isnan(back.profile.refitted[1][tridem::fit::kPs]));  // p/s is the profile's own axis
  fs::remove(path);
}

TEST_CASE("fit record: HDF5 group round trip, and a stored group is replaced",
          "[apps][fit][record]") {
  const FitRecord r = sample_record();
  const fs::path path = temp_file("fit.h5");
  tridem::app::write_fit_file(path, r);
  const auto back = tridem::app::read_fit_group(path, "fit");
  REQUIRE(back.has_value());
  check_stored_fields(r, *back);
  CHECK_FALSE(tridem::app::read_fit_group(path, "fit/none").has_value());

  FitRecord second = r;
  second.param[tridem::fit::kPs].value = 3.0;
  tridem::app::store_fit_in_run_file(path, "frames_400_800", r);
  tridem::app::store_fit_in_run_file(path, "frames_400_800", second);
  const auto frame = tridem::app::read_frame_fit(path, 400);
  REQUIRE(frame.has_value());
  CHECK(frame->value(tridem::fit::kPs) == 3.0);
  fs::remove(path);
}

TEST_CASE(
    "fit record: the JSON of a full and of a sparse record is the golden files', byte for byte",
    "[apps][fit][record]") {
  // tests/apps/data/fit_record_{full,sparse}.json were written by the code before the field table
  // (apps/io/fit_schema.hpp): the JSON is a user interface and does not change.
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  for (const auto& [name, record] : {std::pair{"full", tridem::test::full_fit_record()},
                                     std::pair{"sparse", tridem::test::sparse_fit_record()}}) {
    INFO(name);
    const fs::path path = temp_file(std::string(name) + ".json");
    tridem::app::write_fit_file(path, record);
    if (const char* out = std::getenv("TRIDEM_WRITE_GOLDEN"))
      fs::copy_file(path, std::string(out) + "_" + name + ".json");
    const std::string golden = slurp(fs::path(TRIDEM_SOURCE_DIR) / "tests/apps/data" /
                                     ("fit_record_" + std::string(name) + ".json"));
    REQUIRE_FALSE(golden.empty());
    CHECK(slurp(path) == golden);
    fs::remove(path);
  }
}
