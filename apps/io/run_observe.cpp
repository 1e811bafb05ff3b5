#include "io/run_observe.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/errors.hpp"
#include "common/format.hpp"
#include "dem/measures.hpp"
#include "fit/defaults.hpp"
#include "io/fit_input.hpp"
#include "io/fit_record.hpp"
#include "trishear/angles.hpp"

namespace tridem::app {

namespace {

constexpr std::string_view kNoiseFloorSuffix = ":noise-floor";

// Beds 0 ... B-1 before any growth: a growth run lists its beds (pre-growth ones deposited at
// step -1); otherwise every bed id a disc carries.
int pre_growth_beds(const RunData& run) {
  if (!run.bed_deposited_step.empty())
    return static_cast<int>(
        std::count(run.bed_deposited_step.begin(), run.bed_deposited_step.end(), std::int64_t{-1}));
  if (run.bed.empty()) return 0;
  return *std::max_element(run.bed.begin(), run.bed.end()) + 1;
}

const RunFrame& frame_at(const RunData& run, long step, const std::string& field) {
  const auto it = run.frames.find(step);
  if (it == run.frames.end())
    throw input_error(field, std::to_string(step), "no such frame in the run file");
  return it->second;
}

}  // namespace

Horizons run_horizons(const RunData& run, long step, const std::string& field) {
  const RunFrame& f = frame_at(run, step, field);
  const int beds = pre_growth_beds(run);
  if (beds < 1) throw input_error(field, "horizons", "the run file has no marker beds");
  const double margin = 2 * run.radius.maxCoeff();  // one disc diameter (any resolution)
  const double right = run.width - margin;
  // The left wall moves with the hanging wall: by slip cos(dip) at the frame (io/run_growth.cpp).
  const double left = f.slip * std::cos(trishear::radians_from_degrees(run.fault_dip_deg)) + margin;
  const std::vector<dem::SurfaceProfile> now =
      dem::bed_tops(f.position, run.radius, run.bed, beds, run.width);
  const std::vector<dem::SurfaceProfile> before =
      dem::bed_tops(run.initial_position, run.radius, run.bed, beds, run.width);
  Horizons out;
  std::vector<fit::TracePoint> points;
  for (int bed = 0; bed < beds; ++bed) {
    const dem::SurfaceProfile& b = before[static_cast<std::size_t>(bed)];
    double sum = 0;
    int n0 = 0;
    for (std::size_t q = 0; q < b.x.size(); ++q)
      if (b.x[q] >= margin && b.x[q] <= right) sum += b.y[q], ++n0;
    const dem::SurfaceProfile& top = now[static_cast<std::size_t>(bed)];
    std::vector<fit::TracePoint> kept;
    for (std::size_t q = 0; q < top.x.size(); ++q)
      if (top.x[q] >= left && top.x[q] <= right && std::isfinite(top.y[q]))
        kept.push_back({bed, NAN, top.x[q], top.y[q]});
    if (n0 == 0 || kept.size() < 3) continue;
    out.traces.elevation[bed] = sum / n0;
    points.insert(points.end(), kept.begin(), kept.end());
    ++out.beds;
  }
  if (out.beds == 0)
    throw input_error(
        field, "horizons",
        "no marker bed of the run keeps 3 top points at frame " + std::to_string(step));
  const std::map<int, double> elevation = out.traces.elevation;
  out.traces = fit::traces_of(points);
  out.traces.elevation = elevation;
  out.points = static_cast<int>(points.size());
  return out;
}

RunNoiseFloor run_noise_floor(const RunData& run, long step, const std::string& field) {
  const RunFrame& f = frame_at(run, step, field);
  const std::vector<Eigen::Index> ids = free_discs(run);
  const double h = fit::cover_thickness(run.initial_position, ids, run.basement_top_y);
  RunNoiseFloor out;
  out.x_min = h;
  out.x_max = run.tip_x - 2 * h;
  std::vector<Eigen::Index> block;
  for (Eigen::Index k : ids) {
    const double x = run.initial_position(0, k);
    if (x >= out.x_min && x <= out.x_max) block.push_back(k);
  }
  out.region = "free cover discs with initial x in [" + fmt::fixed(out.x_min, 3) + ", " +
               fmt::fixed(out.x_max, 3) +
               "]: one cover thickness from the left wall, two behind the basement corner";
  if (block.size() < 10)
    throw input_error(field, "noise-floor",
                      "the hanging wall's rigid block (" + out.region + ") holds " +
                          std::to_string(block.size()) + " discs, fewer than 10");
  Eigen::Matrix2Xd initial(2, static_cast<Eigen::Index>(block.size()));
  Eigen::Matrix2Xd observed(2, initial.cols());
  for (std::size_t k = 0; k < block.size(); ++k) {
    initial.col(static_cast<Eigen::Index>(k)) = run.initial_position.col(block[k]);
    observed.col(static_cast<Eigen::Index>(k)) = f.position.col(block[k]);
  }
  try {
    out.floor = fit::noise_floor(initial, observed);
  } catch (const std::invalid_argument& e) {
    throw input_error(field, "noise-floor", e.what());
  }
  return out;
}

bool robust_wants_noise_floor(const std::string& robust) {
  return robust.size() > kNoiseFloorSuffix.size() && robust.ends_with(kNoiseFloorSuffix);
}

std::string robust_with_placeholder_scale(const std::string& robust) {
  if (!robust_wants_noise_floor(robust)) return robust;
  return robust.substr(0, robust.size() - kNoiseFloorSuffix.size()) + ":1";
}

}  // namespace tridem::app

namespace tridem::app {

void observe_run(FitInput& in, const FitInputOptions& o, const RunData& run) {
  in.observe = o.observe;
  if (o.noise_floor) in.noise_floor = run_noise_floor(run, in.frames.back());
  if (o.observe != "horizons") return;
  if (in.frames.size() != 1)
    throw input_error("--observe", o.observe,
                      "horizons fit one frame (--frame last or a step), not " +
                          std::to_string(in.frames.size()) +
                          ": traces mode has no per-point slip fractions");
  if (o.growth_discs)
    throw input_error("--observe", o.observe,
                      "--growth-discs adds discs to a pairs fit (--observe discs)");
  in.horizons = run_horizons(run, in.frames.back());
  in.problem.mode = fit::Mode::traces;
  in.problem.pairs = {};
  in.problem.traces = in.horizons.traces;
  in.bed = in.problem.traces.bed;
  in.description += ": " + std::to_string(in.horizons.beds) + " pre-growth bed tops (" +
                    std::to_string(in.horizons.points) + " points)";
  in.store_name = "horizons_" + in.store_name;
}

}  // namespace tridem::app

namespace tridem::app {

void record_observation(FitRecord& record, const FitInput& input) {
  record.observe = input.observe;
  if (input.observe == "horizons") record.horizons = {input.horizons.beds, input.horizons.points};
  if (!input.noise_floor) return;
  const fit::NoiseFloor& f = input.noise_floor->floor;
  record.noise_floor = {f.sigma, f.sigma_x, f.sigma_y, static_cast<long>(f.discs),
                        input.noise_floor->region};
}

void apply_noise_floor(fit::RobustLoss& loss, const FitInput& input) {
  if (!input.noise_floor) return;
  const double sigma = input.noise_floor->floor.sigma;
  if (!(sigma > 0))
    throw input_error("--robust", "noise-floor",
                      "the hanging wall's rigid block has no scatter (sigma 0): no scale");
  loss.scale = fit::kNoiseFloorScaleFactor * sigma;
}

}  // namespace tridem::app
