#pragma once
// Fit records for the fit-record tests (test_fit_record.cpp, test_fit_forms.cpp): one with every
// stored field set to a value other than its default, NaN wherever a field allows it, and a
// helper that compares two records field by field.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <string>

#include "io/fit_record.hpp"

namespace tridem::test {

inline std::filesystem::path fit_temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("tridem_fit_record_" + std::to_string(::getpid()) + "_" + name);
}

// Every stored field set: five parameters free (tip_x's sigma NaN, tip_y on its bound), two
// fixed (no bounds, no sigma); rms_plain NaN; a 3 x 2 map with one NaN node; a 3-node profile
// with one NaN rms; frames 400 and 800; an evaluation count above 2^31.
inline app::FitRecord full_fit_record() {
  app::FitRecord r;
  r.present = true;
  auto set = [&](fit::Param p, double value, bool free, double lower, double upper, double sigma) {
    r.param[p] = {value, free, lower, upper, sigma};
  };
  set(fit::kPs, 2.25, true, 0.0, 5.0, 0.1);
  set(fit::kApex, 61.5, true, 10.0, 150.0, 0.5);
  set(fit::kTipX, 0.125, true, -10.0, 10.0, NAN);
  set(fit::kTipY, -10.0, true, -10.0, 10.0, 0.01);
  set(fit::kSlip, 5.5, true, 2.5, 7.5, 0.2);
  set(fit::kFaultAngle, 45.0, false, NAN, NAN, NAN);
  set(fit::kConcentration, 1.5, false, NAN, NAN, NAN);
  r.at_bound = {"tip_y"};
  r.mode = "pairs";
  r.input = "run.h5 frames 400 800";
  r.robust = "cauchy:0.5";
  r.rms = 0.375;
  r.robust_cost = 1.5;
  r.rms_plain = NAN;
  r.n_obs = 400;
  r.evaluations = 5000000001L;
  r.covariance_ok = true;
  r.starts_polished = 3;
  r.converged = true;
  r.termination = "CONVERGENCE: Function tolerance reached";
  r.iterations = 17;
  r.seconds = 2.5;
  r.global_seconds = 1.0;
  r.polish_seconds = 1.25;
  r.map_seconds = 0.25;
  r.frame = 800;
  r.frames = {400, 800};
  r.map.ps = {0.0, 2.5, 5.0};
  r.map.apex_deg = {10.0, 150.0};
  r.map.rms.resize(3, 2);
  r.map.rms << 1, 2, 3, NAN, 5, 6.5;
  r.map.points = 100;
  r.map.stride = 4;
  r.map.minimum_ps = 2.0;
  r.map.minimum_apex_deg = 62.0;
  r.map.minimum_rms = 0.25;
  r.map.minimum_converged = true;
  r.map.best_fit_rms = 0.3125;
  r.profile.ps = {0.0, 2.5, 5.0};
  r.profile.rms = {0.5, NAN, 0.75};
  r.profile.cost = {0.1, 0.15, 0.2};
  for (int k = 0; k < 3; ++k) {
    // p/s is the profile's own axis: the nodes do not store it.
    r.profile.refitted.push_back({NAN, 60.0 + k, 0.5 * k, -1.0 - k, 5.0, 45.0, 1.5});
  }
  r.profile.refitted[1][fit::kTipX] = NAN;
  r.profile.converged = {true, false, true};
  r.profile.iterations = {5, 50, 7};
  r.profile.points = 200;
  r.profile.stride = 2;
  r.profile.seconds = 0.5;
  r.profile.restarted = true;
  r.profile.improved = true;
  r.version = "tridem test";
  return r;
}

// The other extreme: nothing free (empty sigma and bounds), no map, no profile, no frames,
// every number NaN that may be (rms, the timings), the texts empty.
inline app::FitRecord sparse_fit_record() {
  app::FitRecord r;
  r.present = true;
  const fit::Vector values = {1.0, 70.0, -3.0, 2.0, 0.5, 30.0, 1.0};
  for (int i = 0; i < fit::kParamCount; ++i) r.param[i].value = values[i];
  r.mode = "velocity";
  return r;
}

inline bool same_number(double a, double b) {
  return a == b || (std::isnan(a) && std::isnan(b));
}

inline bool same_numbers(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!same_number(a[k], b[k])) return false;
  return true;
}

// Every stored field of FitRecord (not `present` and `source`), NaN equal to NaN.
inline void check_same_record(const app::FitRecord& a, const app::FitRecord& b) {
  for (int i = 0; i < fit::kParamCount; ++i) {
    INFO("parameter " << fit::param_name(static_cast<fit::Param>(i)));
    CHECK(same_number(a.param[i].value, b.param[i].value));
    CHECK(a.param[i].free == b.param[i].free);
    CHECK(same_number(a.param[i].lower, b.param[i].lower));
    CHECK(same_number(a.param[i].upper, b.param[i].upper));
    CHECK(same_number(a.param[i].sigma, b.param[i].sigma));
  }
  CHECK(a.at_bound == b.at_bound);
  CHECK(a.mode == b.mode);
  CHECK(a.input == b.input);
  CHECK(a.robust == b.robust);
  CHECK(same_number(a.rms, b.rms));
  CHECK(same_number(a.robust_cost, b.robust_cost));
  CHECK(same_number(a.rms_plain, b.rms_plain));
  CHECK(a.n_obs == b.n_obs);
  CHECK(a.evaluations == b.evaluations);
  CHECK(a.covariance_ok == b.covariance_ok);
  CHECK(a.starts_polished == b.starts_polished);
  CHECK(a.converged == b.converged);
  CHECK(a.termination == b.termination);
  CHECK(a.iterations == b.iterations);
  CHECK(same_number(a.seconds, b.seconds));
  CHECK(same_number(a.global_seconds, b.global_seconds));
  CHECK(same_number(a.polish_seconds, b.polish_seconds));
  CHECK(same_number(a.map_seconds, b.map_seconds));
  CHECK(a.frame == b.frame);
  CHECK(a.frames == b.frames);
  CHECK(same_numbers(a.map.ps, b.map.ps));
  CHECK(same_numbers(a.map.apex_deg, b.map.apex_deg));
  REQUIRE(a.map.rms.rows() == b.map.rms.rows());
  REQUIRE(a.map.rms.cols() == b.map.rms.cols());
  for (Eigen::Index i = 0; i < a.map.rms.size(); ++i)
    CHECK(same_number(a.map.rms.data()[i], b.map.rms.data()[i]));
  CHECK(a.map.points == b.map.points);
  CHECK(a.map.stride == b.map.stride);
  CHECK(same_number(a.map.minimum_ps, b.map.minimum_ps));
  CHECK(same_number(a.map.minimum_apex_deg, b.map.minimum_apex_deg));
  CHECK(same_number(a.map.minimum_rms, b.map.minimum_rms));
  CHECK(a.map.minimum_converged == b.map.minimum_converged);
  CHECK(same_number(a.map.best_fit_rms, b.map.best_fit_rms));
  CHECK(same_numbers(a.profile.ps, b.profile.ps));
  CHECK(same_numbers(a.profile.rms, b.profile.rms));
  CHECK(same_numbers(a.profile.cost, b.profile.cost));
  REQUIRE(a.profile.refitted.size() == b.profile.refitted.size());
  for (std::size_t k = 0; k < a.profile.refitted.size(); ++k)
    for (int i = 0; i < fit::kParamCount; ++i) {
      INFO("profile node " << k << ", parameter " << i);
      CHECK(same_number(a.profile.refitted[k][i], b.profile.refitted[k][i]));
    }
  CHECK(a.profile.converged == b.profile.converged);
  CHECK(a.profile.iterations == b.profile.iterations);
  CHECK(a.profile.points == b.profile.points);
  CHECK(a.profile.stride == b.profile.stride);
  CHECK(same_number(a.profile.seconds, b.profile.seconds));
  CHECK(a.profile.restarted == b.profile.restarted);
  CHECK(a.profile.improved == b.profile.improved);
  CHECK(a.version == b.version);
}

}  // namespace tridem::test
