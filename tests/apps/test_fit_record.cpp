// The fit record (apps/io/fit_record, fit_schema, fit_json, fit_hdf5): what tridem fit writes
// reads back unchanged from JSON and from an HDF5 group, storing it in a run file again replaces
// the group, the JSON text is what it was before the field table, and malformed records and
// groups of the layout before the table are refused with a message. test_fit_forms.cpp compares
// the two forms key by key.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>

#include "common/errors.hpp"
#include "fit_record_sample.hpp"
#include "io/fit_record.hpp"
#include "io/hdf5.hpp"

namespace fs = std::filesystem;
using tridem::app::FitRecord;

namespace {

using tridem::test::fit_temp_file;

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

}  // namespace

TEST_CASE("fit record: JSON round trip keeps every field", "[apps][fit][record]") {
  const FitRecord r = sample_record();
  REQUIRE(r.at_bound == std::vector<std::string>{"tip_y"});
  REQUIRE(r.param[tridem::fit::kApex].value == Approx(61.5));
  const fs::path path = fit_temp_file("fit.json");
  tridem::app::write_fit_file(path, r);
  const FitRecord back = tridem::app::read_fit_json(path, "--fit");
  CHECK(back.present);
  CHECK(back.source == path.string());
  REQUIRE(back.profile.refitted.size() == 2);
  CHECK(std::isnan(back.profile.refitted[1][tridem::fit::kPs]));  // p/s is the profile's own axis
  FitRecord expected = r;
  for (auto& node : expected.profile.refitted) node[tridem::fit::kPs] = NAN;
  tridem::test::check_same_record(expected, back);
  fs::remove(path);
}

TEST_CASE("fit record: HDF5 group round trip keeps every field, and a stored group is replaced",
          "[apps][fit][record]") {
  const FitRecord r = sample_record();
  const fs::path path = fit_temp_file("fit.h5");
  tridem::app::write_fit_file(path, r);
  const auto back = tridem::app::read_fit_group(path, "fit");
  REQUIRE(back.has_value());
  CHECK(back->source == path.string() + ":/fit");
  FitRecord expected = r;
  for (auto& node : expected.profile.refitted) node[tridem::fit::kPs] = NAN;
  tridem::test::check_same_record(expected, *back);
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
  // (apps/io/fit_schema.hpp): the JSON is a user interface and does not change; keys are only
  // added (issue 23: map_restarted and map_improved beside a map; minima, ambiguous and
  // bootstrap only when the fit has them, so neither sample shows them).
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  for (const auto& [name, record] : {std::pair{"full", tridem::test::full_fit_record()},
                                     std::pair{"sparse", tridem::test::sparse_fit_record()}}) {
    INFO(name);
    const fs::path path = fit_temp_file(std::string(name) + ".json");
    tridem::app::write_fit_file(path, record);
    const std::string golden = slurp(fs::path(TRIDEM_SOURCE_DIR) / "tests/apps/data" /
                                     ("fit_record_" + std::string(name) + ".json"));
    REQUIRE_FALSE(golden.empty());
    CHECK(slurp(path) == golden);
    fs::remove(path);
  }
}

namespace {

// The InputError message of read(), "" when it reads.
template <class Read>
std::string refusal(Read read) {
  try {
    read();
  } catch (const tridem::app::InputError& e) {
    return e.what();
  }
  return "";
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

}  // namespace

TEST_CASE("fit record: a malformed fit JSON is refused naming the key", "[apps][fit][record]") {
  const fs::path path = fit_temp_file("bad.json");
  const std::string params =
      R"("ps": 2, "apex_deg": 60, "tip_x": 0, "tip_y": 0, "slip": 5, "fault_deg": 45)";
  auto message = [&](const std::string& text) {
    write_text(path, text);
    return refusal([&] { (void)tridem::app::read_fit_json(path, "--fit"); });
  };
  // The six parameters are needed, s defaults to 1 and every other field to its default.
  write_text(path, "{" + params + "}");
  const FitRecord least = tridem::app::read_fit_json(path, "--fit");
  CHECK(least.value(tridem::fit::kConcentration) == 1.0);
  CHECK(least.value(tridem::fit::kPs) == 2.0);
  CHECK(std::isnan(least.rms));
  CHECK(least.map.ps.empty());
  CHECK(message(R"({"apex_deg": 60, "tip_x": 0, "tip_y": 0, "slip": 5, "fault_deg": 45})") ==
        "--fit = " + path.string() + ": fit JSON has no \"ps\" (a number)");
  CHECK(message("{" + params + R"(, "n_obs": "many"})") ==
        "--fit = " + path.string() + ": fit JSON \"n_obs\" must be an integer");
  CHECK(message("{" + params + R"(, "misfit_map": 3})").find("\"misfit_map\" must be an object") !=
        std::string::npos);
  CHECK(message("{" + params + R"(, "misfit_map": {"apex_deg": [50], "rms": [[1]]}})")
            .find("has no \"misfit_map.ps\"") != std::string::npos);
  CHECK(message("{" + params +
                R"(, "misfit_map": {"ps": [1, 2], "apex_deg": [50], "rms": [[1], [2, 3]]}})")
            .find("\"misfit_map.rms\" must be an array of equal rows of numbers") !=
        std::string::npos);
  CHECK(message("{" + params + R"(, "misfit_map": {"ps": [1, 2], "apex_deg": [50], "rms": [[1]]}})")
            .find("misfit_map.rms must be 2 rows (misfit_map.ps) of 1 numbers "
                  "(misfit_map.apex_deg), not 1 x 1") != std::string::npos);
  CHECK(message("{" + params + R"(, "ps_profile": {"ps": [1, 2], "rms": [1], "cost": [1, 2]}})")
            .find("ps_profile.rms must hold 2 values") != std::string::npos);
  CHECK(message("{" + params + R"(, "sigma": {"ps": "small"}})")
            .find("\"sigma.ps\" must be a number") != std::string::npos);
  fs::remove(path);
}

TEST_CASE("fit record: a malformed HDF5 fit group is refused naming the key",
          "[apps][fit][record]") {
  namespace h5 = tridem::app::h5;
  const fs::path path = fit_temp_file("bad.h5");
  const std::string where = path.string() + ":/fit";
  auto message = [&](auto damage) {
    tridem::app::write_fit_file(path, tridem::test::full_fit_record());
    {
      h5::File f(path.string(), h5::File::Mode::read_write);
      h5::Group g = f.open_group("fit");
      damage(g);
    }
    return refusal([&] { (void)tridem::app::read_fit_group(path, "fit", "--fit"); });
  };
  CHECK(message([](h5::Group& g) { g.set_attr("n_obs", "many"); }) ==
        "--fit = " + where + ": fit group n_obs must be an integer attribute");
  CHECK(message([](h5::Group& g) { g.remove("misfit_map/ps"); }) ==
        "--fit = " + where + ": fit group has no misfit_map/ps (a 1-D double dataset)");
  CHECK(message([](h5::Group& g) {
          g.remove("misfit_map/rms");
          g.write("misfit_map/rms", Eigen::MatrixXd::Zero(2, 2).eval());
        }).find("misfit_map/rms must be 3 rows (misfit_map/ps) of 2 numbers") != std::string::npos);
  CHECK(message([](h5::Group& g) { g.set_attr("ps", "two"); }) ==
        "--fit = " + where + ": fit group ps must be a double attribute");
  CHECK(message([](h5::Group& g) { g.set_attr("converged", std::int64_t{2}); }) ==
        "--fit = " + where + ": fit group converged must be an integer attribute 0 or 1");
  CHECK(message([](h5::Group& g) {
          g.remove("misfit_map/ps");
          g.set_attr("ps", 1.0, "misfit_map");
        }) == "--fit = " + where + ": fit group misfit_map/ps must be a 1-D double dataset");
  fs::remove(path);
}

TEST_CASE(
    "fit record: a fit group of the layout before the field table is refused: rerun tridem fit",
    "[apps][fit][record]") {
  namespace h5 = tridem::app::h5;
  const fs::path path = fit_temp_file("old.h5");
  {
    // What a tridem before the field table wrote into a run file: the lists as comma strings.
    h5::File f(path.string(), h5::File::Mode::truncate);
    h5::Group g = f.create_group("fit/frames_400_800");
    for (const char* key : {"ps", "apex_deg", "tip_x", "tip_y", "slip", "fault_deg", "s", "rms"})
      g.set_attr(key, 1.0);
    g.set_attr("free", "ps,apex,slip");
    g.set_attr("at_bound", "");
    g.set_attr("frame", std::int64_t{800});
    g.set_attr("frames", "400,800");
    g.write("misfit_rms", Eigen::MatrixXd::Zero(2, 2).eval());
  }
  const std::string group = path.string() + ":/fit/frames_400_800";
  for (const std::string& m :
       {refusal([&] { (void)tridem::app::read_fit_group(path, "fit/frames_400_800"); }),
        refusal([&] { (void)tridem::app::read_frame_fit(path, 400); })}) {
    CHECK(m.rfind("run file = " + group + ": fit group in the layout before", 0) == 0);
    CHECK(m.find("rerun tridem fit") != std::string::npos);
  }
  fs::remove(path);
}
