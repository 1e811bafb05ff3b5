#include "study/tables.hpp"

#include <cmath>
#include <functional>
#include <map>
#include <sstream>

#include "common/format.hpp"

namespace tridem::app::study {

namespace {

constexpr double kKmPerUnit = 0.25;  // 1 length unit = 250 m (Finch et al. 2003)
constexpr const char* kFirstStatementColumn =
    "zone_hinge_left";  // the first column added for the statements

using Get = std::function<double(const CaseMeasures&)>;

Stats stats(const CaseEnsemble& e, const Get& get) {
  std::vector<double> v;
  for (const CaseMeasures& m : e.runs) v.push_back(get(m));
  return stats_of(v);
}

// One markdown cell: with one run the value (± the fit's sigma when `sigma` is given), as the
// single-run tables always showed; with several, mean ± sd (n) over the runs that measured it.
std::string ens(const CaseEnsemble& e, const Get& get, int decimals, const Get& sigma = {}) {
  if (e.runs.size() == 1)
    return fmt::plus_minus(get(e.runs.front()), sigma ? sigma(e.runs.front()) : NAN, decimals);
  const Stats s = stats(e, get);
  if (s.n == 0) return "n/a";
  return fmt::plus_minus(s.mean, s.sd, decimals) + " (" + std::to_string(s.n) + ")";
}

// A text cell: the runs' texts when they agree, else joined by '/'.
std::string ens_text(const CaseEnsemble& e,
                     const std::function<std::string(const CaseMeasures&)>& get) {
  std::string first = get(e.runs.front()), joined;
  bool same = true;
  for (const CaseMeasures& m : e.runs) {
    same = same && get(m) == first;
    joined += (joined.empty() ? "" : "/") + get(m);
  }
  return same ? first : joined;
}

bool any_finite(const CaseEnsemble& e, const Get& get) {
  for (const CaseMeasures& m : e.runs)
    if (std::isfinite(get(m))) return true;
  return false;
}

std::string range_text(const FitRecord& f) {
  const auto [lo, hi] = ps_profile_range(f);
  if (!std::isfinite(lo)) return "n/a";
  return fmt::fixed(lo, 1) + "-" + fmt::fixed(hi, 1);
}

Get fit_value(FitRecord CaseMeasures::*record, fit::Param p) {
  return [record, p](const CaseMeasures& m) { return (m.*record).value(p); };
}
Get fit_sigma(FitRecord CaseMeasures::*record, fit::Param p) {
  return [record, p](const CaseMeasures& m) { return (m.*record).sigma(p); };
}
Get window_value(std::function<double(const VelocityWindowFit&)> g) {
  return [g](const CaseMeasures& m) {
    const VelocityWindowFit* v = first_window(m);
    return v ? g(*v) : NAN;
  };
}

// A pair of fit values "x, y" (n/a when no run has x).
std::string pair_cell(const CaseEnsemble& e, const Get& x, const Get& y, int decimals,
                      const Get& sx = {}, const Get& sy = {}) {
  if (!any_finite(e, x)) return "n/a";
  return ens(e, x, decimals, sx) + ", " + ens(e, y, decimals, sy);
}

}  // namespace

std::string table_csv(const std::vector<CaseEnsemble>& cases) {
  std::vector<std::vector<CaseMeasures>> groups;
  for (const CaseEnsemble& e : cases) groups.push_back(e.runs);
  return ensemble_csv(case_columns(cases), groups);
}

std::string velocity_csv(const std::vector<CaseEnsemble>& cases) {
  std::vector<std::vector<WindowRow>> groups;
  for (const CaseEnsemble& e : cases) {
    std::map<std::string, std::vector<WindowRow>> by_window;  // "a_b" keys; step order below
    std::vector<std::string> order;
    for (const CaseMeasures& m : e.runs)
      for (const VelocityWindowFit& v : m.velocity) {
        if (by_window.count(v.window) == 0) order.push_back(v.window);
        by_window[v.window].push_back(WindowRow{&m, &v});
      }
    for (const std::string& w : order) groups.push_back(by_window[w]);
  }
  return ensemble_csv(window_columns(), groups);
}

std::string frames_csv(const std::vector<CaseEnsemble>& cases) {
  std::vector<std::vector<FrameRow>> groups;
  for (const CaseEnsemble& e : cases) {
    std::map<long, std::vector<FrameRow>> by_step;
    for (const CaseMeasures& m : e.runs)
      for (const FrameMeasures& f : m.frame_measures) by_step[f.step].push_back(FrameRow{&m, &f});
    for (auto& [step, rows] : by_step) groups.push_back(std::move(rows));
  }
  return ensemble_csv(frame_columns(), groups);
}

std::string table_markdown(const std::vector<CaseEnsemble>& cases) {
  using M = CaseMeasures;
  std::ostringstream out;
  out << "| case | eps_b | dip [deg] | fit p/s | fit apex [deg] | fit tip x, y | fit slip | rms | "
         "history p/s | history apex [deg] | history tip x, y | history rms | p/s profile within 1 "
         "% | history on bound | "
         "tip p/s | front p/s | forelimb dip, mean (steepest) [deg] | zone width, hinges (1-unit "
         "threshold) [km] | broken bonds | velocity window | vel tip x, y | "
         "vel apex [deg] | HW boundary dip, fit [deg] | HW boundary dip, DEM [deg] | converged "
         "(last frame, history) |\n";
  out << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
         "---|---|---|\n";
  for (const CaseEnsemble& e : cases) {
    if (e.runs.empty()) continue;
    const M& first = e.runs.front();
    out << "| " << e.name << " | " << fmt::general(first.breaking_strain, 6) << " | "
        << fmt::general(first.dip_deg, 6) << " | "
        << ens(e, fit_value(&M::fit, fit::kPs), 2, fit_sigma(&M::fit, fit::kPs)) << " | "
        << ens(e, fit_value(&M::fit, fit::kApex), 1, fit_sigma(&M::fit, fit::kApex)) << " | "
        << pair_cell(e, fit_value(&M::fit, fit::kTipX), fit_value(&M::fit, fit::kTipY), 2,
                     fit_sigma(&M::fit, fit::kTipX), fit_sigma(&M::fit, fit::kTipY))
        << " | " << ens(e, fit_value(&M::fit, fit::kSlip), 2, fit_sigma(&M::fit, fit::kSlip))
        << " | "
        << ens(
               e, [](const M& m) { return m.fit.rms; }, 3)
        << " | " << ens(e, fit_value(&M::history, fit::kPs), 2, fit_sigma(&M::history, fit::kPs))
        << " | "
        << ens(e, fit_value(&M::history, fit::kApex), 1, fit_sigma(&M::history, fit::kApex))
        << " | "
        << pair_cell(e, fit_value(&M::history, fit::kTipX), fit_value(&M::history, fit::kTipY), 2)
        << " | "
        << ens(
               e, [](const M& m) { return m.history.rms; }, 3)
        << " | " << ens_text(e, [](const M& m) { return range_text(m.history); }) << " | "
        << ens_text(e, [](const M& m) { return bound_text(m.history); }) << " | "
        << ens(
               e, [](const M& m) { return m.measured_ps; }, 2)
        << " | "
        << ens(
               e, [](const M& m) { return m.front_ps; }, 2)
        << " | "
        << ens(
               e, [](const M& m) { return m.forelimb_dip_deg; }, 1)
        << " ("
        << ens(
               e, [](const M& m) { return m.forelimb_max_dip_deg; }, 1)
        << ") | "
        << ens(
               e, [](const M& m) { return m.zone_width * kKmPerUnit; }, 2)
        << " ("
        << ens(
               e, [](const M& m) { return m.zone_width_threshold * kKmPerUnit; }, 2)
        << ") | "
        << ens(
               e, [](const M& m) { return static_cast<double>(m.broken_bonds); }, 0)
        << " of " << first.bonds << " | ";
    if (first_window(first)) {
      const Get dem_dip =
          window_value([](const VelocityWindowFit& v) { return v.dem_hw_boundary_dip_deg; });
      const Get fit_dip =
          window_value([](const VelocityWindowFit& v) { return v.hw_boundary_dip_deg; });
      out << ens_text(e,
                      [](const M& m) {
                        return first_window(m) ? first_window(m)->window : std::string("none");
                      })
          << " | "
          << pair_cell(
                 e,
                 window_value([](const VelocityWindowFit& v) { return v.fit.value(fit::kTipX); }),
                 window_value([](const VelocityWindowFit& v) { return v.fit.value(fit::kTipY); }),
                 2)
          << " | "
          << ens(e,
                 window_value([](const VelocityWindowFit& v) { return v.fit.value(fit::kApex); }),
                 1)
          << " | "
          << (any_finite(e, fit_dip)
                  ? ens(e, fit_dip, 1) + " " +
                        ens_text(e,
                                 [](const M& m) {
                                   return first_window(m) ? fit_sense(*first_window(m)) : "n/a";
                                 })
                  : std::string("n/a"))
          << " | "
          << (any_finite(e, dem_dip)
                  ? ens(e, dem_dip, 1) + " " +
                        ens_text(e,
                                 [](const M& m) {
                                   return first_window(m) ? dem_sense(*first_window(m)) : "n/a";
                                 })
                  : std::string("n/a"))
          << " | ";
    } else {
      out << "none | n/a | n/a | n/a | n/a | ";
    }
    out << ens(
               e, [](const M& m) { return m.fit_converged; }, 2)
        << ", "
        << ens(
               e, [](const M& m) { return m.hist_converged; }, 2)
        << " |\n";
  }
  out << "\nLengths in model units (1 unit = 250 m); zone width in km. Fit columns from `tridem "
         "fit` (run-file "
         "mode, last frame; ± one sigma); history columns from `tridem fit --frame all` (every "
         "stored frame fitted "
         "together) with its p/s profile: the p/s nodes whose re-fitted rms is within 1 % of the "
         "lowest; `tip p/s` from the DEM's tracked fault tip; `front p/s` from the post-hoc "
         "broken-bond front of the stored frames; converged: 1 when the fit's polish stopped on "
         "Ceres' tolerances, 0 when it did not (its values are not a minimum), over several "
         "packings the fraction converged; n/a: not measured "
         "(see docs/sweep.md).\n";

  // The measures of the paper's statements, one row per table.csv column, one column per case.
  out << "\n## Measures of the paper's statements\n\n"
         "One row per table.csv column (defined in docs/sweep.md \"Statement measures\"), one "
         "column per case. With "
         "several packings a cell is mean ± sd (n) over the packings that measured it (above too: "
         "a cell with (n) is "
         "an ensemble, without it a single run, ± the fit's one sigma).\n\n| measure |";
  std::string rule = "|---|";
  for (const CaseEnsemble& e : cases)
    if (!e.runs.empty()) out << ' ' << e.name << " |", rule += "---|";
  out << '\n' << rule << "\n| packings |";
  for (const CaseEnsemble& e : cases)
    if (!e.runs.empty()) out << ' ' << e.runs.size() << " of " << e.packings << " |";
  out << '\n';
  const auto& columns = table_columns();
  std::size_t first = 0;
  while (first < columns.size() && columns[first].name != kFirstStatementColumn) ++first;
  for (std::size_t k = first; k < columns.size(); ++k) {
    out << "| `" << columns[k].name << "` |";
    for (const CaseEnsemble& e : cases) {
      if (e.runs.empty()) continue;
      const Stats s = stats(e, columns[k].number);
      out << ' '
          << (e.runs.size() == 1 ? fmt::general(s.mean, 3)
              : s.n == 0
                  ? std::string("n/a")
                  : fmt::general(s.mean, 3) + (s.n >= 2 ? " ± " + fmt::general(s.sd, 3) : "") +
                        " (" + std::to_string(s.n) + ")")
          << " |";
    }
    out << '\n';
  }
  out << overhang_markdown(cases);
  return out.str();
}

}  // namespace tridem::app::study
