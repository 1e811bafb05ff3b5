// The estimators of issue 23 through `tridem fit`'s run-file path (io/fit_input.hpp
// fit_input_from_run): horizons (the frame's bed tops in traces mode), the noise floor of the
// hanging wall's rigid block, the synthetic runs of `tridem fit-benchmark` and its tiny version.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>

#include "commands/fit_benchmark.hpp"
#include "common/errors.hpp"
#include "fit/noise_floor.hpp"
#include "io/assembly_cache.hpp"
#include "io/fit_input.hpp"
#include "io/fit_record.hpp"
#include "io/synthetic_run.hpp"

namespace fs = std::filesystem;
using namespace tridem::app;
namespace fit = tridem::fit;

namespace {

// Every 4th disc of the shipped assembly (1,482 discs): a fold of the study's geometry.
SyntheticRun small_run(double ps, double noise, double carried, std::uint64_t seed = 5) {
  static const tridem::dem::Assembly assembly = [] {
    AssemblyCacheOptions cache;
    cache.quiet = true;
    return load_or_build_assembly(tridem::dem::Params{}, cache);
  }();
  SyntheticRunOptions o;
  o.ps = ps;
  o.noise = noise;
  o.carried = carried;
  o.stride = 4;
  o.seed = seed;
  return synthetic_run(tridem::dem::Params{}, assembly, o);
}

std::vector<long> steps(const RunData& run) {
  std::vector<long> s;
  for (const auto& [step, f] : run.frames) s.push_back(step);
  return s;
}

}  // namespace

TEST_CASE("synthetic run: the paper's frames, the basement corner mid-width, 10 beds",
          "[apps][fit][estimators]") {
  const SyntheticRun s = small_run(1.0, 0.0, 0.03);
  const RunData& run = s.run;
  CHECK(steps(run) == std::vector<long>{132000, 330000, 660000, 858000, 1056000});
  CHECK(run.frames.rbegin()->second.slip == Approx(26.4));
  CHECK(run.tip_x == Approx(0.5 * run.width));
  CHECK(run.fault_dip_deg == Approx(45.0));
  CHECK(*std::max_element(run.bed.begin(), run.bed.end()) == 9);
  // A footwall disc far right of the fault and below the zone's footwall boundary (15 degrees
  // from the corner: dip 45 - apex / 2) does not move; the rigid hanging wall moves by the slip
  // up the fault.
  const RunFrame& last = run.frames.rbegin()->second;
  for (Eigen::Index k = 0; k < run.initial_position.cols(); ++k) {
    const double x = run.initial_position(0, k);
    if (run.kind[static_cast<std::size_t>(k)] != 0) continue;
    if (x > run.tip_x + 80 && x < run.width - 10 && run.initial_position(1, k) < 15)
      CHECK((last.position.col(k) - run.initial_position.col(k)).norm() == Approx(0).margin(1e-12));
    if (x < run.tip_x - 60 && x > 30)
      CHECK((last.position.col(k) - run.initial_position.col(k)).norm() ==
            Approx(26.4).epsilon(1e-9));
  }
  CHECK(s.carried > 0);
}

TEST_CASE("noise floor of a synthetic run: the injected noise, from the hanging wall's block",
          "[apps][fit][estimators]") {
  const SyntheticRun s = small_run(2.5, 0.2, 0.03);
  const RunNoiseFloor f = run_noise_floor(s.run, s.run.frames.rbegin()->first);
  // Some 200 block discs: MAD's relative standard error 1 / sqrt(2 n 0.37) = 8 % per
  // component, 6 % combined: within 20 %.
  CHECK(f.floor.discs > 150);
  CHECK(f.floor.sigma == Approx(0.2).epsilon(0.2));
  CHECK(f.floor.median_displacement.norm() == Approx(26.4).epsilon(0.01));
  CHECK(f.x_max == Approx(s.run.tip_x - 2 * f.x_min));
}

TEST_CASE("horizons: the last frame's bed tops with their initial elevations, traces mode",
          "[apps][fit][estimators]") {
  const SyntheticRun s = small_run(1.0, 0.0, 0.0);
  FitInputOptions o;
  o.run = "synthetic";
  o.observe = "horizons";
  const FitInput in = fit_input_from_run(o, s.run, {s.run.frames.rbegin()->first});
  CHECK(in.problem.mode == fit::Mode::traces);
  CHECK(in.horizons.beds == 10);
  CHECK(in.problem.traces.elevation.size() == 10);
  CHECK(in.horizons.points == static_cast<int>(in.problem.traces.xy.cols()));
  // Beds of equal initial thickness (cover / 10): elevations ascend by about one bed each.
  const double step = in.problem.traces.elevation.at(9) - in.problem.traces.elevation.at(8);
  CHECK(step > 2.0);
  CHECK(in.problem.traces.elevation.at(1) - in.problem.traces.elevation.at(0) ==
        Approx(step).epsilon(0.3));
  // The tip stays held at the basement corner, as in the pairs fit.
  CHECK_FALSE(in.problem.parameters.spec[fit::kTipX].free);
  CHECK(in.problem.parameters.spec[fit::kPs].free);
  // Several frames are refused: traces mode has no slip fractions.
  FitInputOptions two = o;
  two.frame = "132000,1056000";
  CHECK_THROWS_AS(fit_input_from_run(two, s.run, {132000, 1056000}), InputError);
  FitInputOptions bad = o;
  bad.observe = "beds";
  CHECK_THROWS_AS(read_fit_input(bad, nullptr), InputError);
}

TEST_CASE("noise-floor robust loss: scale 2.146 sigma, recorded", "[apps][fit][estimators]") {
  CHECK(robust_wants_noise_floor("huber:noise-floor"));
  CHECK_FALSE(robust_wants_noise_floor("huber:1"));
  CHECK(robust_with_placeholder_scale("cauchy:noise-floor") == "cauchy:1");
  const SyntheticRun s = small_run(1.0, 0.2, 0.0);
  FitInputOptions o;
  o.run = "synthetic";
  o.noise_floor = true;
  const FitInput in = fit_input_from_run(o, s.run, {s.run.frames.rbegin()->first});
  REQUIRE(in.noise_floor);
  fit::RobustLoss loss = fit::parse_robust_loss("huber:1", "--robust");
  apply_noise_floor(loss, in);
  CHECK(loss.scale == Approx(fit::kNoiseFloorScaleFactor * in.noise_floor->floor.sigma));
  FitRecord record;
  record_observation(record, in);
  CHECK(record.observe == "discs");
  CHECK(record.noise_floor.sigma == in.noise_floor->floor.sigma);
  CHECK(record.noise_floor.discs == in.noise_floor->floor.discs);
  // JSON round trip of the new keys.
  record.present = true;
  for (int i = 0; i < fit::kParamCount; ++i) record.param[i].value = 1.0 + i;
  record.observe = "horizons";
  record.horizons = {10, 3210};
  const fs::path path = fs::temp_directory_path() / "tridem_estimators_record.json";
  write_fit_file(path, record);
  const FitRecord back = read_fit_json(path, "test");
  CHECK(back.observe == "horizons");
  CHECK(back.horizons.beds == 10);
  CHECK(back.horizons.points == 3210);
  CHECK(back.noise_floor.sigma == record.noise_floor.sigma);
  CHECK(back.noise_floor.region == record.noise_floor.region);
  fs::remove(path);
}

TEST_CASE("fit-benchmark, tiny: least squares on noise-free synthetic runs recovers p/s",
          "[apps][fit][estimators]") {
  FitBenchmarkOptions o;
  o.truths = {1.0};
  o.realisations = 2;
  o.noise = 0.0;
  o.carried = 0.0;
  o.stride = 4;  // 1,482 discs, 5 frames
  o.estimators = {"ls-all-frames", "horizons"};
  const std::vector<BenchmarkFit> fits = run_fit_benchmark(o);
  REQUIRE(fits.size() == 4);
  for (const BenchmarkFit& f : fits) {
    INFO(f.estimator << " realisation " << f.realisation << ": p/s " << f.ps);
    // The truth is forward-modelled with 200 increments, the fit with 24: their difference
    // leaves an rms of a few 1e-3 on exact data.
    if (f.estimator == "ls-all-frames") {
      CHECK(f.ps == Approx(1.0).margin(0.02));
      CHECK(f.apex_deg == Approx(60.0).margin(1.0));
      CHECK(f.rms < 0.05);
    }
  }
  const std::vector<BenchmarkSummary> summary = summarise(fits);
  REQUIRE(summary.size() == 2);
  CHECK(summary[0].n == 2);
}
