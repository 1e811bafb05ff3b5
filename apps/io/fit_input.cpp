#include "io/fit_input.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "common/errors.hpp"
#include "common/format.hpp"
#include "common/limits.hpp"
#include "common/steps.hpp"
#include "dem/measures.hpp"
#include "fit/defaults.hpp"
#include "fit/observations.hpp"
#include "io/csv.hpp"
#include "io/run_reader.hpp"
#include "trishear/angles.hpp"

namespace tridem::app {

namespace {

// ---- flags ------------------------------------------------------------------------------------

// A flag's value in the library's units (radians for angles).
double internal(fit::Param p, double v) {
  return fit::is_angle(p) ? trishear::radians_from_degrees(v) : v;
}

// A step of --frame or --velocity.
long step_flag(const std::string& text, const std::string& field) {
  if (const std::optional<long> step = step_number(text)) return *step;
  throw input_error(field, text, "must be a step number >= 0");
}

// A length flag value (an elevation, a tip coordinate, a slip): a finite number within
// +-kMaxCoordinate (common/limits.hpp).
double parse_length(const std::string& text, const std::string& field) {
  const double v = parse_number(text, field);
  if (std::abs(v) > kMaxCoordinate)
    throw input_error(field, text, "must lie within +-1e6 length units");
  return v;
}

// A --fix or --bounds value of `p`: angles are checked against their domains by the library
// (fit::ParameterSet::validate); lengths, p/s and s must also lie within +-kMaxCoordinate (p/s
// times the slip is the tip's propagation, a length).
double parse_value(fit::Param p, const std::string& text, const std::string& field) {
  if (fit::is_angle(p)) return parse_number(text, field);
  const double v = parse_number(text, field);
  if (std::abs(v) > kMaxCoordinate) throw input_error(field, text, "must lie within +-1e6");
  return v;
}

// "tip" stands for tip_x and tip_y.
std::vector<fit::Param> params_named(const std::string& name, const std::string& field) {
  if (name == "tip") return {fit::kTipX, fit::kTipY};
  return {fit::param_from_name(name, field)};
}

// A FitInput while it is read: with the mode's default parameters (fit/defaults.hpp: values,
// bounds and the free set), before the user's --fix/--bounds/--free.
struct Input : FitInput {
  fit::ParameterSet defaults;
};

// The default tip search spans the points' x range, which must not be empty.
void require_width(const Eigen::Matrix2Xd& xy, const std::string& field, const std::string& file,
                   const std::string& column) {
  const double x_min = xy.row(0).minCoeff(), x_max = xy.row(0).maxCoeff();
  if (!(x_max > x_min))
    throw input_error(field, file,
                      "every point has the same " + column + " (" + std::to_string(x_min) +
                          "): the points must span a width in x");
}

// ---- CSV modes --------------------------------------------------------------------------------

Input read_pairs_csv(const FitInputOptions& o) {
  const CsvTable t = read_csv(o.pairs, {"x0", "y0", "x", "y"}, "--pairs");
  if (t.rows() == 0)
    throw input_error("--pairs", o.pairs, "the file has no data rows (need columns x0,y0,x,y)");
  check_coordinates(t, {"x0", "y0", "x", "y"}, o.pairs, "--pairs");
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
  require_width(in.problem.pairs.initial, "--pairs", o.pairs, "x0");
  in.defaults = fit::pairs_defaults(in.problem.pairs, o.dip_deg.value_or(45.0), o.s);
  return in;
}

// --bed-elevations: a CSV file with columns bed,elevation or a list "0=2,1=6".
std::map<int, double> read_bed_elevations(const std::string& text) {
  std::map<int, double> out;
  if (text.empty()) return out;
  auto bed_id = [&](double v, const std::string& where) {
    if (v != std::floor(v) || std::abs(v) > 1e9)
      throw input_error("--bed-elevations", where, "bed ids must be integers");
    return static_cast<int>(v);
  };
  if (std::filesystem::exists(text)) {
    const CsvTable t = read_csv(text, {"bed", "elevation"}, "--bed-elevations");
    if (t.rows() == 0)
      throw input_error("--bed-elevations", text,
                        "the file has no data rows (need columns bed,elevation)");
    check_coordinates(t, {"elevation"}, text, "--bed-elevations");
    for (std::size_t r = 0; r < t.rows(); ++r)
      out[bed_id(t.column("bed")[r], text + ": line " + std::to_string(t.line_of_row[r]))] =
          t.column("elevation")[r];
    return out;
  }
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw input_error(
          "--bed-elevations", item,
          "expected bed=elevation (or an existing CSV file with columns bed,elevation)");
    out[bed_id(parse_number(item.substr(0, eq), "--bed-elevations bed"), item)] =
        parse_length(item.substr(eq + 1), "--bed-elevations " + item.substr(0, eq));
  }
  return out;
}

// A traces CSV (--traces: bed,x,y and an optional deposition_slip, empty for a pre-growth bed;
// --growth-traces: bed,deposition_slip,x,y, every row a growth bed). A bed's rows must agree on
// its deposition slip.
fit::Traces traces_from_csv(const std::string& file, const std::string& field, bool growth_only) {
  const std::vector<std::string> columns =
      growth_only ? std::vector<std::string>{"bed", "deposition_slip", "x", "y"}
                  : std::vector<std::string>{"bed", "x", "y"};
  const CsvTable t = read_csv(
      file, columns, field,
      growth_only ? std::vector<std::string>{} : std::vector<std::string>{"deposition_slip"});
  if (t.rows() == 0)
    throw input_error(field, file,
                      growth_only
                          ? "the file has no data rows (need columns bed,deposition_slip,x,y)"
                          : "the file has no data rows (need columns bed,x,y)");
  check_coordinates(t, {"x", "y"}, file, field);
  const bool slips = t.has("deposition_slip");
  fit::Traces traces;
  const auto n = static_cast<Eigen::Index>(t.rows());
  traces.xy.resize(2, n);
  std::map<int, std::pair<double, std::size_t>> first;  // bed -> (deposition slip or NaN, its line)
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto r = static_cast<std::size_t>(k);
    const double bed = t.column("bed")[r];
    if (bed != std::floor(bed) || std::abs(bed) > 1e9)
      throw input_error(field, file + ": line " + std::to_string(t.line_of_row[r]),
                        "column bed must hold integers");
    traces.bed.push_back(static_cast<int>(bed));
    traces.xy.col(k) << t.column("x")[r], t.column("y")[r];
    if (!slips) continue;
    const double d = t.column("deposition_slip")[r];
    const std::string at = file + ": line " + std::to_string(t.line_of_row[r]);
    if (std::abs(d) > kMaxCoordinate)
      throw input_error(field, at, "column deposition_slip must lie within +-1e6 length units");
    const auto [it, fresh] = first.try_emplace(static_cast<int>(bed), d, t.line_of_row[r]);
    const bool same = std::isnan(d) ? std::isnan(it->second.first) : d == it->second.first;
    if (!fresh && !same)
      throw input_error(field, at,
                        "column deposition_slip: bed " + std::to_string(static_cast<int>(bed)) +
                            " has another deposition slip on line " +
                            std::to_string(it->second.second) +
                            " (a bed's rows must agree; empty: a pre-growth bed)");
  }
  for (const auto& [bed, d] : first)
    if (!std::isnan(d.first)) traces.deposition_slip[bed] = d.first;
  return traces;
}

Input read_traces_csv(const FitInputOptions& o) {
  Input in;
  in.problem.mode = fit::Mode::traces;
  in.problem.traces = traces_from_csv(o.traces, "--traces", false);
  in.problem.traces.elevation = read_bed_elevations(o.bed_elevations);
  in.bed = in.problem.traces.bed;
  for (const auto& [bed, e] : in.problem.traces.elevation)
    if (std::find(in.problem.traces.bed.begin(), in.problem.traces.bed.end(), bed) ==
        in.problem.traces.bed.end())
      throw input_error("--bed-elevations", bed, "no trace in " + o.traces + " has this bed id");
  in.description = "traces " + o.traces;
  require_width(in.problem.traces.xy, "--traces", o.traces, "x");
  in.defaults = fit::traces_defaults(in.problem.traces, o.dip_deg.value_or(45.0), o.s);
  return in;
}

// ---- the run file: its frames as the fit's arrays ----------------------------------------------
// Where a fit reads a run's frames (with growth_observations below, which reads the growth beds'
// tops of one): positions stay in the run's image, the fit library (fit/observations.hpp) gets
// views of them, and a window's start states through state_positions, only those it uses.

std::vector<long> frame_steps(const RunData& run) {
  std::vector<long> steps;
  for (const auto& [step, f] : run.frames) steps.push_back(step);
  return steps;
}

// The fitted frames of `run` at `steps` (ascending).
std::vector<fit::FrameView> frame_views(const RunData& run, const std::vector<long>& steps) {
  std::vector<fit::FrameView> frames;
  for (long step : steps) {
    const RunFrame& f = run.frames.at(step);
    frames.push_back({step, f.slip, &f.position});
  }
  return frames;
}

// A stored state's positions: a frame's, else (step 0) the initial ones.
fit::StatePositions state_positions(const RunData& run) {
  return [&run](long step) -> const Eigen::Matrix2Xd& {
    if (const auto it = run.frames.find(step); it != run.frames.end()) return it->second.position;
    return run.initial_position;
  };
}

// The free growth discs of a growth run, in id order, with the step and slip of their bonding
// (deposited_step + growth_settle_steps; /particles/initial_position holds them then).
std::vector<fit::BondedDisc> bonded_discs(const RunData& run) {
  std::vector<fit::BondedDisc> discs;
  for (std::size_t k = 0; k < run.deposited_step.size(); ++k) {
    if (run.deposited_step[k] < 0 || run.kind[k] != 0) continue;
    const long bonded = run.deposited_step[k] + run.growth_settle_steps;
    discs.push_back({static_cast<Eigen::Index>(k), bonded, slip_between(run, 0, bonded)});
  }
  return discs;
}

// Whether a frame has slipped in the run's sense (slip > 0 reverse, < 0 normal).
bool slipped(const RunData& run, const RunFrameInfo& f) {
  return f.slip * dem::slip_sign(run.sense) > 0;
}

// --frame: "last", "all", a step, or a comma list of steps and "last"; sorted, unique. From the
// frames' attributes: the fit reads the arrays of these frames only.
std::vector<long> selected_frames(const FitInputOptions& o, const RunReader& run) {
  std::set<long> steps;
  std::stringstream ss(o.frame);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    if (item == "last") {
      steps.insert(run.frames().rbegin()->first);
    } else if (item == "all") {
      for (const auto& [step, f] : run.frames())
        if (slipped(run.header(), f)) steps.insert(step);
    } else {
      const long step = step_flag(item, "--frame");
      if (!run.has_frame(step))
        throw input_error("--frame", item,
                          "no such frame in " + o.run + " (frames: " + run.frame_list() + ")");
      steps.insert(step);
    }
  }
  if (steps.empty())
    throw input_error("--frame", o.frame,
                      "expected last, all, a frame step or a comma list of them");
  return {steps.begin(), steps.end()};
}

// ---- run-file modes ---------------------------------------------------------------------------

// --growth-traces run: the growth-bed tops of the fitted frame (as `tridem export growth-traces`).
fit::Traces run_growth_traces(const RunData& run, const Input& in, const FitInputOptions& o) {
  if (in.frames.size() != 1)
    throw input_error(
        "--growth-traces", o.growth_traces,
        "takes the run file's growth beds in a fit of one frame (--frame last or a step), not of " +
            std::to_string(in.frames.size()) + " frames");
  if (!has_growth(run))
    throw input_error("--growth-traces", o.growth_traces,
                      o.run + " has no growth strata (/particles/deposited_step)");
  const GrowthObservations g = growth_observations(run, in.frames.back());
  if (g.traces.empty())
    throw input_error("--growth-traces", o.growth_traces,
                      "no growth bed of " + o.run + " was deposited by frame " +
                          std::to_string(in.frames.back()));
  return fit::traces_of(g.traces);
}

// --growth-traces: growth beds added to a --traces fit or a pairs (run-file or --pairs) fit.
void add_growth_traces(Input& in, const FitInputOptions& o, const RunData* run) {
  const bool from_run = o.growth_traces == "run";
  if (from_run && (!run || !o.pairs.empty() || !o.traces.empty()))
    throw input_error("--growth-traces", o.growth_traces,
                      "`run` takes the growth beds of a run-file fit (RUN.h5)");
  const fit::Traces growth = from_run ? run_growth_traces(*run, in, o)
                                      : traces_from_csv(o.growth_traces, "--growth-traces", true);
  fit::Traces& traces = in.problem.traces;
  for (int bed : growth.bed)
    if (std::find(traces.bed.begin(), traces.bed.end(), bed) != traces.bed.end())
      throw input_error("--growth-traces", o.growth_traces,
                        "bed " + std::to_string(bed) +
                            " is also a bed of --traces (growth beds need their own ids)");
  fit::append_traces(traces, growth);
  if (in.problem.mode == fit::Mode::traces) {
    in.bed = traces.bed;
    fit::growth_slip_defaults(in.defaults, traces);
  }
  in.description +=
      from_run ? " + the run's growth-bed tops" : " + growth traces " + o.growth_traces;
}

// --growth-discs: every free growth disc bonded by a fitted frame joins the pairs, from where it
// was bonded at the slip of its bonding step (fit::add_growth_pairs, docs/fit.md "Growth
// strata"). Appended after the pre-growth discs, frame by frame.
void add_growth_discs(Input& in, const FitInputOptions& o, const RunData& run,
                      const std::vector<fit::FrameView>& frames) {
  if (!has_growth(run))
    throw input_error("--growth-discs", o.run,
                      "the run has no growth strata (/particles/deposited_step)");
  if (frames.back().slip == 0)
    throw input_error("--growth-discs", o.frame, "the last fitted frame has no slip");
  const Eigen::Index added =
      fit::add_growth_pairs(in.problem.pairs, run.initial_position, frames, bonded_discs(run));
  if (added == 0)
    throw input_error("--growth-discs", o.frame,
                      "no growth disc of " + o.run + " was bonded by the fitted frame(s)");
  in.description += " + " + std::to_string(added) + " growth-disc observations";
}

// Run-file mode: every free cover disc, initial position -> its position at each selected frame
// (fit::frame_pairs: several frames are fitted together with their slip fractions). `run` holds
// the frames `steps` (selected_frames).
Input read_run_frame(const FitInputOptions& o, const RunData& run, const std::vector<long>& steps) {
  if (run.frames.empty())
    throw input_error("RUN", o.run, "the run file has no frames (/frames is empty)");
  const RunFrame& last = run.frames.at(steps.back());
  if (steps.size() > 1 && !slipped(run, last))
    throw input_error("--frame", o.frame,
                      std::string("a multi-frame fit needs the last selected frame to have slip ") +
                          (run.sense == dem::Sense::normal ? "< 0 (normal fault)" : "> 0"));
  for (long step : steps)
    if (steps.size() > 1 && !slipped(run, run.frames.at(step)))
      throw input_error("--frame", std::to_string(step),
                        "a frame with zero slip cannot join a multi-frame fit");
  const std::vector<Eigen::Index> ids = free_discs(run);
  if (ids.empty())
    throw input_error("RUN", o.run,
                      "the run file has no free cover discs (/particles/kind all welded)");
  const std::vector<fit::FrameView> frames = frame_views(run, steps);
  Input in;
  in.problem.mode = fit::Mode::pairs;
  in.problem.pairs = fit::frame_pairs(run.initial_position, frames, ids);
  if (run.bed.size() == run.kind.size())
    for (std::size_t k = 0; k < ids.size(); ++k)
      in.bed.push_back(run.bed[static_cast<std::size_t>(ids[k])]);
  in.frames = steps;
  if (steps.size() == 1) {
    in.description = o.run + " frame " + std::to_string(steps.back()) + " (slip " +
                     fmt::fixed(last.slip, 6) + ")";
    in.store_name = std::to_string(steps.back());
  } else {
    in.description = o.run + " frames";
    in.store_name = "frames";
    for (long step : steps) {
      in.description += " " + std::to_string(step);
      in.store_name += "_" + std::to_string(step);
    }
    in.description += " (slip " + fmt::fixed(last.slip, 6) + " at the last)";
  }
  if (o.growth_discs) add_growth_discs(in, o, run, frames);
  fit::RunReference reference;
  reference.dip_deg = o.dip_deg.value_or(run.fault_dip_deg);
  reference.tip_x = run.tip_x;
  reference.tip_y = run.tip_y;
  reference.cover_thickness = fit::cover_thickness(run.initial_position, ids, run.basement_top_y);
  reference.slip = last.slip;
  in.defaults = fit::frames_defaults(reference, o.s);
  return in;
}

// The stored states fit::window_observations takes the window's start from: frame a, else frame
// b, else the stored frames bracketing step a (step 0 = the initial positions, always read).
std::vector<long> start_frames(const RunReader& reader, long a, long b) {
  if (reader.has_frame(a)) return {a};
  if (reader.has_frame(b)) return {b};
  std::vector<long> steps;
  const auto after = reader.frames().lower_bound(a);
  if (after != reader.frames().begin()) steps.push_back(std::prev(after)->first);
  if (after != reader.frames().end()) steps.push_back(after->first);
  return steps;
}

Input read_run_velocity(const FitInputOptions& o, const RunReader& reader) {
  const auto us = o.velocity.find('_');
  if (us == std::string::npos)
    throw input_error("--velocity", o.velocity, "expected a window a_b, e.g. 132000_165000");
  const long a = step_flag(o.velocity.substr(0, us), "--velocity");
  const long b = step_flag(o.velocity.substr(us + 1), "--velocity");
  if (!reader.has_window({a, b})) {
    std::string have;
    for (const auto& [wa, wb] : reader.windows())
      have += (have.empty() ? "" : ", ") + std::to_string(wa) + "_" + std::to_string(wb);
    throw input_error("--velocity", o.velocity,
                      "no such displacement window in " + o.run +
                          " (windows: " + (have.empty() ? "none" : have) + ")");
  }
  // The window and the positions of the frames its start is taken from: nothing else is read.
  const RunData run = reader.load(start_frames(reader, a, b), kPositionsOnly, {{a, b}});
  const auto it = run.displacement.find({a, b});
  const std::vector<Eigen::Index> ids = free_discs(run);
  if (ids.empty())
    throw input_error("RUN", o.run,
                      "the run file has no free cover discs (/particles/kind all welded)");
  Input in;
  in.problem.mode = fit::Mode::velocity;
  in.problem.velocity =
      fit::window_observations(a, b, it->second, frame_steps(run), state_positions(run), ids);
  in.description = o.run + " displacement " + o.velocity;
  in.store_name = "velocity_" + o.velocity;
  fit::WindowReference window;
  window.dip_deg = o.dip_deg.value_or(run.fault_dip_deg);
  window.start = a;
  window.end = b;
  window.tip_x = run.tip_x;
  window.tip_y = run.tip_y;
  for (std::size_t k = 0; k < run.tip.step.size(); ++k)
    window.tip_track.push_back({static_cast<long>(run.tip.step[k]), run.tip.x[k], run.tip.y[k]});
  window.basement_top_y = run.basement_top_y;
  window.slip_increment = slip_between(run, a, b);
  in.defaults = fit::window_defaults(in.problem.velocity, window, o.s);
  return in;
}

// ---- parameters from --free / --fix / --bounds -------------------------------------------

fit::ParameterSet resolve_parameters(const Input& in, const FitInputOptions& o) {
  fit::ParameterSet set = in.defaults;
  std::set<fit::Param> free;
  for (int i = 0; i < fit::kParamCount; ++i)
    if (set.spec[static_cast<std::size_t>(i)].free) free.insert(static_cast<fit::Param>(i));
  if (!o.free.empty()) {
    free.clear();
    for (const auto& name : o.free)
      for (fit::Param p : params_named(name, "--free")) free.insert(p);
  }
  if (o.dip_deg && !std::isfinite(*o.dip_deg))
    throw input_error("--dip", *o.dip_deg, "must be a finite number");
  std::set<fit::Param> explicit_bounds;
  for (const auto& item : o.bounds) {
    const auto eq = item.find('='), colon = item.find(':');
    if (eq == std::string::npos || colon == std::string::npos || colon < eq)
      throw input_error("--bounds", item,
                        "expected name=lower:upper, e.g. ps=0:5 (angles in degrees)");
    const std::string name = item.substr(0, eq);
    if (name == "tip")
      throw input_error("--bounds", item, "give tip_x and tip_y bounds separately");
    const fit::Param p = fit::param_from_name(name, "--bounds");
    const double lo =
        parse_value(p, item.substr(eq + 1, colon - eq - 1), "--bounds " + name + " lower");
    const double hi = parse_value(p, item.substr(colon + 1), "--bounds " + name + " upper");
    if (!(lo < hi))
      throw input_error("--bounds", item, "lower bound must be below the upper bound");
    set.spec[p].lower = internal(p, lo);
    set.spec[p].upper = internal(p, hi);
    explicit_bounds.insert(p);
  }
  if (o.ps_min) {  // the paper's bound p/s >= 1 (Finch et al. 2003: the tip outruns the slip)
    if (!(*o.ps_min >= 0 && *o.ps_min < set.spec[fit::kPs].upper))
      throw input_error(
          "--ps-min", *o.ps_min,
          "must lie in [0, the upper p/s bound " + std::to_string(set.spec[fit::kPs].upper) + ")");
    set.spec[fit::kPs].lower = *o.ps_min;
    explicit_bounds.insert(fit::kPs);
  }
  std::set<fit::Param> fixed;
  for (const auto& item : o.fix) {
    const auto eq = item.find('=');
    const std::string name = item.substr(0, eq);
    for (fit::Param p : params_named(name, "--fix")) {
      if (eq != std::string::npos) {
        if (name == "tip")
          throw input_error(
              "--fix", item,
              "fix tip_x and tip_y separately (or --fix tip to hold the default tip)");
        set.spec[p].value = internal(p, parse_value(p, item.substr(eq + 1), "--fix " + name));
      }
      if (explicit_bounds.count(p) &&
          (set.spec[p].value < set.spec[p].lower || set.spec[p].value > set.spec[p].upper))
        throw input_error("--fix", item,
                          "the fixed value lies outside the --bounds given for " + name);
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
    if (set.spec[p].free &&
        (set.spec[p].value < set.spec[p].lower || set.spec[p].value > set.spec[p].upper))
      set.spec[p].value = 0.5 * (set.spec[p].lower + set.spec[p].upper);
  }
  if (set.free_count() == 0)
    throw input_error("--free", "(none)", "at least one parameter must be free");
  // Library rules (domains, bounds), quoted with the CLI's degrees.
  set.validate();
  return set;
}

}  // namespace

double parse_number(const std::string& text, const std::string& field) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v))
    throw input_error(field, text, "must be a finite number");
  return v;
}

namespace {

FitInput finish(Input& in, const FitInputOptions& o, const RunData* run) {
  if (!o.growth_traces.empty()) add_growth_traces(in, o, run);
  in.problem.parameters = resolve_parameters(in, o);
  in.problem.validate();
  return FitInput(std::move(in));
}

}  // namespace

FitInput fit_input_from_run(const FitInputOptions& o, const RunData& run,
                            const std::vector<long>& steps) {
  Input in = read_run_frame(o, run, steps);
  observe_run(in, o, run);
  return finish(in, o, &run);
}

FitInput read_fit_input(const FitInputOptions& o, const RunReader* reader) {
  if (o.observe != "discs" && o.observe != "horizons")
    throw input_error("--observe", o.observe, "expected discs or horizons");
  const bool frame_fit = o.pairs.empty() && o.traces.empty() && o.velocity.empty();
  if (!frame_fit && o.observe != "discs")
    throw input_error("--observe", o.observe, "applies to run-file frame fits (RUN.h5)");
  if (!frame_fit && o.noise_floor)
    throw input_error("--robust", "noise-floor",
                      "the noise floor is measured on a run-file frame fit (RUN.h5)");
  if (frame_fit) {
    const std::vector<long> steps =
        reader->frames().empty() ? std::vector<long>{} : selected_frames(o, *reader);
    const RunData run = reader->load(steps, kPositionsOnly);
    return fit_input_from_run(o, run, steps);
  }
  Input in;
  if (!o.pairs.empty())
    in = read_pairs_csv(o);
  else if (!o.traces.empty())
    in = read_traces_csv(o);
  else
    in = read_run_velocity(o, *reader);
  return finish(in, o, nullptr);
}

}  // namespace tridem::app
