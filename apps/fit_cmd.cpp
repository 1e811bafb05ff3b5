// `tridem fit`: invert trishear parameters from a DEM run file (correspondences of the free cover
// discs, or a displacement window), a correspondences CSV or a traces CSV. Reads and writes
// files here; the inversion itself is tridem::fit (plain data in, FitResult out). Angles are
// degrees at this interface, radians in the library. Documented in docs/fit.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <hdf5.h>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "fit/fit.hpp"
#include "io/csv.hpp"
#include "io/hdf5.hpp"
#include "io/run_file.hpp"
#include "plot/canvas.hpp"
#include "plot_fit.hpp"
#include "version.hpp"

namespace tridem::app {

namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

struct FitCliOptions {
  std::string run;                 // positional RUN.h5
  std::string frame = "last";
  std::string pairs, traces, bed_elevations, velocity;
  std::optional<double> dip_deg;
  double s = 1.0;
  std::vector<std::string> free, fix, bounds;
  std::string robust = "none";
  bool json = false;
  std::string output;
  bool store = true;               // run-file modes: also write /fit/<name> into the run file
  int evaluations = fit::FitOptions{}.global_evaluations;
  int starts = fit::FitOptions{}.starts;
  int global_points = fit::FitOptions{}.global_points;
  int map_points = fit::FitOptions{}.map_points;
  int profile_points = fit::FitOptions{}.profile_points;
  int increments = fit::FitOptions{}.increments;
  int profile_ps = 0;
  long seed = 1;
  std::string map = "21x21";
  std::string plot, plot_map;      // figures: data with the best-fit model; the misfit map
};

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

// Physical value as reported at this interface (degrees for angles).
double shown(fit::Param p, double v) { return fit::is_angle(p) ? v / kRadPerDeg : v; }
double internal(fit::Param p, double v) { return fit::is_angle(p) ? v * kRadPerDeg : v; }
std::string reported_name(fit::Param p) {
  if (p == fit::kApex) return "apex_deg";
  if (p == fit::kFaultAngle) return "fault_deg";
  return std::string(fit::param_name(p));
}

double parse_number(const std::string& text, const std::string& field) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v)) throw input_error(field, text, "must be a finite number");
  return v;
}

// "tip" stands for tip_x and tip_y.
std::vector<fit::Param> params_named(const std::string& name, const std::string& field) {
  if (name == "tip") return {fit::kTipX, fit::kTipY};
  return {fit::param_from_name(name, field)};
}

// ---- inputs --------------------------------------------------------------------------------

struct Input {
  fit::FitProblem problem;
  std::string description;                 // for the summary
  std::string store_name;                  // run-file modes: /fit/<store_name>
  std::vector<int> bed;                    // bed of each observation, for the figure (may be empty;
                                           // multi-frame: of each disc of one frame)
  std::vector<long> frames;                // run-file mode: the frames fitted (ascending)
  // Mode defaults: reference values and bounds before the user's --fix/--bounds/--free.
  fit::ParameterSet defaults;
  std::set<fit::Param> default_free;
};

struct Extent {
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
};
Extent extent_of(const Eigen::Matrix2Xd& xy) {
  return {xy.row(0).minCoeff(), xy.row(0).maxCoeff(), xy.row(1).minCoeff(), xy.row(1).maxCoeff()};
}

void set_spec(fit::ParameterSet& set, fit::Param p, double value, double lower, double upper) {
  set.spec[p] = {value, lower, upper, false};
}

// Common defaults: p/s 0:5, apex 10:150 deg, s and the fault angle held at --s / the dip.
fit::ParameterSet common_defaults(double dip_deg, double s) {
  fit::ParameterSet set;
  set_spec(set, fit::kPs, 1.0, 0.0, 5.0);
  set_spec(set, fit::kApex, 60 * kRadPerDeg, 10 * kRadPerDeg, 150 * kRadPerDeg);
  const double lo = std::max(5.0, dip_deg - 30.0), hi = std::min(90.0, dip_deg + 30.0);
  set_spec(set, fit::kFaultAngle, dip_deg * kRadPerDeg, lo * kRadPerDeg, hi * kRadPerDeg);
  set_spec(set, fit::kConcentration, s, std::min(0.3, s), std::max(5.0, s));
  return set;
}

// Correspondences: tip within the points' x range and from half their height below to their top;
// slip up to 1.5 x the largest displacement, signed by the mean horizontal motion.
void pairs_defaults(Input& in, double dip_deg, double s) {
  in.defaults = common_defaults(dip_deg, s);
  const Extent e = extent_of(in.problem.pairs.initial);
  const double h = std::max(1.0, e.y_max - e.y_min);
  set_spec(in.defaults, fit::kTipX, 0.5 * (e.x_min + e.x_max), e.x_min, e.x_max);
  set_spec(in.defaults, fit::kTipY, e.y_min, e.y_min - 0.5 * h, e.y_max);
  const Eigen::Matrix2Xd d = in.problem.pairs.observed - in.problem.pairs.initial;
  const double reach = std::max(1e-6, 1.5 * d.colwise().norm().maxCoeff());
  const bool normal = d.row(0).mean() < 0;
  set_spec(in.defaults, fit::kSlip, normal ? -reach / 3 : reach / 3, normal ? -reach : 0.0, normal ? 0.0 : reach);
  in.default_free = {fit::kPs, fit::kApex, fit::kTipX, fit::kTipY, fit::kSlip};
}

Input read_pairs_csv(const FitCliOptions& o) {
  const CsvTable t = read_csv(o.pairs, {"x0", "y0", "x", "y"}, "--pairs");
  if (t.rows() == 0) throw input_error("--pairs", o.pairs, "the file has no data rows (need columns x0,y0,x,y)");
  Input in;
  in.problem.mode = fit::Mode::pairs;
  const auto n = static_cast<Eigen::Index>(t.rows());
  in.problem.pairs.initial.resize(2, n);
  in.problem.pairs.observed.resize(2, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto r = static_cast<std::size_t>(k);
    in.problem.pairs.initial.col(k) << t.column("x0")[r], t.column("y0")[r];
    in.problem.pairs.observed.col(k) << t.column("x")[r], t.column("y")[r];
  }
  in.description = "pairs " + o.pairs;
  pairs_defaults(in, o.dip_deg.value_or(45.0), o.s);
  return in;
}

// --bed-elevations: a CSV file with columns bed,elevation or a list "0=2,1=6".
std::map<int, double> read_bed_elevations(const std::string& text) {
  std::map<int, double> out;
  if (text.empty()) return out;
  auto bed_id = [&](double v, const std::string& where) {
    if (v != std::floor(v) || std::abs(v) > 1e9) throw input_error("--bed-elevations", where, "bed ids must be integers");
    return static_cast<int>(v);
  };
  if (std::filesystem::exists(text)) {
    const CsvTable t = read_csv(text, {"bed", "elevation"}, "--bed-elevations");
    if (t.rows() == 0) throw input_error("--bed-elevations", text, "the file has no data rows (need columns bed,elevation)");
    for (std::size_t r = 0; r < t.rows(); ++r)
      out[bed_id(t.column("bed")[r], text + ": line " + std::to_string(t.line_of_row[r]))] = t.column("elevation")[r];
    return out;
  }
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw input_error("--bed-elevations", item, "expected bed=elevation (or an existing CSV file with columns bed,elevation)");
    out[bed_id(parse_number(item.substr(0, eq), "--bed-elevations bed"), item)] =
        parse_number(item.substr(eq + 1), "--bed-elevations " + item.substr(0, eq));
  }
  return out;
}

Input read_traces_csv(const FitCliOptions& o) {
  const CsvTable t = read_csv(o.traces, {"bed", "x", "y"}, "--traces");
  if (t.rows() == 0) throw input_error("--traces", o.traces, "the file has no data rows (need columns bed,x,y)");
  Input in;
  in.problem.mode = fit::Mode::traces;
  const auto n = static_cast<Eigen::Index>(t.rows());
  in.problem.traces.xy.resize(2, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto r = static_cast<std::size_t>(k);
    const double bed = t.column("bed")[r];
    if (bed != std::floor(bed) || std::abs(bed) > 1e9)
      throw input_error("--traces", o.traces + ": line " + std::to_string(t.line_of_row[r]), "column bed must hold integers");
    in.problem.traces.bed.push_back(static_cast<int>(bed));
    in.problem.traces.xy.col(k) << t.column("x")[r], t.column("y")[r];
  }
  in.problem.traces.elevation = read_bed_elevations(o.bed_elevations);
  in.bed = in.problem.traces.bed;
  for (const auto& [bed, e] : in.problem.traces.elevation)
    if (std::find(in.problem.traces.bed.begin(), in.problem.traces.bed.end(), bed) == in.problem.traces.bed.end())
      throw input_error("--bed-elevations", bed, "no trace in " + o.traces + " has this bed id");
  in.description = "traces " + o.traces;
  const double dip = o.dip_deg.value_or(45.0);
  in.defaults = common_defaults(dip, o.s);
  const Extent e = extent_of(in.problem.traces.xy);
  const double h = std::max(1.0, e.y_max - e.y_min);
  set_spec(in.defaults, fit::kTipX, 0.5 * (e.x_min + e.x_max), e.x_min, e.x_max);
  set_spec(in.defaults, fit::kTipY, e.y_min, e.y_min - 0.5 * h, e.y_max);
  set_spec(in.defaults, fit::kSlip, 0.5 * h, 0.0, h);
  in.default_free = {fit::kPs, fit::kApex, fit::kTipX, fit::kTipY, fit::kSlip};
  return in;
}

long parse_step(const std::string& text, const std::string& field) {
  std::size_t used = 0;
  long v = -1;
  try {
    v = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || v < 0) throw input_error(field, text, "must be a step number >= 0");
  return v;
}

std::string available_frames(const RunData& run) {
  std::string s;
  for (const auto& [step, f] : run.frames) s += (s.empty() ? "" : ", ") + std::to_string(step);
  return s;
}

// Cover thickness of the run: top of the free discs above the basement top.
double cover_thickness(const RunData& run) {
  double top = run.basement_top_y;
  for (Eigen::Index k = 0; k < run.initial_position.cols(); ++k)
    if (run.kind[static_cast<std::size_t>(k)] == 0) top = std::max(top, run.initial_position(1, k));
  return std::max(1.0, top - run.basement_top_y);
}

std::vector<Eigen::Index> free_discs(const RunData& run) {
  std::vector<Eigen::Index> ids;
  for (Eigen::Index k = 0; k < run.initial_position.cols(); ++k)
    if (run.kind[static_cast<std::size_t>(k)] == 0) ids.push_back(k);
  return ids;
}

// --frame: "last", "all", a step, or a comma list of steps and "last"; sorted, unique.
std::vector<long> selected_frames(const FitCliOptions& o, const RunData& run) {
  std::set<long> steps;
  std::stringstream ss(o.frame);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    if (item == "last") {
      steps.insert(run.frames.rbegin()->first);
    } else if (item == "all") {
      for (const auto& [step, f] : run.frames)
        if (f.slip > 0) steps.insert(step);
    } else {
      const long step = parse_step(item, "--frame");
      if (!run.frames.count(step))
        throw input_error("--frame", item, "no such frame in " + o.run + " (frames: " + available_frames(run) + ")");
      steps.insert(step);
    }
  }
  if (steps.empty()) throw input_error("--frame", o.frame, "expected last, all, a frame step or a comma list of them");
  return {steps.begin(), steps.end()};
}

// Run-file mode: every free cover disc, initial position -> its position at each selected frame.
// Several frames are fitted together (one p/s, apex and tip for the whole history): each frame's
// observations carry slip fraction frame slip / last frame slip, and the fitted slip is the last
// frame's. A single frame's p/s trades off against the tip along the fault almost exactly; the
// history separates them (docs/fit.md).
Input read_run_frame(const FitCliOptions& o, const RunData& run) {
  if (run.frames.empty()) throw input_error("RUN", o.run, "the run file has no frames (/frames is empty)");
  const std::vector<long> steps = selected_frames(o, run);
  const RunFrame& last = run.frames.at(steps.back());
  if (steps.size() > 1 && !(last.slip > 0))
    throw input_error("--frame", o.frame, "a multi-frame fit needs the last selected frame to have slip > 0");
  for (long step : steps)
    if (steps.size() > 1 && !(run.frames.at(step).slip > 0))
      throw input_error("--frame", std::to_string(step), "a frame with zero slip cannot join a multi-frame fit");
  const std::vector<Eigen::Index> ids = free_discs(run);
  if (ids.empty()) throw input_error("RUN", o.run, "the run file has no free cover discs (/particles/kind all welded)");
  Input in;
  in.problem.mode = fit::Mode::pairs;
  const auto per_frame = static_cast<Eigen::Index>(ids.size());
  const auto n = per_frame * static_cast<Eigen::Index>(steps.size());
  in.problem.pairs.initial.resize(2, n);
  in.problem.pairs.observed.resize(2, n);
  if (steps.size() > 1) in.problem.pairs.slip_fraction.resize(n);
  Eigen::Index col = 0;
  for (long step : steps) {
    const RunFrame& frame = run.frames.at(step);
    for (std::size_t k = 0; k < ids.size(); ++k, ++col) {
      in.problem.pairs.initial.col(col) = run.initial_position.col(ids[k]);
      in.problem.pairs.observed.col(col) = frame.position.col(ids[k]);
      if (steps.size() > 1) in.problem.pairs.slip_fraction(col) = frame.slip / last.slip;
    }
  }
  if (run.bed.size() == run.kind.size())
    for (std::size_t k = 0; k < ids.size(); ++k) in.bed.push_back(run.bed[static_cast<std::size_t>(ids[k])]);
  in.frames = steps;
  if (steps.size() == 1) {
    in.description = o.run + " frame " + std::to_string(steps.back()) + " (slip " + std::to_string(last.slip) + ")";
    in.store_name = std::to_string(steps.back());
  } else {
    in.description = o.run + " frames";
    in.store_name = "frames";
    for (long step : steps) {
      in.description += " " + std::to_string(step);
      in.store_name += "_" + std::to_string(step);
    }
    in.description += " (slip " + std::to_string(last.slip) + " at the last)";
  }
  // The run's own dip, tip and slip are the reference values (and the fixed values unless freed).
  const double dip = o.dip_deg.value_or(run.fault_dip_deg);
  in.defaults = common_defaults(dip, o.s);
  const double t = cover_thickness(run);
  set_spec(in.defaults, fit::kTipX, run.tip_x, run.tip_x - t, run.tip_x + t);
  // The effective trishear tip of a DEM fold can lie well below the cover base (a zone already
  // wide there): down to one cover thickness.
  set_spec(in.defaults, fit::kTipY, run.tip_y, run.tip_y - t, run.tip_y + 0.5 * t);
  const double slip = last.slip;
  set_spec(in.defaults, fit::kSlip, slip, std::min(0.5 * slip, 1.5 * slip), std::max(0.5 * slip, 1.5 * slip));
  in.default_free = {fit::kPs, fit::kApex, fit::kTipX, fit::kTipY, fit::kSlip};
  return in;
}

// Positions at `step`: a stored frame, else frame b minus the window's displacement, else a
// linear interpolation in step between the bracketing stored states (step 0 = initial).
Eigen::Matrix2Xd positions_at(const RunData& run, long a, long b, const Eigen::Matrix2Xd& d) {
  if (auto it = run.frames.find(a); it != run.frames.end()) return it->second.position;
  if (auto it = run.frames.find(b); it != run.frames.end()) return it->second.position - d;
  long lo_step = 0;
  const Eigen::Matrix2Xd* lo = &run.initial_position;
  for (const auto& [s, f] : run.frames) {
    if (s < a) {
      lo_step = s;
      lo = &f.position;
    } else {
      const double w = static_cast<double>(a - lo_step) / static_cast<double>(s - lo_step);
      return (1 - w) * *lo + w * f.position;
    }
  }
  return *lo;  // after the last frame: the closest state there is
}

Input read_run_velocity(const FitCliOptions& o, const RunData& run) {
  const auto us = o.velocity.find('_');
  if (us == std::string::npos) throw input_error("--velocity", o.velocity, "expected a window a_b, e.g. 132000_165000");
  const long a = parse_step(o.velocity.substr(0, us), "--velocity");
  const long b = parse_step(o.velocity.substr(us + 1), "--velocity");
  const auto it = run.displacement.find({a, b});
  if (it == run.displacement.end()) {
    std::string have;
    for (const auto& [w, d] : run.displacement) have += (have.empty() ? "" : ", ") + std::to_string(w.first) + "_" + std::to_string(w.second);
    throw input_error("--velocity", o.velocity, "no such displacement window in " + o.run + " (windows: " + (have.empty() ? "none" : have) + ")");
  }
  const Eigen::Matrix2Xd& d = it->second;
  const Eigen::Matrix2Xd start = positions_at(run, a, b, d);
  const std::vector<Eigen::Index> ids = free_discs(run);
  if (ids.empty()) throw input_error("RUN", o.run, "the run file has no free cover discs (/particles/kind all welded)");
  Input in;
  in.problem.mode = fit::Mode::velocity;
  in.problem.velocity.position.resize(2, static_cast<Eigen::Index>(ids.size()));
  in.problem.velocity.displacement.resize(2, static_cast<Eigen::Index>(ids.size()));
  for (std::size_t k = 0; k < ids.size(); ++k) {
    in.problem.velocity.position.col(static_cast<Eigen::Index>(k)) = start.col(ids[k]);
    in.problem.velocity.displacement.col(static_cast<Eigen::Index>(k)) = d.col(ids[k]);
  }
  in.description = o.run + " displacement " + o.velocity;
  in.store_name = "velocity_" + o.velocity;
  const double dip = o.dip_deg.value_or(run.fault_dip_deg);
  in.defaults = common_defaults(dip, o.s);
  // Reference tip: the tracked tip nearest the window's middle, else the basement tip.
  double tx = run.tip_x, ty = run.tip_y;
  const double mid = 0.5 * static_cast<double>(a + b);
  double best = 1e300;
  for (std::size_t k = 0; k < run.tip.step.size(); ++k) {
    const double dist = std::abs(static_cast<double>(run.tip.step[k]) - mid);
    if (dist < best) { best = dist; tx = run.tip.x[k]; ty = run.tip.y[k]; }
  }
  const Extent e = extent_of(in.problem.velocity.position);
  set_spec(in.defaults, fit::kTipX, std::clamp(tx, e.x_min, e.x_max), e.x_min, e.x_max);
  set_spec(in.defaults, fit::kTipY, std::clamp(ty, run.basement_top_y, e.y_max), run.basement_top_y, e.y_max);
  const double increment = static_cast<double>(b - a) * run.slip_per_step;
  set_spec(in.defaults, fit::kSlip, increment, 0.5 * std::min(increment, 2 * increment), 1.5 * std::max(increment, 0.5 * increment));
  if (increment == 0) set_spec(in.defaults, fit::kSlip, 0, 0, 1);
  in.default_free = {fit::kTipX, fit::kTipY, fit::kApex};
  return in;
}

// ---- parameters from --free / --fix / --bounds -------------------------------------------

fit::ParameterSet resolve_parameters(const Input& in, const FitCliOptions& o) {
  fit::ParameterSet set = in.defaults;
  std::set<fit::Param> free = in.default_free;
  if (!o.free.empty()) {
    free.clear();
    for (const auto& name : o.free)
      for (fit::Param p : params_named(name, "--free")) free.insert(p);
  }
  if (o.dip_deg && !std::isfinite(*o.dip_deg)) throw input_error("--dip", *o.dip_deg, "must be a finite number");
  std::set<fit::Param> explicit_bounds;
  for (const auto& item : o.bounds) {
    const auto eq = item.find('='), colon = item.find(':');
    if (eq == std::string::npos || colon == std::string::npos || colon < eq)
      throw input_error("--bounds", item, "expected name=lower:upper, e.g. ps=0:5 (angles in degrees)");
    const std::string name = item.substr(0, eq);
    if (name == "tip") throw input_error("--bounds", item, "give tip_x and tip_y bounds separately");
    const fit::Param p = fit::param_from_name(name, "--bounds");
    const double lo = parse_number(item.substr(eq + 1, colon - eq - 1), "--bounds " + name + " lower");
    const double hi = parse_number(item.substr(colon + 1), "--bounds " + name + " upper");
    if (!(lo < hi)) throw input_error("--bounds", item, "lower bound must be below the upper bound");
    set.spec[p].lower = internal(p, lo);
    set.spec[p].upper = internal(p, hi);
    explicit_bounds.insert(p);
  }
  std::set<fit::Param> fixed;
  for (const auto& item : o.fix) {
    const auto eq = item.find('=');
    const std::string name = item.substr(0, eq);
    for (fit::Param p : params_named(name, "--fix")) {
      if (eq != std::string::npos) {
        if (name == "tip") throw input_error("--fix", item, "fix tip_x and tip_y separately (or --fix tip to hold the default tip)");
        set.spec[p].value = internal(p, parse_number(item.substr(eq + 1), "--fix " + name));
      }
      if (explicit_bounds.count(p) && (set.spec[p].value < set.spec[p].lower || set.spec[p].value > set.spec[p].upper))
        throw input_error("--fix", item, "the fixed value lies outside the --bounds given for " + name);
      fixed.insert(p);
      free.erase(p);
    }
  }
  if (!o.free.empty())
    for (fit::Param p : fixed)
      for (const auto& name : o.free)
        for (fit::Param q : params_named(name, "--free"))
          if (p == q) throw input_error("--free", name, "is also given to --fix");
  for (int i = 0; i < fit::kParamCount; ++i) {
    const auto p = static_cast<fit::Param>(i);
    set.spec[p].free = free.count(p) > 0;
    // A reference value outside user bounds moves to their middle.
    if (set.spec[p].free && (set.spec[p].value < set.spec[p].lower || set.spec[p].value > set.spec[p].upper))
      set.spec[p].value = 0.5 * (set.spec[p].lower + set.spec[p].upper);
  }
  if (set.free_count() == 0) throw input_error("--free", "(none)", "at least one parameter must be free");
  // Library rules (domains, bounds), quoted with the CLI's degrees.
  set.validate();
  return set;
}

fit::FitOptions solver_options(const FitCliOptions& o) {
  fit::FitOptions opt;
  opt.loss = fit::parse_robust_loss(o.robust, "--robust");
  if (o.evaluations < 0) throw input_error("--evaluations", o.evaluations, "must be >= 0");
  if (o.starts < 1) throw input_error("--starts", o.starts, "must be >= 1");
  if (o.global_points < 1) throw input_error("--global-points", o.global_points, "must be >= 1");
  if (o.map_points < 1) throw input_error("--map-points", o.map_points, "must be >= 1");
  if (o.profile_points < 1) throw input_error("--profile-points", o.profile_points, "must be >= 1");
  if (o.increments < 1) throw input_error("--increments", o.increments, "must be >= 1");
  if (o.seed < 0) throw input_error("--seed", o.seed, "must be >= 0");
  opt.global_evaluations = o.evaluations;
  opt.starts = o.starts;
  opt.global_points = o.global_points;
  opt.map_points = o.map_points;
  opt.profile_points = o.profile_points;
  opt.increments = o.increments;
  opt.global_increments = std::max(1, o.increments / 2);
  opt.seed = static_cast<std::uint64_t>(o.seed);
  if (o.profile_ps < 0 || o.profile_ps == 1 || o.profile_ps > 1000)
    throw input_error("--profile-ps", o.profile_ps, "must be 0 (none) or a node count in [2, 1000]");
  opt.profile_ps = o.profile_ps;
  if (o.map == "0" || o.map == "none") {
    opt.map_ps = opt.map_apex = 0;
  } else {
    const auto x = o.map.find('x');
    if (x == std::string::npos) throw input_error("--map", o.map, "expected NPSxNAPEX (e.g. 21x21) or 0");
    const double a = parse_number(o.map.substr(0, x), "--map"), b = parse_number(o.map.substr(x + 1), "--map");
    if (a < 2 || b < 2 || a > 1000 || b > 1000 || a != std::floor(a) || b != std::floor(b))
      throw input_error("--map", o.map, "grid sizes must be integers in [2, 1000]");
    opt.map_ps = static_cast<int>(a);
    opt.map_apex = static_cast<int>(b);
  }
  return opt;
}

// ---- output -------------------------------------------------------------------------------

nlohmann::json result_json(const Input& in, const fit::FitOptions& opt, const fit::FitResult& r) {
  using nlohmann::json;
  json j;
  const fit::ParameterSet& set = in.problem.parameters;
  for (int i = 0; i < fit::kParamCount; ++i) {
    const auto p = static_cast<fit::Param>(i);
    j[reported_name(p)] = shown(p, r.values[p]);
  }
  json sigma = json::object();
  json free = json::array();
  json bounds = json::object();
  for (int i = 0; i < fit::kParamCount; ++i) {
    const auto p = static_cast<fit::Param>(i);
    if (!set.spec[p].free) continue;
    free.push_back(std::string(fit::param_name(p)));
    bounds[reported_name(p)] = {shown(p, set.spec[p].lower), shown(p, set.spec[p].upper)};
    sigma[reported_name(p)] = std::isfinite(r.sigma[p]) ? json(shown(p, r.sigma[p])) : json(nullptr);
  }
  j["sigma"] = sigma;
  j["at_bound"] = at_bound(set, r.values);
  j["rms"] = r.rms;
  j["n_obs"] = r.n_obs;
  j["evaluations"] = r.evaluations;
  j["seconds"] = r.seconds;
  j["mode"] = std::string(fit::mode_name(in.problem.mode));
  j["input"] = in.description;
  j["free"] = free;
  j["bounds"] = bounds;
  j["robust"] = fit::to_string(opt.loss);
  j["robust_cost"] = r.robust_cost;
  j["covariance_ok"] = r.covariance_ok;
  j["global_seconds"] = r.global_seconds;
  j["polish_seconds"] = r.polish_seconds;
  j["map_seconds"] = r.map_seconds;
  j["starts_polished"] = r.starts_polished;
  j["termination"] = r.termination;
  j["version"] = std::string(kVersion);
  if (!r.map.ps.empty()) {
    json rows = json::array();
    for (Eigen::Index i = 0; i < r.map.rms.rows(); ++i) {
      json row = json::array();
      for (Eigen::Index k = 0; k < r.map.rms.cols(); ++k) row.push_back(r.map.rms(i, k));
      rows.push_back(row);
    }
    json apex = json::array();
    for (double a : r.map.apex) apex.push_back(a / kRadPerDeg);
    j["misfit_map"] = {{"ps", r.map.ps}, {"apex_deg", apex}, {"rms", rows}, {"points", r.map.points}};
  }
  if (!in.frames.empty()) {
    j["frame"] = in.frames.back();
    j["frames"] = in.frames;
  }
  if (!r.profile.ps.empty()) {
    json nodes = json::array();
    for (const auto& v : r.profile.values) {
      json node = json::object();
      for (int i = 0; i < fit::kParamCount; ++i) {
        const auto p = static_cast<fit::Param>(i);
        if (set.spec[p].free && p != fit::kPs) node[reported_name(p)] = shown(p, v[p]);
      }
      nodes.push_back(node);
    }
    j["ps_profile"] = {{"ps", r.profile.ps}, {"rms", r.profile.rms}, {"cost", r.profile.cost}, {"points", r.profile.points}, {"refitted", nodes}};
    j["profile_seconds"] = r.profile_seconds;
    j["profile_restarted"] = r.profile_restarted;
    j["profile_improved"] = r.profile_improved;
  }
  return j;
}

void print_summary(std::ostream& out, const Input& in, const fit::FitResult& r) {
  const fit::ParameterSet& set = in.problem.parameters;
  out << "tridem fit: " << in.description << " (" << fit::mode_name(in.problem.mode) << " mode, " << r.n_obs
      << " observations)\n";
  char line[160];
  std::snprintf(line, sizeof line, "  %-10s %14s %12s  %s\n", "parameter", "value", "sigma", "status");
  out << line;
  for (int i = 0; i < fit::kParamCount; ++i) {
    const auto p = static_cast<fit::Param>(i);
    if (in.problem.mode == fit::Mode::velocity && p == fit::kPs) continue;
    const bool f = set.spec[p].free;
    char sig[32] = "-";
    if (f && std::isfinite(r.sigma[p])) std::snprintf(sig, sizeof sig, "%.4g", shown(p, r.sigma[p]));
    std::string status = f ? "free" : "fixed";
    if (f) {
      char b[64];
      std::snprintf(b, sizeof b, " [%g, %g]", shown(p, set.spec[p].lower), shown(p, set.spec[p].upper));
      status += b;
    }
    std::snprintf(line, sizeof line, "  %-10s %14.6g %12s  %s\n", reported_name(p).c_str(), shown(p, r.values[p]), sig,
                  status.c_str());
    out << line;
  }
  std::snprintf(line, sizeof line, "  rms misfit %.4g (length units), %ld evaluations, %.2f s (global stage %.2f s)\n",
                r.rms, r.evaluations, r.seconds, r.global_seconds);
  out << line;
  if (!r.covariance_ok) out << "  one-sigma unavailable (the Jacobian is rank-deficient at the best fit)\n";
  for (const std::string& name : at_bound(set, r.values))
    out << "  " << name << " sits on its bound: its sigma is not a confidence interval\n";
  if (in.frames.size() == 1 && set.spec[fit::kPs].free && (set.spec[fit::kTipX].free || set.spec[fit::kTipY].free))
    out << "  one frame: p/s trades against the initial tip along the fault; --frame all fits the whole history"
           " (docs/fit.md)\n";
  if (!r.profile.ps.empty()) {
    out << "  p/s profile (others re-fitted on " << r.profile.points << " observations): p/s -> rms\n   ";
    for (std::size_t k = 0; k < r.profile.ps.size(); ++k) {
      std::snprintf(line, sizeof line, " %.3g:%.4g", r.profile.ps[k], r.profile.rms[k]);
      out << line;
    }
    out << '\n';
    if (r.profile_improved) out << "  the profile found a lower misfit than the first best fit: the fit was restarted there\n";
  }
}

h5::Hid h5id(const h5::Group& g) { return g.id(); }

void write_map_dataset(h5::Group& g, const fit::MisfitMap& map) {
  const hsize_t dims[2] = {static_cast<hsize_t>(map.rms.rows()), static_cast<hsize_t>(map.rms.cols())};
  std::vector<double> row_major(static_cast<std::size_t>(dims[0] * dims[1]));
  for (hsize_t i = 0; i < dims[0]; ++i)
    for (hsize_t k = 0; k < dims[1]; ++k)
      row_major[i * dims[1] + k] = map.rms(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k));
  const hid_t space = H5Screate_simple(2, dims, nullptr);
  const hid_t set = H5Dcreate2(static_cast<hid_t>(h5id(g)), "misfit_rms", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT,
                               H5P_DEFAULT, H5P_DEFAULT);
  const herr_t status = set < 0 ? -1 : H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, row_major.data());
  if (set >= 0) H5Dclose(set);
  H5Sclose(space);
  if (status < 0) throw std::runtime_error(g.file_name() + ":" + g.path() + "/misfit_rms: HDF5 write failed");
}

// One fit as an HDF5 group: attributes (the JSON scalars), sigma_<name> attributes, the misfit
// map datasets misfit_ps, misfit_apex_deg, misfit_rms (ps x apex).
void write_fit_group(h5::Group& g, const Input& in, const fit::FitOptions& opt, const fit::FitResult& r) {
  const fit::ParameterSet& set = in.problem.parameters;
  std::string free;
  for (int i = 0; i < fit::kParamCount; ++i) {
    const auto p = static_cast<fit::Param>(i);
    g.set_attr(reported_name(p), shown(p, r.values[p]));
    if (set.spec[p].free) {
      free += (free.empty() ? "" : ",") + std::string(fit::param_name(p));
      g.set_attr("sigma_" + reported_name(p), std::isfinite(r.sigma[p]) ? shown(p, r.sigma[p]) : std::nan(""));
      g.set_attr("lower_" + reported_name(p), shown(p, set.spec[p].lower));
      g.set_attr("upper_" + reported_name(p), shown(p, set.spec[p].upper));
    }
  }
  g.set_attr("free", free);
  {
    std::string bound;
    for (const std::string& name : at_bound(set, r.values)) bound += (bound.empty() ? "" : ",") + name;
    g.set_attr("at_bound", bound);
  }
  g.set_attr("mode", std::string(fit::mode_name(in.problem.mode)));
  g.set_attr("input", in.description);
  g.set_attr("robust", fit::to_string(opt.loss));
  g.set_attr("rms", r.rms);
  g.set_attr("n_obs", static_cast<std::int64_t>(r.n_obs));
  g.set_attr("evaluations", static_cast<std::int64_t>(r.evaluations));
  g.set_attr("seconds", r.seconds);
  g.set_attr("covariance_ok", static_cast<std::int64_t>(r.covariance_ok ? 1 : 0));
  g.set_attr("version", std::string(kVersion));
  if (!in.frames.empty()) {
    g.set_attr("frame", static_cast<std::int64_t>(in.frames.back()));
    std::string frames;
    for (long f : in.frames) frames += (frames.empty() ? "" : ",") + std::to_string(f);
    g.set_attr("frames", frames);
  }
  if (!r.profile.ps.empty()) {
    g.write("profile_ps", r.profile.ps);
    g.write("profile_rms", r.profile.rms);
    g.write("profile_cost", r.profile.cost);
    g.set_attr("profile_points", static_cast<std::int64_t>(r.profile.points));
  }
  if (!r.map.ps.empty()) {
    g.write("misfit_ps", r.map.ps);
    std::vector<double> apex;
    for (double a : r.map.apex) apex.push_back(a / kRadPerDeg);
    g.write("misfit_apex_deg", apex);
    write_map_dataset(g, r.map);
    g.set_attr("misfit_points", static_cast<std::int64_t>(r.map.points));
  }
}

// -o fit.json | fit.h5 (group /fit), written through AtomicOutput.
void write_output(const std::string& path, const Input& in, const fit::FitOptions& opt, const fit::FitResult& r) {
  const std::string ext = std::filesystem::path(path).extension().string();
  AtomicOutput out(path, "-o");
  if (ext == ".json") {
    std::ofstream f(out.temp_path());
    f << result_json(in, opt, r).dump(2) << '\n';
    f.close();
    if (!f) throw std::runtime_error("-o " + path + ": write failed");
  } else {
    {
      h5::File file(out.temp_path().string(), h5::File::Mode::truncate);
      h5::Group g = file.create_group("fit");
      write_fit_group(g, in, opt, r);
    }
  }
  out.commit();
}

// /fit/<name> in the run file. The run file is copied, the copy gets the group and replaces the
// original by rename, so an interrupted write never touches the run's data.
void store_in_run_file(const std::string& run_path, const Input& in, const fit::FitOptions& opt,
                       const fit::FitResult& r) {
  AtomicOutput out(run_path, "RUN");
  std::filesystem::copy_file(run_path, out.temp_path(), std::filesystem::copy_options::overwrite_existing);
  {
    h5::File file(out.temp_path().string(), h5::File::Mode::read_write);
    h5::Group fits = file.require_group("fit");
    if (fits.exists(in.store_name)) H5Ldelete(static_cast<hid_t>(fits.id()), in.store_name.c_str(), H5P_DEFAULT);
    h5::Group g = fits.create_group(in.store_name);
    write_fit_group(g, in, opt, r);
  }
  out.commit();
}

void run_fit(const FitCliOptions& o) {
  const int sources = (o.run.empty() ? 0 : 1) + (o.pairs.empty() ? 0 : 1) + (o.traces.empty() ? 0 : 1);
  if (sources != 1)
    throw input_error("input", sources == 0 ? std::string("(none)") : std::string("several"),
                      "give exactly one of RUN.h5, --pairs f.csv, --traces f.csv");
  if (!o.velocity.empty() && o.run.empty()) throw input_error("--velocity", o.velocity, "needs a run file (RUN.h5)");
  if (!o.bed_elevations.empty() && o.traces.empty())
    throw input_error("--bed-elevations", o.bed_elevations, "applies to --traces only");
  if (!o.output.empty()) {
    const std::string ext = std::filesystem::path(o.output).extension().string();
    if (ext != ".json" && ext != ".h5" && ext != ".hdf5")
      throw input_error("-o", o.output, "must end in .json, .h5 or .hdf5");
  }
  if (!o.plot.empty()) (void)plot::Canvas::format_for(o.plot, "--plot");
  if (!o.plot_map.empty()) (void)plot::Canvas::format_for(o.plot_map, "--plot-map");
  if (!o.plot.empty() && !o.velocity.empty()) throw input_error("--plot", o.plot, "has no figure in velocity mode");
  if (o.dip_deg && !(*o.dip_deg > 0 && *o.dip_deg <= 90)) throw input_error("--dip", *o.dip_deg, "must lie in (0, 90] degrees");
  if (!(o.s > 0) || !std::isfinite(o.s)) throw input_error("--s", o.s, "concentration factor must be > 0");
  const fit::FitOptions opt = solver_options(o);

  Input in;
  std::optional<RunData> run;  // run-file modes: kept for the figure
  if (!o.pairs.empty()) {
    in = read_pairs_csv(o);
  } else if (!o.traces.empty()) {
    in = read_traces_csv(o);
  } else {
    run = read_run_file(o.run, "RUN");
    in = o.velocity.empty() ? read_run_frame(o, *run) : read_run_velocity(o, *run);
  }
  in.problem.parameters = resolve_parameters(in, o);
  in.problem.validate();

  const fit::FitResult r = fit::fit(in.problem, opt);

  if (!o.output.empty()) write_output(o.output, in, opt, r);
  if (!o.plot.empty()) {
    const bool traces = in.problem.mode == fit::Mode::traces;
    if (run && !in.frames.empty()) {
      // Run-file mode: the DEM frame as `tridem plot --figure fit` draws it (basement, welded
      // discs, radii), at the fitted (last) frame.
      FitRecord rec = fit_record(r, "pairs");
      rec.frame = in.frames.back();
      rec.frames = in.frames;
      plot_run_fit_overlay(*run, in.frames.back(), rec, {}, o.plot, "--plot");
    } else if (traces) {
      plot_fit_overlay(in.problem.pairs.initial, in.problem.traces.xy, in.bed, r.values, true, o.plot, r.rms);
    } else {
      plot_fit_overlay(in.problem.pairs.initial, in.problem.pairs.observed, in.bed, r.values, false, o.plot, r.rms);
    }
  }
  if (!o.plot_map.empty()) {
    if (r.map.ps.empty())
      std::cerr << "tridem fit: no misfit map to draw (needs ps and apex free, --map not 0, not velocity mode)\n";
    else
      plot_misfit_map(r.map, r.values, o.plot_map);
  }
  if (!o.run.empty() && o.store) store_in_run_file(o.run, in, opt, r);
  if (o.json)
    std::cout << result_json(in, opt, r).dump(2) << '\n';
  else
    print_summary(std::cout, in, r);
}

}  // namespace

void add_fit_command(CLI::App& root) {
  auto o = std::make_shared<FitCliOptions>();
  CLI::App* cmd = root.add_subcommand(
      "fit", "Invert trishear parameters (p/s, apex, tip, slip, ...) from a DEM run, correspondences or traces");
  cmd->add_option("run", o->run, "DEM run file from `tridem simulate` (free cover discs, initial -> frame)");
  cmd->add_option("--frame", o->frame,
                  "run-file mode: frame step to fit, last, all (every frame with slip > 0, fitted together) or a "
                  "comma list")
      ->capture_default_str();
  cmd->add_option("--pairs", o->pairs, "correspondences CSV, columns x0,y0,x,y");
  cmd->add_option("--traces", o->traces, "deformed horizons CSV, columns bed,x,y");
  cmd->add_option("--bed-elevations", o->bed_elevations,
                  "traces mode: known restored elevations, bed=elevation list or CSV with columns bed,elevation");
  cmd->add_option("--velocity", o->velocity, "run-file mode: fit the instantaneous field to displacement window a_b");
  cmd->add_option("--dip", o->dip_deg, "fault angle in the cover [deg] held unless freed (default: the run's dip, else 45)");
  cmd->add_option("--s", o->s, "concentration factor held unless freed")->capture_default_str();
  cmd->add_option("--free", o->free, "free parameters: ps, apex, tip (= tip_x,tip_y), tip_x, tip_y, slip, fault, s")
      ->delimiter(',');
  cmd->add_option("--fix", o->fix, "fixed parameters name=value (angles in degrees) or name (hold the default)")
      ->delimiter(',');
  cmd->add_option("--bounds", o->bounds, "bounds name=lower:upper (angles in degrees), e.g. ps=0:5,apex=10:150")
      ->delimiter(',');
  cmd->add_option("--robust", o->robust, "robust loss none | huber|soft_l1|cauchy|arctan|tukey:<scale>")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print the result as JSON instead of the summary table");
  cmd->add_option("-o,--output", o->output, "also write the result to fit.json or fit.h5");
  cmd->add_flag("!--no-store", o->store, "run-file modes: do not add /fit/<frame> to the run file");
  cmd->add_option("--evaluations", o->evaluations, "global-stage objective evaluations (0: polish only)")
      ->capture_default_str();
  cmd->add_option("--starts", o->starts, "distinct global points polished by Ceres")->capture_default_str();
  cmd->add_option("--global-points", o->global_points, "observations used by the global stage")->capture_default_str();
  cmd->add_option("--map-points", o->map_points, "observations used per misfit-map node (evenly strided)")
      ->capture_default_str();
  cmd->add_option("--profile-points", o->profile_points, "observations used by the p/s profile (evenly strided)")
      ->capture_default_str();
  cmd->add_option("--increments", o->increments, "trishear slip increments of the forward model")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "global-stage random seed")->capture_default_str();
  cmd->add_option("--profile-ps", o->profile_ps,
                  "p/s profile: nodes over the p/s bounds, others re-fitted at each (0: none)")
      ->capture_default_str();
  cmd->add_option("--map", o->map, "misfit map grid over (ps, apex): NPSxNAPEX, or 0 for none")->capture_default_str();
  cmd->add_option("--plot", o->plot, "figure (.png/.svg/.pdf): the data with the best-fit trishear model overlaid");
  cmd->add_option("--plot-map", o->plot_map, "figure (.png/.svg/.pdf) of the (ps, apex) misfit map");
  cmd->callback([o] { run_fit(*o); });
}

}  // namespace tridem::app
