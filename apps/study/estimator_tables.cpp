#include "study/estimator_tables.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "common/format.hpp"
#include "study/estimators.hpp"
#include "study/verdicts/stats.hpp"

namespace tridem::app::study {

namespace {

// End k (0 lo, 1 hi) of a stored [lo, hi] interval; NaN when the fit has none.
double end_of(const std::vector<double>& interval, std::size_t k) {
  return interval.size() == 2 ? interval[k] : NAN;
}

// The p/s of one estimator's fit of a run: NaN unless the fit is present and converged (an
// unconverged fit's values are not a minimum).
double fitted_ps(const EstimatorFit& e) {
  return e.fit.present && e.converged != 0.0 ? e.fit.value(fit::kPs) : NAN;
}

// Whether the fit's own landscape beats it (docs/fit.md "The landscape"): 1 when a converged p/s
// profile node's cost per observation, or a misfit-map node's rms (least squares only: the map
// holds rms), lies more than 1e-4 (relative) below the fit's, on all of the fit's observations;
// 0 when neither does; NaN without a landscape on all observations.
constexpr double kLandscapeTolerance = 1e-4;
double landscape_below(const FitRecord& f) {
  bool measured = false, below = false;
  if (!f.profile.ps.empty() && f.profile.points == f.n_obs && f.n_obs > 0) {
    measured = true;
    const double cost = f.robust_cost / f.n_obs;
    for (std::size_t k = 0; k < f.profile.cost.size(); ++k)
      if ((f.profile.converged.empty() || f.profile.converged[k]) &&
          f.profile.cost[k] < (1 - kLandscapeTolerance) * cost)
        below = true;
  }
  if (f.map.rms.size() > 0 && f.map.points == f.n_obs && f.robust == "none") {
    measured = true;
    if (f.map.rms.minCoeff() < (1 - kLandscapeTolerance) * f.rms) below = true;
  }
  return measured ? (below ? 1.0 : 0.0) : NAN;
}

struct EstimatorSummary {
  verdicts::Stats ps;              // over the runs with a converged fit
  verdicts::Interval ci95;         // t interval of the mean, n - 1 df
  int fitted = 0;                  // runs with a fit file
  int ambiguous = 0;               // runs whose fit has a second basin within 5 % of its rms
  int on_bound = 0;                // runs whose p/s sits on a bound
  int landscape_below = 0;         // runs whose profile or map lies below the fit (aim: none)
  double bootstrap_width95 = NAN;  // median over the runs of the bootstrap 95 % width
  double rms = NAN;                // mean rms of the fits
};

EstimatorSummary summarise(const CaseEnsemble& c, const std::string& estimator) {
  EstimatorSummary s;
  std::vector<double> ps, widths, rms;
  for (const CaseMeasures& m : c.runs) {
    const EstimatorFit* e = m.estimate(estimator);
    if (!e || !e->fit.present) continue;
    ++s.fitted;
    ps.push_back(fitted_ps(*e));
    rms.push_back(e->fit.rms);
    if (e->fit.ambiguous) ++s.ambiguous;
    if (landscape_below(e->fit) == 1.0) ++s.landscape_below;
    if (e->fit.on_bound(fit::kPs)) ++s.on_bound;
    const auto& b = e->fit.bootstrap;
    if (b.resamples > 0) widths.push_back(end_of(b.ps.ci95, 1) - end_of(b.ps.ci95, 0));
  }
  s.ps = verdicts::stats_of(ps);
  s.ci95 = verdicts::t_interval(s.ps, 0.95);
  s.rms = verdicts::stats_of(rms).mean;
  s.bootstrap_width95 = verdicts::median_of(widths);
  return s;
}

// The cases of one fault dip and sense (homogeneous cover, no growth) with at least three
// breaking strains: the series along which the paper reads p/s against cover strength.
struct StrengthSeries {
  double dip_deg = NAN;
  std::vector<const CaseEnsemble*> cases;  // ascending breaking strain
};

std::vector<StrengthSeries> strength_series(const std::vector<CaseEnsemble>& cases) {
  std::map<double, std::vector<const CaseEnsemble*>> by_dip;
  for (const CaseEnsemble& c : cases) {
    if (c.runs.empty()) continue;
    const CaseMeasures& m = c.runs.front();
    if (m.sense != dem::Sense::reverse || m.layers != 0 || m.growth_rate != 0) continue;
    by_dip[m.dip_deg].push_back(&c);
  }
  std::vector<StrengthSeries> out;
  for (auto& [dip, list] : by_dip) {
    std::sort(list.begin(), list.end(), [](const CaseEnsemble* a, const CaseEnsemble* b) {
      return a->runs.front().breaking_strain < b->runs.front().breaking_strain;
    });
    if (list.size() >= 3) out.push_back({dip, list});
  }
  return out;
}

struct TrendResult {
  verdicts::SlopeTest slope;  // p/s against log10 breaking strain, every run a point
  verdicts::JTTest jt;        // Jonckheere-Terpstra, increasing with strength (one-sided)
};

TrendResult trend(const StrengthSeries& series, const std::string& estimator) {
  std::vector<double> x, y;
  std::vector<std::vector<double>> groups;
  for (const CaseEnsemble* c : series.cases) {
    std::vector<double> group;
    for (const CaseMeasures& m : c->runs) {
      const EstimatorFit* e = m.estimate(estimator);
      const double ps = e ? fitted_ps(*e) : NAN;
      if (!std::isfinite(ps)) continue;
      x.push_back(std::log10(m.breaking_strain));
      y.push_back(ps);
      group.push_back(ps);
    }
    groups.push_back(std::move(group));
  }
  return {verdicts::ols_slope(x, y, 0.95), verdicts::jonckheere_terpstra(groups)};
}

std::string interval_text(const verdicts::Stats& s, const verdicts::Interval& ci) {
  if (s.n == 0) return "n/a";
  if (s.n == 1) return fmt::fixed(s.mean, 2) + " (1)";
  return fmt::fixed(s.mean, 2) + " [" + fmt::fixed(ci.lo, 2) + ", " + fmt::fixed(ci.hi, 2) + "] (" +
         std::to_string(s.n) + ")";
}

std::string p_text(double p) {
  if (!std::isfinite(p)) return "n/a";
  return p < 1e-4 ? "< 0.0001" : fmt::general(p, 2);
}

}  // namespace

std::string estimators_csv(const std::vector<CaseEnsemble>& cases) {
  std::ostringstream out;
  out << "case,breaking_strain,dip_deg,estimator,packings,fitted,ps_mean,ps_sd,ps_n,ps_ci95_lo,"
         "ps_ci95_hi,bootstrap_ps_width95_median,ambiguous,ps_on_bound,landscape_below_fit,rms_"
         "mean\n";
  for (const CaseEnsemble& c : cases) {
    if (c.runs.empty()) continue;
    const CaseMeasures& m = c.runs.front();
    for (const Estimator& e : estimators()) {
      const EstimatorSummary s = summarise(c, e.name);
      if (s.fitted == 0) continue;
      out << csv_field(c.name) << ',' << num(m.breaking_strain) << ',' << num(m.dip_deg) << ','
          << e.name << ',' << c.packings << ',' << s.fitted << ',' << num(s.ps.mean) << ','
          << num(s.ps.sd) << ',' << s.ps.n << ',' << num(s.ci95.lo) << ',' << num(s.ci95.hi) << ','
          << num(s.bootstrap_width95) << ',' << s.ambiguous << ',' << s.on_bound << ','
          << s.landscape_below << ',' << num(s.rms) << '\n';
    }
  }
  return out.str();
}

std::string estimator_runs_csv(const std::vector<CaseEnsemble>& cases) {
  std::ostringstream out;
  out << "case,packing,seed,estimator,frames,n_obs,ps,apex_deg,slip,rms,converged,ps_on_bound,"
         "minima,ambiguous,second_minimum_rms_ratio,bootstrap_resamples,bootstrap_ps_median,"
         "bootstrap_ps_ci68_lo,bootstrap_ps_ci68_hi,bootstrap_ps_ci95_lo,bootstrap_ps_ci95_hi,"
         "basin_fraction,landscape_below_fit\n";
  for (const CaseEnsemble& c : cases)
    for (const CaseMeasures& m : c.runs)
      for (const EstimatorFit& e : m.estimates) {
        if (!e.fit.present) continue;
        const FitRecord& f = e.fit;
        std::string frames, basins;
        for (long step : f.frames) frames += (frames.empty() ? "" : " ") + std::to_string(step);
        for (double share : f.bootstrap.basin_fraction)
          basins += (basins.empty() ? "" : "/") + fmt::fixed(share, 3);
        const bool on_bound = f.on_bound(fit::kPs);
        out << csv_field(c.name) << ',' << m.packing << ',' << m.seed << ',' << e.estimator << ','
            << csv_field(frames) << ',' << f.n_obs << ',' << num(f.value(fit::kPs)) << ','
            << num(f.value(fit::kApex)) << ',' << num(f.value(fit::kSlip)) << ',' << num(f.rms)
            << ',' << num(e.converged) << ',' << (on_bound ? 1 : 0) << ',' << f.minima.size() << ','
            << (f.ambiguous ? 1 : 0) << ',' << num(f.second_minimum_rms_ratio) << ','
            << f.bootstrap.resamples << ',' << num(f.bootstrap.ps.median) << ','
            << num(end_of(f.bootstrap.ps.ci68, 0)) << ',' << num(end_of(f.bootstrap.ps.ci68, 1))
            << ',' << num(end_of(f.bootstrap.ps.ci95, 0)) << ','
            << num(end_of(f.bootstrap.ps.ci95, 1)) << ','
            << csv_field(basins.empty() ? "n/a" : basins) << ',' << num(landscape_below(f)) << '\n';
      }
  return out.str();
}

std::string estimators_markdown(const std::vector<CaseEnsemble>& cases) {
  std::ostringstream out;
  std::vector<const Estimator*> shown;
  for (const Estimator& e : estimators())
    for (const CaseEnsemble& c : cases)
      if (summarise(c, e.name).fitted > 0) {
        shown.push_back(&e);
        break;
      }
  out << "# p/s per estimator\n\n";
  out << "Mean fitted p/s over the packings, [95 % t interval of the mean, n - 1 df] (n converged "
         "fits); below, the median width of the runs' own bootstrap 95 % intervals and how many "
         "runs are ambiguous (a second basin within 5 % of the best rms). Estimators "
         "(docs/sweep.md \"Estimators\"):\n\n";
  for (const Estimator* e : shown)
    out << "- `" << e->name << "`: " << e->title
        << (e->name == kStudyEstimator ? " (the study's estimator: docs/fit.md)" : "") << "\n";
  out << "\n| case | eps_b | dip [deg] |";
  for (const Estimator* e : shown) out << " `" << e->name << "` |";
  out << "\n|---|---|---|";
  for (std::size_t k = 0; k < shown.size(); ++k) out << "---|";
  out << "\n";
  for (const CaseEnsemble& c : cases) {
    if (c.runs.empty()) continue;
    const CaseMeasures& m = c.runs.front();
    out << "| " << c.name << " | " << fmt::shortest(m.breaking_strain) << " | "
        << fmt::shortest(m.dip_deg) << " |";
    for (const Estimator* e : shown) {
      const EstimatorSummary s = summarise(c, e->name);
      out << " " << interval_text(s.ps, s.ci95) << " |";
    }
    out << "\n";
  }
  out << "\n| case | estimator | bootstrap 95 % width (median) | ambiguous | p/s on a bound | "
         "landscape below the fit | mean rms |\n|---|---|---|---|---|---|---|\n";
  for (const CaseEnsemble& c : cases)
    for (const Estimator* e : shown) {
      const EstimatorSummary s = summarise(c, e->name);
      if (s.fitted == 0) continue;
      out << "| " << c.name << " | `" << e->name << "` | " << fmt::fixed(s.bootstrap_width95, 2)
          << " | " << s.ambiguous << " of " << s.fitted << " | " << s.on_bound << " of " << s.fitted
          << " | " << s.landscape_below << " of " << s.fitted << " | " << fmt::fixed(s.rms, 3)
          << " |\n";
    }
  const std::vector<StrengthSeries> series = strength_series(cases);
  if (!series.empty()) {
    out << "\n## The trend of p/s with cover strength\n\n"
           "Per estimator and fault dip: the least-squares slope of p/s against log10 eps_b "
           "(every converged run a point) with its 95 % t interval (n - 2 df) and two-sided "
           "p-value, and the Jonckheere-Terpstra test of p/s increasing with eps_b (one-sided "
           "p, normal approximation).\n\n"
           "| dip [deg] | estimator | runs | slope per decade of eps_b | 95 % interval | p (slope) "
           "| p (JT) |\n|---|---|---|---|---|---|---|\n";
    for (const StrengthSeries& s : series)
      for (const Estimator* e : shown) {
        const TrendResult t = trend(s, e->name);
        out << "| " << fmt::shortest(s.dip_deg) << " | `" << e->name << "` | " << t.slope.n << " | "
            << fmt::fixed(t.slope.slope, 2) << " | [" << fmt::fixed(t.slope.lo, 2) << ", "
            << fmt::fixed(t.slope.hi, 2) << "] | " << p_text(t.slope.p) << " | "
            << p_text(t.jt.p_increasing) << " |\n";
      }
  }
  return out.str();
}

}  // namespace tridem::app::study
