// `tridem fit`: invert trishear parameters from a DEM run file (correspondences of the free cover
// discs, or a displacement window), a correspondences CSV or a traces CSV. Parse the flags, build
// the problem (io/fit_input), fit (tridem::fit: plain data in, FitResult out), then write the
// record (io/fit_record), the summary and the figures (plot/fit_figures). Angles are degrees at
// this interface, radians in the library. Documented in docs/fit.md.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "commands/commands.hpp"
#include "commands/fit_command.hpp"
#include "common/activity.hpp"
#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "common/limits.hpp"
#include "fit/fit.hpp"
#include "io/fit_input.hpp"
#include "io/fit_record.hpp"
#include "io/run_file.hpp"
#include "io/run_reader.hpp"
#include "plot/canvas.hpp"
#include "plot/fit_figures.hpp"

namespace tridem::app {

namespace {

void check_flags(const FitCliOptions& o) {
  const FitInputOptions& in = o.input;
  const int sources =
      (in.run.empty() ? 0 : 1) + (in.pairs.empty() ? 0 : 1) + (in.traces.empty() ? 0 : 1);
  if (sources != 1)
    throw input_error("input", sources == 0 ? std::string("(none)") : std::string("several"),
                      "give exactly one of RUN.h5, --pairs f.csv, --traces f.csv");
  if (!in.velocity.empty() && in.run.empty())
    throw input_error("--velocity", in.velocity, "needs a run file (RUN.h5)");
  if (!in.growth_traces.empty() && !in.velocity.empty())
    throw input_error("--growth-traces", in.growth_traces,
                      "adds to a --traces, --pairs or run-file frame fit, not --velocity");
  if (in.growth_discs && (in.run.empty() || !in.velocity.empty()))
    throw input_error("--growth-discs", "true",
                      "adds a growth run's discs to a run-file frame fit (RUN.h5, not --pairs, "
                      "--traces or --velocity)");
  if (!in.bed_elevations.empty() && in.traces.empty())
    throw input_error("--bed-elevations", in.bed_elevations, "applies to --traces only");
  if (!o.output.empty()) {
    const std::string ext = std::filesystem::path(o.output).extension().string();
    if (ext != ".json" && ext != ".h5" && ext != ".hdf5")
      throw input_error("-o", o.output, "must end in .json, .h5 or .hdf5");
  }
  if (!o.plot.empty()) (void)plot::Canvas::format_for(o.plot, "--plot");
  if (!o.plot_map.empty()) (void)plot::Canvas::format_for(o.plot_map, "--plot-map");
  if (!o.plot.empty() && !in.velocity.empty())
    throw input_error("--plot", o.plot, "has no figure in velocity mode");
  if (in.dip_deg && !(*in.dip_deg > 0 && *in.dip_deg <= 90))
    throw input_error("--dip", *in.dip_deg, "must lie in (0, 90] degrees");
  if (!(in.s > 0) || !std::isfinite(in.s))
    throw input_error("--s", in.s, "concentration factor must be > 0");
  // Every output is checked before the fit, so that a late failure leaves none half written.
  if (!o.output.empty()) AtomicOutput::check_target(o.output, "-o");
  if (!o.plot.empty()) AtomicOutput::check_target(o.plot, "--plot");
  if (!o.plot_map.empty()) AtomicOutput::check_target(o.plot_map, "--plot-map");
}

// Budgets beyond these only cost time (or memory): 400 increments already leave an rms of 2e-8
// on exact synthetic data (docs/fit.md), the default global stage uses 800 evaluations.
constexpr int kMaxEvaluations = 1'000'000;
constexpr int kMaxIncrements = 10'000;

fit::FitOptions solver_options(const FitCliOptions& o) {
  fit::FitOptions opt;
  opt.loss = fit::parse_robust_loss(robust_with_placeholder_scale(o.robust), "--robust");
  if (opt.loss.scale > kMaxCoordinate)
    throw input_error("--robust", o.robust, "the scale must be <= 1e6 length units");
  if (o.evaluations < 0 || o.evaluations > kMaxEvaluations)
    throw input_error("--evaluations", o.evaluations, "must lie in [0, 1000000] (default 800)");
  if (o.starts < 1) throw input_error("--starts", o.starts, "must be >= 1");
  if (o.global_points < 1) throw input_error("--global-points", o.global_points, "must be >= 1");
  if (o.map_points < 0)
    throw input_error("--map-points", o.map_points, "must be >= 0 (0: all the fit's observations)");
  if (o.profile_points < 0)
    throw input_error("--profile-points", o.profile_points,
                      "must be >= 0 (0: all the fit's observations)");
  if (o.increments < 1 || o.increments > kMaxIncrements)
    throw input_error("--increments", o.increments, "must lie in [1, 10000]");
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
    throw input_error("--profile-ps", o.profile_ps,
                      "must be 0 (none) or a node count in [2, 1000]");
  opt.profile_ps = o.profile_ps;
  if (o.map == "0" || o.map == "none") {
    opt.map_ps = opt.map_apex = 0;
  } else {
    const auto x = o.map.find('x');
    if (x == std::string::npos)
      throw input_error("--map", o.map, "expected NPSxNAPEX (e.g. 21x21) or 0");
    const double a = parse_number(o.map.substr(0, x), "--map"),
                 b = parse_number(o.map.substr(x + 1), "--map");
    if (a < 2 || b < 2 || a > 1000 || b > 1000 || a != std::floor(a) || b != std::floor(b))
      throw input_error("--map", o.map, "grid sizes must be integers in [2, 1000]");
    opt.map_ps = static_cast<int>(a);
    opt.map_apex = static_cast<int>(b);
  }
  return opt;
}

// --plot: a run file's frame as `tridem plot --figure fit` draws it (basement, welded discs,
// radii) at the fitted (last) frame (`run` holds it); otherwise the fitted points.
void plot_fitted_data(const std::string& output, const FitInput& in,
                      const std::optional<RunData>& run, const fit::FitResult& r) {
  FitFigureOptions figure;
  figure.rms_on = fitted_observations(r.n_obs, in.frames);
  if (run && !in.frames.empty())
    plot_run_fit_overlay(*run, in.frames.back(), r.values, r.rms, figure, output, "--plot");
  else if (in.problem.mode == fit::Mode::traces)
    plot_fit_overlay(in.problem.pairs.initial, in.problem.traces.xy, in.bed, r.values, true, output,
                     r.rms);
  else
    plot_fit_overlay(in.problem.pairs.initial, in.problem.pairs.observed, in.bed, r.values, false,
                     output, r.rms);
}

// Resamples beyond this only cost time: the percentiles of 10,000 resamples are already good to
// about 1 % of the interval's width.
constexpr int kMaxResamples = 100'000;

fit::BootstrapOptions bootstrap_options(const FitCliOptions& o) {
  if (o.bootstrap < 0 || o.bootstrap > kMaxResamples)
    throw input_error("--bootstrap", o.bootstrap, "must lie in [0, 100000] (0: none)");
  if (o.bootstrap_seed < 0) throw input_error("--bootstrap-seed", o.bootstrap_seed, "must be >= 0");
  fit::BootstrapOptions b;
  b.resamples = std::max(1, o.bootstrap);
  b.seed = static_cast<std::uint64_t>(o.bootstrap_seed);
  if (o.bootstrap_method != "linearized" && o.bootstrap_method != "polish")
    throw input_error("--bootstrap-method", o.bootstrap_method, "must be linearized or polish");
  b.method = fit::parse_bootstrap_method(o.bootstrap_method, "--bootstrap-method");
  return b;
}

}  // namespace

FitRecord run_fit(const FitCliOptions& o) {
  check_flags(o);
  fit::FitOptions opt = solver_options(o);
  const fit::BootstrapOptions boot = bootstrap_options(o);
  // Run-file modes open the run file once, read what the fit (and --plot's figure) uses and close
  // it before the fit: the fit may take minutes, and the record is then stored into the file.
  std::optional<RunData> run;  // --plot of a frame fit: the fitted frame as the figure draws it
  std::optional<Activity> reading(std::in_place, "reading the fit's input");
  FitInputOptions input = o.input;
  input.noise_floor = robust_wants_noise_floor(o.robust);
  const FitInput in = [&] {
    if (input.run.empty()) return read_fit_input(input, nullptr);
    const RunReader reader(input.run, "RUN");
    if (const std::string note = incomplete_note(reader.header(), input.run); !note.empty())
      std::cerr << "tridem fit: note: " << note << '\n';
    FitInput read = read_fit_input(input, &reader);
    if (!o.plot.empty() && !read.frames.empty())
      run = reader.load({read.frames.back()}, kDrawnFrameParts);
    return read;
  }();
  // The record goes into the run file in place: writable, and not held open by another program
  // (checked once the input is read and the file closed, before the fit).
  if (!o.input.run.empty() && o.store) check_fit_store_target(o.input.run, "RUN");

  apply_noise_floor(opt.loss, in);
  reading.reset();
  const Activity fitting("fitting " + in.description + " (" +
                         std::to_string(in.problem.observation_count()) + " observations)");
  const fit::FitResult r = fit::fit(in.problem, opt);

  FitRecord record = make_fit_record(in.problem, opt, r, in.description, in.frames);
  if (o.bootstrap > 0) add_bootstrap(record, fit::bootstrap(in.problem, opt, r, boot));
  record_observation(record, in);
  if (!o.output.empty()) write_fit_file(o.output, record);
  if (!o.plot.empty()) plot_fitted_data(o.plot, in, run, r);
  if (!o.plot_map.empty()) {
    if (r.map.ps.empty())
      std::cerr << "tridem fit: no misfit map to draw (needs ps and apex free, --map not 0, not "
                   "velocity mode)\n";
    else
      plot_misfit_map(r.map, r.values, o.plot_map);
  }
  if (!o.input.run.empty() && o.store) store_fit_in_run_file(o.input.run, in.store_name, record);
  return record;
}

void add_fit_command(CLI::App& root) {
  auto o = std::make_shared<FitCliOptions>();
  CLI::App* cmd = root.add_subcommand("fit",
                                      "Invert trishear parameters (p/s, apex, tip, slip, ...) from "
                                      "a DEM run, correspondences or traces");
  cmd->add_option("run", o->input.run,
                  "DEM run file from `tridem simulate` (free cover discs, initial -> frame)");
  cmd->add_option("--frame", o->input.frame,
                  "run-file mode: frame step to fit, last, all (every frame with slip > 0, fitted "
                  "together) or a "
                  "comma list")
      ->capture_default_str();
  cmd->add_option("--observe", o->input.observe,
                  "run-file frame fit: discs (their pairs) or horizons (the frame's pre-growth "
                  "bed tops, traces mode, one frame)")
      ->capture_default_str();
  cmd->add_option("--pairs", o->input.pairs, "correspondences CSV, columns x0,y0,x,y");
  cmd->add_option("--traces", o->input.traces,
                  "deformed horizons CSV, columns bed,x,y (optional deposition_slip: growth beds; "
                  "empty: pre-growth)");
  cmd->add_option("--growth-traces", o->input.growth_traces,
                  "growth beds CSV, columns bed,deposition_slip,x,y, added to a --traces, --pairs "
                  "or run-file fit; `run`: "
                  "the run file's growth-bed tops at the fitted frame (one-frame run-file fits)");
  cmd->add_flag("--growth-discs", o->input.growth_discs,
                "run-file frame fit of a growth run: its bonded growth discs join the fit, each "
                "from its bonding "
                "position at its bonding slip (default: the pre-growth discs only)");
  cmd->add_option("--bed-elevations", o->input.bed_elevations,
                  "traces mode: known restored elevations, bed=elevation list or CSV with columns "
                  "bed,elevation");
  cmd->add_option("--velocity", o->input.velocity,
                  "run-file mode: fit the instantaneous field to displacement window a_b");
  cmd->add_option(
      "--dip", o->input.dip_deg,
      "fault angle in the cover [deg] held unless freed (default: the run's dip, else 45)");
  cmd->add_option("--s", o->input.s, "concentration factor held unless freed")
      ->capture_default_str();
  cmd->add_option("--free", o->input.free,
                  "free parameters: ps, apex, tip (= tip_x,tip_y), tip_x, tip_y, slip, fault, s")
      ->delimiter(',');
  cmd->add_option("--fix", o->input.fix,
                  "fixed parameters name=value (angles in degrees) or name (hold the default)")
      ->delimiter(',');
  cmd->add_option("--bounds", o->input.bounds,
                  "bounds name=lower:upper (angles in degrees), e.g. ps=0:5,apex=10:150")
      ->delimiter(',');
  cmd->add_option(
      "--ps-min", o->input.ps_min,
      "lower bound of p/s (e.g. 1, the paper's p/s >= 1); overrides the --bounds ps lower bound");
  cmd->add_option(
         "--robust", o->robust,
         "robust loss none | huber|soft_l1|cauchy|arctan|tukey:<scale> (<scale> noise-floor: "
         "2.146 x the run's rigid-block scatter)")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print the result as JSON instead of the summary table");
  cmd->add_option("-o,--output", o->output, "also write the result to fit.json or fit.h5");
  cmd->add_flag("!--no-store", o->store, "run-file modes: do not add /fit/<frame> to the run file");
  cmd->add_option("--evaluations", o->evaluations,
                  "global-stage objective evaluations (0: polish only)")
      ->capture_default_str();
  cmd->add_option("--starts", o->starts, "distinct global points polished by Ceres")
      ->capture_default_str();
  cmd->add_option("--global-points", o->global_points, "observations used by the global stage")
      ->capture_default_str();
  cmd->add_option("--map-points", o->map_points,
                  "observations used per misfit-map node (evenly strided; 0: all the fit's own)")
      ->capture_default_str();
  cmd->add_option("--profile-points", o->profile_points,
                  "observations used by the p/s profile (evenly strided; 0: all the fit's own)")
      ->capture_default_str();
  cmd->add_option("--increments", o->increments, "trishear slip increments of the forward model")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "global-stage random seed")->capture_default_str();
  cmd->add_option("--profile-ps", o->profile_ps,
                  "p/s profile: nodes over the p/s bounds, others re-fitted at each (0: none)")
      ->capture_default_str();
  cmd->add_option("--bootstrap", o->bootstrap,
                  "bootstrap resamples over discs (traces: beds), re-fitted from each distinct "
                  "minimum (0: none; the study uses 200)")
      ->capture_default_str();
  cmd->add_option("--bootstrap-seed", o->bootstrap_seed, "the bootstrap's random seed")
      ->capture_default_str();
  cmd->add_option("--bootstrap-method", o->bootstrap_method,
                  "linearized (Gauss-Newton model of each basin) or polish (Ceres per resample)")
      ->capture_default_str();
  cmd->add_option("--map", o->map, "misfit map grid over (ps, apex): NPSxNAPEX, or 0 for none")
      ->capture_default_str();
  cmd->add_option("--plot", o->plot,
                  "figure (.png/.svg/.pdf): the data with the best-fit trishear model overlaid");
  cmd->add_option("--plot-map", o->plot_map,
                  "figure (.png/.svg/.pdf) of the (ps, apex) misfit map");
  // A solver or landscape setting given twice takes its last value, so `tridem sweep
  // --fit-arg=--map=0` overrides an estimator's own --map (docs/sweep.md "Estimators").
  for (const char* name :
       {"--robust", "--evaluations", "--starts", "--global-points", "--map-points",
        "--profile-points", "--increments", "--seed", "--profile-ps", "--map", "--bootstrap",
        "--bootstrap-seed", "--bootstrap-method", "--frame", "--observe"})
    if (CLI::Option* option = cmd->get_option_no_throw(name))
      option->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  cmd->callback([o] {
    const FitRecord record = run_fit(*o);
    if (o->json)
      std::cout << fit_json(record) << '\n';
    else
      print_fit_summary(std::cout, record);
  });
}

}  // namespace tridem::app
