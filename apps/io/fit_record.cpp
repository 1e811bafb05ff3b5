#include "io/fit_record.hpp"

#include <algorithm>
#include <fstream>
#include <numbers>

#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "io/fit_hdf5.hpp"
#include "io/hdf5.hpp"
#include "version.hpp"

namespace tridem::app {

namespace {

namespace fs = std::filesystem;

constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// Physical value as reported at this interface (degrees for angles).
double shown(fit::Param p, double v) {
  return fit::is_angle(p) ? v / kRadPerDeg : v;
}

// Free parameters whose best-fit value sits on a bound (within 1e-6 of the range): their sigma
// is not a confidence interval and the fit is not determined by the data inside the box.
std::vector<std::string> at_bound(const fit::ParameterSet& set, const fit::Vector& values) {
  std::vector<std::string> names;
  for (int i = 0; i < fit::kParamCount; ++i) {
    const auto p = static_cast<fit::Param>(i);
    const auto& spec = set.spec[p];
    const double tol = 1e-6 * (spec.upper - spec.lower);
    if (spec.free && (values[p] <= spec.lower + tol || values[p] >= spec.upper - tol))
      names.emplace_back(fit::param_name(p));
  }
  return names;
}

}  // namespace

FitRecord make_fit_record(const fit::FitProblem& problem, const fit::FitOptions& options,
                          const fit::FitResult& result, const std::string& input,
                          const std::vector<long>& frames) {
  const fit::ParameterSet& set = problem.parameters;
  FitRecord r;
  r.present = true;
  for (int i = 0; i < fit::kParamCount; ++i) {
    const auto p = static_cast<fit::Param>(i);
    FitParameter& q = r.param[i];
    q.value = shown(p, result.values[p]);
    q.free = set.spec[p].free;
    if (!q.free) continue;
    q.lower = shown(p, set.spec[p].lower);
    q.upper = shown(p, set.spec[p].upper);
    q.sigma = std::isfinite(result.sigma[p]) ? shown(p, result.sigma[p]) : NAN;
  }
  r.at_bound = at_bound(set, result.values);
  r.mode = std::string(fit::mode_name(problem.mode));
  r.input = input;
  r.robust = fit::to_string(options.loss);
  r.rms = result.rms;
  r.rms_plain = result.rms_plain;
  r.robust_cost = result.robust_cost;
  r.n_obs = result.n_obs;
  r.evaluations = result.evaluations;
  r.covariance_ok = result.covariance_ok;
  r.starts_polished = result.starts_polished;
  r.converged = result.converged;
  r.termination = result.termination;
  r.iterations = result.iterations;
  r.seconds = result.seconds;
  r.global_seconds = result.global_seconds;
  r.polish_seconds = result.polish_seconds;
  r.map_seconds = result.map_seconds;
  if (!frames.empty()) r.frame = frames.back();
  r.frames = frames;
  r.map.ps = result.map.ps;
  for (double a : result.map.apex) r.map.apex_deg.push_back(a / kRadPerDeg);
  r.map.rms = result.map.rms;
  r.map.points = result.map.points;
  r.map.stride = result.map.stride;
  if (!result.map.ps.empty()) {
    r.map.minimum_ps = result.map.minimum_ps;
    r.map.minimum_apex_deg = result.map.minimum_apex / kRadPerDeg;
    r.map.minimum_rms = result.map.minimum_rms;
    r.map.minimum_converged = result.map.minimum_converged;
    r.map.best_fit_rms = result.map.best_fit_rms;
  }
  r.profile.ps = result.profile.ps;
  r.profile.rms = result.profile.rms;
  r.profile.cost = result.profile.cost;
  r.profile.points = result.profile.points;
  r.profile.stride = result.profile.stride;
  r.profile.converged = result.profile.converged;
  r.profile.iterations = result.profile.iterations;
  for (const fit::Vector& v : result.profile.values) {
    fit::Vector node;
    for (int i = 0; i < fit::kParamCount; ++i) node[i] = shown(static_cast<fit::Param>(i), v[i]);
    r.profile.refitted.push_back(node);
  }
  if (!result.profile.ps.empty()) {  // stored with the profile only
    r.profile.seconds = result.profile_seconds;
    r.profile.restarted = result.profile_restarted;
    r.profile.improved = result.profile_improved;
  }
  r.map_restarted = result.map_restarted;
  r.map_improved = result.map_improved;
  for (const fit::Minimum& m : result.minima)
    r.minima.push_back({m.values[fit::kPs], shown(fit::kApex, m.values[fit::kApex]),
                        m.values[fit::kTipX], m.values[fit::kTipY], m.values[fit::kSlip], m.rms,
                        m.converged});
  r.ambiguous = result.ambiguous;
  r.second_minimum_rms_ratio = result.second_minimum_rms_ratio;
  r.version = kVersion;
  return r;
}

void add_bootstrap(FitRecord& record, const fit::BootstrapResult& b) {
  FitBootstrapRecord& out = record.bootstrap;
  out.resamples = b.resamples;
  out.method = std::string(fit::method_name(b.method));
  out.groups = b.groups;
  out.seed = static_cast<long>(b.seed);
  auto interval = [&](fit::Param p, FitIntervalRecord& i) {
    if (!record.param[p].free) return;
    const fit::BootstrapInterval& v = b.interval[p];
    i.median = shown(p, v.median);
    i.ci68 = {shown(p, v.ci68[0]), shown(p, v.ci68[1])};
    i.ci95 = {shown(p, v.ci95[0]), shown(p, v.ci95[1])};
  };
  interval(fit::kPs, out.ps);
  interval(fit::kApex, out.apex_deg);
  interval(fit::kSlip, out.slip);
  out.ps_samples.clear();
  for (const fit::Vector& v : b.samples) out.ps_samples.push_back(v[fit::kPs]);
  out.basin_fraction = b.basin_fraction;
  out.seconds = b.seconds;
}

fit::Vector model_values(const FitRecord& record) {
  fit::Vector v;
  for (int i = 0; i < fit::kParamCount; ++i)
    v[i] = fit::is_angle(static_cast<fit::Param>(i)) ? record.param[i].value / kDegPerRad
                                                     : record.param[i].value;
  return v;
}

fit::MisfitMap model_map(const FitRecord& record) {
  fit::MisfitMap map;
  map.ps = record.map.ps;
  for (double a : record.map.apex_deg) map.apex.push_back(a / kDegPerRad);
  map.rms = record.map.rms;
  map.points = record.map.points;
  map.stride = record.map.stride;
  map.minimum_ps = record.map.minimum_ps;
  map.minimum_apex = record.map.minimum_apex_deg / kDegPerRad;
  map.minimum_rms = record.map.minimum_rms;
  map.minimum_converged = record.map.minimum_converged;
  map.best_fit_rms = record.map.best_fit_rms;
  return map;
}

}  // namespace tridem::app
