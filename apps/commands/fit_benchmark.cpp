// `tridem fit-benchmark`: the estimators of the study on synthetic runs with a known truth
// (docs/fit.md "Synthetic benchmark"). Each realisation is a synthetic RunData (the shipped
// assembly moved by trishear, DEM-like noise, a few discs carried across the fault); each
// estimator is a `tridem fit` run-file fit of it (the same FitInputOptions, the same
// fit_input_from_run), with the misfit map and profile off.
#include "commands/fit_benchmark.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "commands/commands.hpp"
#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "common/format.hpp"
#include "fit/bootstrap.hpp"
#include "fit/fit.hpp"
#include "io/assembly_cache.hpp"
#include "io/fit_input.hpp"
#include "study/verdicts/stats.hpp"
#include "trishear/angles.hpp"

namespace tridem::app {

namespace {

// The fit options of one estimator: tridem fit's flags with the map off.
struct Estimator {
  FitInputOptions input;
  std::string robust = "none";
};

Estimator estimator_named(const std::string& name, const FitBenchmarkOptions& o,
                          const RunData& run) {
  Estimator e;
  e.input.run = "synthetic";
  std::vector<long> steps;
  for (const auto& [step, f] : run.frames) steps.push_back(step);
  if (name == "ls-all-frames") {
    e.input.frame = "all";
  } else if (name == "ls-first-two") {
    e.input.frame = std::to_string(steps.at(0)) + "," + std::to_string(steps.at(1));
  } else if (name == "robust-noise-floor") {
    e.input.frame = "all";
    e.input.noise_floor = true;
    e.robust = o.robust_kind + ":noise-floor";
  } else if (name == "horizons") {
    e.input.frame = "last";
    e.input.observe = "horizons";
  } else {
    throw input_error("--estimators", name,
                      "expected ls-all-frames, ls-first-two, robust-noise-floor or horizons");
  }
  return e;
}

// The steps `--frame` names for a synthetic run: all (every frame has slip), last, a list.
std::vector<long> steps_of(const std::string& frame, const RunData& run) {
  std::vector<long> steps;
  if (frame == "all") {
    for (const auto& [step, f] : run.frames) steps.push_back(step);
  } else if (frame == "last") {
    steps.push_back(run.frames.rbegin()->first);
  } else {
    const auto comma = frame.find(',');
    steps = {std::stol(frame.substr(0, comma)), std::stol(frame.substr(comma + 1))};
  }
  return steps;
}

BenchmarkFit fit_one(const std::string& name, const FitBenchmarkOptions& o,
                     const SyntheticRun& synthetic) {
  const Estimator e = estimator_named(name, o, synthetic.run);
  const auto start = std::chrono::steady_clock::now();
  const FitInput in =
      fit_input_from_run(e.input, synthetic.run, steps_of(e.input.frame, synthetic.run));
  fit::FitOptions opt;
  opt.loss = fit::parse_robust_loss(robust_with_placeholder_scale(e.robust), "--robust-kind");
  apply_noise_floor(opt.loss, in);
  opt.global_evaluations = o.evaluations;
  opt.map_ps = opt.map_apex = 0;
  const fit::FitResult r = fit::fit(in.problem, opt);
  BenchmarkFit out;
  if (o.bootstrap > 0) {
    fit::BootstrapOptions b;
    b.resamples = o.bootstrap;
    const fit::BootstrapResult boot = fit::bootstrap(in.problem, opt, r, b);
    const fit::BootstrapInterval& ps = boot.interval[fit::kPs];
    out.ci68_lo = ps.ci68[0];
    out.ci68_hi = ps.ci68[1];
    out.ci95_lo = ps.ci95[0];
    out.ci95_hi = ps.ci95[1];
  }
  out.ambiguous = r.ambiguous;
  out.estimator = name;
  out.ps = r.values[fit::kPs];
  out.apex_deg = trishear::degrees_from_radians(r.values[fit::kApex]);
  out.slip = r.values[fit::kSlip];
  out.rms = r.rms;
  out.loss_scale = opt.loss.kind == fit::RobustLoss::Kind::none ? 0.0 : opt.loss.scale;
  out.converged = r.converged;
  out.n_obs = r.n_obs;
  out.carried = synthetic.carried;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace

std::vector<BenchmarkFit> run_fit_benchmark(const FitBenchmarkOptions& o, std::ostream* progress) {
  if (o.truths.empty()) throw input_error("--truths", "(none)", "give at least one p/s");
  for (double t : o.truths)
    if (!(t >= 0 && t <= 10)) throw input_error("--truths", t, "p/s must lie in [0, 10]");
  if (o.realisations < 1) throw input_error("--realisations", o.realisations, "must be >= 1");
  if (o.evaluations < 0) throw input_error("--evaluations", o.evaluations, "must be >= 0");
  if (o.bootstrap < 0 || o.bootstrap > 100000)
    throw input_error("--bootstrap", o.bootstrap, "must be 0 (none) or 1 ... 100000");
  const std::vector<std::string> names = o.estimators.empty() ? kBenchmarkEstimators : o.estimators;
  dem::Params params;  // the study's geometry: 45-degree fault, the paper's 5,925 discs
  AssemblyCacheOptions cache;
  cache.quiet = true;
  const dem::Assembly assembly = load_or_build_assembly(params, cache);
  std::vector<BenchmarkFit> fits;
  for (std::size_t t = 0; t < o.truths.size(); ++t) {
    for (int r = 0; r < o.realisations; ++r) {
      SyntheticRunOptions so;
      so.ps = o.truths[t];
      so.apex_deg = o.apex_deg;
      so.noise = o.noise;
      so.fold_noise = o.fold_noise;
      so.carried = o.carried;
      so.stride = o.stride;
      so.seed = o.seed + 1000 * t + static_cast<std::uint64_t>(r);
      SyntheticRun synthetic;
      try {
        synthetic = synthetic_run(params, assembly, so);
      } catch (const std::invalid_argument& e) {
        throw input_error("fit-benchmark", "synthetic run", e.what());
      }
      for (const std::string& name : names) {
        BenchmarkFit f = fit_one(name, o, synthetic);
        f.truth = o.truths[t];
        f.realisation = r;
        if (progress)
          *progress << "truth " << fmt::shortest(f.truth) << " realisation " << r << ' ' << name
                    << ": p/s " << fmt::fixed(f.ps, 3) << " (" << fmt::fixed(f.seconds, 1)
                    << " s)\n"
                    << std::flush;
        fits.push_back(f);
      }
    }
  }
  return fits;
}

std::vector<BenchmarkSummary> summarise(const std::vector<BenchmarkFit>& fits) {
  std::vector<BenchmarkSummary> out;
  for (const BenchmarkFit& f : fits) {
    auto it = std::find_if(out.begin(), out.end(), [&](const BenchmarkSummary& s) {
      return s.truth == f.truth && s.estimator == f.estimator;
    });
    if (it != out.end()) continue;
    BenchmarkSummary s;
    s.truth = f.truth;
    s.estimator = f.estimator;
    double sum = 0, sum2 = 0, seconds = 0;
    int within = 0, covered68 = 0, covered95 = 0, intervals = 0, ambiguous = 0;
    std::vector<double> widths;
    for (const BenchmarkFit& g : fits) {
      if (g.truth != f.truth || g.estimator != f.estimator) continue;
      ++s.n;
      sum += g.error();
      sum2 += g.error() * g.error();
      seconds += g.seconds;
      s.max_abs_error = std::max(s.max_abs_error, std::abs(g.error()));
      within += std::abs(g.error()) <= 0.25;
      ambiguous += g.ambiguous ? 1 : 0;
      if (std::isfinite(g.ci95_lo)) {
        ++intervals;
        covered68 += g.ci68_lo <= g.truth && g.truth <= g.ci68_hi;
        covered95 += g.ci95_lo <= g.truth && g.truth <= g.ci95_hi;
        widths.push_back(g.ci95_hi - g.ci95_lo);
      }
    }
    s.ambiguous = static_cast<double>(ambiguous) / s.n;
    if (intervals > 0) {
      s.coverage68 = static_cast<double>(covered68) / intervals;
      s.coverage95 = static_cast<double>(covered95) / intervals;
      s.width95 = verdicts::median_of(widths);
    }
    s.mean_error = sum / s.n;
    s.rms_error = std::sqrt(sum2 / s.n);
    s.sd_error =
        s.n > 1 ? std::sqrt(std::max(0.0, (sum2 - s.n * s.mean_error * s.mean_error) / (s.n - 1)))
                : NAN;
    s.within = static_cast<double>(within) / s.n;
    s.mean_seconds = seconds / s.n;
    out.push_back(s);
  }
  return out;
}

namespace {

struct FitBenchmarkCli {
  FitBenchmarkOptions bench;
  std::string output;  // directory
};

void write_tables(const FitBenchmarkCli& o, const std::vector<BenchmarkFit>& fits,
                  const std::vector<BenchmarkSummary>& summary, double seconds) {
  const std::filesystem::path dir(o.output);
  AtomicOutput fits_csv(dir / "fit-benchmark.csv", "-o");
  AtomicOutput summary_csv(dir / "fit-benchmark-summary.csv", "-o");
  AtomicOutput markdown(dir / "fit-benchmark.md", "-o");
  {
    std::ofstream csv(fits_csv.temp_path());
    csv << "truth,realisation,estimator,ps,error,apex_deg,slip,rms,loss_scale,converged,n_obs,"
           "carried,seconds,ps_ci68_lo,ps_ci68_hi,ps_ci95_lo,ps_ci95_hi,ambiguous\n";
    for (const BenchmarkFit& f : fits)
      csv << fmt::shortest(f.truth) << ',' << f.realisation << ',' << f.estimator << ','
          << fmt::general(f.ps, 9) << ',' << fmt::general(f.error(), 9) << ','
          << fmt::general(f.apex_deg, 9) << ',' << fmt::general(f.slip, 9) << ','
          << fmt::general(f.rms, 9) << ',' << fmt::general(f.loss_scale, 9) << ','
          << (f.converged ? 1 : 0) << ',' << f.n_obs << ',' << f.carried << ','
          << fmt::fixed(f.seconds, 3) << ',' << fmt::general(f.ci68_lo, 9) << ','
          << fmt::general(f.ci68_hi, 9) << ',' << fmt::general(f.ci95_lo, 9) << ','
          << fmt::general(f.ci95_hi, 9) << ',' << (f.ambiguous ? 1 : 0) << '\n';
  }
  {
    std::ofstream csv(summary_csv.temp_path());
    csv << "truth,estimator,n,mean_error,sd_error,rms_error,max_abs_error,within_0.25,"
           "mean_seconds,coverage68,coverage95,ps_width95_median,ambiguous\n";
    for (const BenchmarkSummary& s : summary)
      csv << fmt::shortest(s.truth) << ',' << s.estimator << ',' << s.n << ','
          << fmt::general(s.mean_error, 6) << ',' << fmt::general(s.sd_error, 6) << ','
          << fmt::general(s.rms_error, 6) << ',' << fmt::general(s.max_abs_error, 6) << ','
          << fmt::general(s.within, 6) << ',' << fmt::fixed(s.mean_seconds, 2) << ','
          << fmt::general(s.coverage68, 6) << ',' << fmt::general(s.coverage95, 6) << ','
          << fmt::general(s.width95, 6) << ',' << fmt::general(s.ambiguous, 6) << '\n';
  }
  {
    const FitBenchmarkOptions& b = o.bench;
    std::ofstream md(markdown.temp_path());
    md << "# tridem fit-benchmark\n\n"
       << b.realisations << " realisations per truth; apex " << fmt::shortest(b.apex_deg)
       << " deg, noise sd " << fmt::shortest(b.noise) << ", fold noise sd "
       << fmt::shortest(b.fold_noise) << ", carried fraction " << fmt::shortest(b.carried)
       << ", disc stride " << b.stride << ", seed " << b.seed << "; wall time "
       << fmt::fixed(seconds, 0) << " s.\n\n"
       << "| truth p/s | estimator | n | mean error | sd | rms error | max abs error | "
          "within 0.25 | bootstrap 68 % covers | 95 % covers | 95 % width (median) | ambiguous "
          "| s per fit |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const BenchmarkSummary& s : summary)
      md << "| " << fmt::shortest(s.truth) << " | " << s.estimator << " | " << s.n << " | "
         << fmt::fixed(s.mean_error, 3) << " | " << fmt::fixed(s.sd_error, 3) << " | "
         << fmt::fixed(s.rms_error, 3) << " | " << fmt::fixed(s.max_abs_error, 3) << " | "
         << fmt::fixed(s.within, 2) << " | " << fmt::fixed(s.coverage68, 2) << " | "
         << fmt::fixed(s.coverage95, 2) << " | " << fmt::fixed(s.width95, 3) << " | "
         << fmt::fixed(s.ambiguous, 2) << " | " << fmt::fixed(s.mean_seconds, 1) << " |\n";
    md << "\n## Every fit\n\n| truth | realisation | estimator | p/s | apex [deg] | slip | rms | "
          "converged |\n|---|---|---|---|---|---|---|---|\n";
    for (const BenchmarkFit& f : fits)
      md << "| " << fmt::shortest(f.truth) << " | " << f.realisation << " | " << f.estimator
         << " | " << fmt::fixed(f.ps, 3) << " | " << fmt::fixed(f.apex_deg, 1) << " | "
         << fmt::fixed(f.slip, 2) << " | " << fmt::fixed(f.rms, 4) << " | "
         << (f.converged ? "yes" : "no") << " |\n";
  }
  fits_csv.commit();
  summary_csv.commit();
  markdown.commit();
}

void run_benchmark_command(const FitBenchmarkCli& o) {
  if (o.output.empty() || !std::filesystem::is_directory(o.output))
    throw input_error("-o", o.output, "must name an existing directory");
  for (const char* name : {"fit-benchmark.csv", "fit-benchmark-summary.csv", "fit-benchmark.md"})
    AtomicOutput::check_target(std::filesystem::path(o.output) / name, "-o");
  const auto start = std::chrono::steady_clock::now();
  const std::vector<BenchmarkFit> fits = run_fit_benchmark(o.bench, &std::cerr);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::vector<BenchmarkSummary> summary = summarise(fits);
  write_tables(o, fits, summary, seconds);
  for (const BenchmarkSummary& s : summary)
    std::cout << "truth " << fmt::shortest(s.truth) << ' ' << s.estimator << ": mean error "
              << fmt::fixed(s.mean_error, 3) << ", sd " << fmt::fixed(s.sd_error, 3) << ", rms "
              << fmt::fixed(s.rms_error, 3) << ", max " << fmt::fixed(s.max_abs_error, 3)
              << ", within 0.25: " << fmt::fixed(s.within, 2) << '\n';
  std::cout << "wall time " << fmt::fixed(seconds, 1) << " s\n";
}

}  // namespace

void add_fit_benchmark_command(CLI::App& root) {
  auto o = std::make_shared<FitBenchmarkCli>();
  CLI::App* cmd = root.add_subcommand(
      "fit-benchmark",
      "The fit's estimators on synthetic runs with a known trishear truth (docs/fit.md)");
  cmd->add_option("-o,--output", o->output,
                  "directory for fit-benchmark.csv, fit-benchmark-summary.csv, fit-benchmark.md")
      ->required();
  cmd->add_option("--truths", o->bench.truths, "p/s of the synthetic folds")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--apex", o->bench.apex_deg, "apex of the synthetic folds [deg]")
      ->capture_default_str();
  cmd->add_option("--realisations", o->bench.realisations, "realisations per truth")
      ->capture_default_str();
  cmd->add_option("--noise", o->bench.noise, "per-component Gaussian noise sd [length]")
      ->capture_default_str();
  cmd->add_option("--fold-noise", o->bench.fold_noise,
                  "further noise sd on the discs the fold deformed [length]")
      ->capture_default_str();
  cmd->add_option("--carried", o->bench.carried,
                  "fraction of the free discs carried across the fault by about the slip")
      ->capture_default_str();
  cmd->add_option("--stride", o->bench.stride, "keep every stride-th assembly disc")
      ->capture_default_str();
  cmd->add_option("--seed", o->bench.seed, "first realisation's seed")->capture_default_str();
  cmd->add_option("--robust-kind", o->bench.robust_kind,
                  "loss of the noise-floor estimator (huber, soft_l1, cauchy, arctan, tukey)")
      ->capture_default_str();
  cmd->add_option("--evaluations", o->bench.evaluations, "global-stage evaluations of each fit")
      ->capture_default_str();
  cmd->add_option("--bootstrap", o->bench.bootstrap,
                  "bootstrap resamples of each fit (linearized; 0: none): interval coverage")
      ->capture_default_str();
  cmd->add_option("--estimators", o->bench.estimators,
                  "estimators to run (default all: ls-all-frames, ls-first-two, "
                  "robust-noise-floor, horizons)")
      ->delimiter(',');
  cmd->callback([o] { run_benchmark_command(*o); });
}

}  // namespace tridem::app
