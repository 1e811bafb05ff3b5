// The study figure of a sweep folder: p/s against breaking strain and against dip
// (plot/sweep_ps.hpp), drawn as plot/chart x-y charts.
#include "plot/sweep_ps.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <tuple>

#include "common/errors.hpp"
#include "common/format.hpp"
#include "study/estimators.hpp"
#include "study/measure.hpp"
#include "study/verdicts/stats.hpp"

namespace tridem::app {

namespace {

namespace fs = std::filesystem;
using plot::ChartFrame;
using plot::Color;
using plot::LegendItem;
using plot::Marker;
using plot::Page;
using plot::Series;
using plot::SeriesPart;
using plot::SeriesStyle;

// The p/s styles: fitted p/s as circles (filled; open when a packing's fit sits on a bound),
// tracked-tip p/s as open squares, front p/s as open triangles, side by side (page offsets) so
// their bars stay apart.
// The study's estimator (apps/study/estimators.hpp) as filled diamonds beside them.
const SeriesStyle kEstimatorStyle{Marker::diamond, true, Color{0.10, 0.50, 0.20, 1}, -10};
const SeriesStyle kFittedStyle{Marker::disc, true, plot::colors::black, 0};
const SeriesStyle kTrackedStyle{Marker::square, false, plot::colors::blue, -5};
const SeriesStyle kFrontStyle{Marker::triangle, false, Color{0.80, 0.20, 0.10, 1}, 5};

void draw_ps_panel(Page& page, const SweepPsPanel& p, double left, double top, double w, double h,
                   double y_max) {
  const ChartFrame f{left, top, w, h, p.x_min, p.x_max, 0, y_max};
  draw_frame(page, f, p.title, p.x_label, "p/s");
  // Bars clipped to the panel (a bar may reach below p/s = 0), markers not (one at p/s = 0).
  const std::pair<const Series*, const SeriesStyle*> drawn[] = {{&p.estimator, &kEstimatorStyle},
                                                                {&p.fitted, &kFittedStyle},
                                                                {&p.tracked, &kTrackedStyle},
                                                                {&p.front, &kFrontStyle}};
  {
    const Page::Clip clip = page.clip(f.area());
    for (const auto& [series, style] : drawn)
      draw_series(page, f, *series, *style, SeriesPart::bars);
  }
  for (const auto& [series, style] : drawn)
    draw_series(page, f, *series, *style, SeriesPart::markers);
}

}  // namespace

// p/s against breaking strain (cases at 45 deg) and against dip (cases at 0.05), for a sweep
// folder; a panel with fewer than one case is drawn empty with its axes. The panels read the
// reverse-fault cases; a study of normal faults alone, its cases, the strength panel at their
// most frequent dip. Each case is the
// ensemble of its packings (study::measure_ensembles, seeds grouped as packings): a point is the
// mean over the packings, its bar the 95 % t interval of the mean (n - 1 df); with one packing
// the history fit's p/s-profile range (the fitted p/s), the study estimator's bootstrap 95 %
// interval, and no bar (tracked tip, front).
SweepPs sweep_ps(const std::vector<study::CaseEnsemble>& cases, const std::string& folder) {
  if (std::none_of(cases.begin(), cases.end(),
                   [](const study::CaseEnsemble& e) { return !e.runs.empty(); }))
    throw input_error("input", folder, "no finished case in this sweep folder");
  const auto sense_of = [](const study::CaseEnsemble& e) {
    return e.runs.empty() ? dem::Sense::reverse : e.runs.front().sense;
  };
  const dem::Sense sense =
      std::any_of(cases.begin(), cases.end(),
                  [&](const study::CaseEnsemble& e) {
                    return !e.runs.empty() && sense_of(e) == dem::Sense::reverse;
                  })
          ? dem::Sense::reverse
          : dem::Sense::normal;
  double strength_dip = 45;
  if (sense == dem::Sense::normal) {
    std::map<double, int> at_dip;
    for (const study::CaseEnsemble& e : cases)
      if (!e.runs.empty()) ++at_dip[e.runs.front().dip_deg];
    strength_dip = std::max_element(at_dip.begin(), at_dip.end(), [](auto& a, auto& b) {
                     return a.second < b.second;
                   })->first;
  }
  const std::string normal_note = sense == dem::Sense::normal ? ", normal fault" : "";
  SweepPsPanel strength{"dip " + fmt::general(strength_dip, 6) + " deg" + normal_note,
                        "breaking strain",
                        0,
                        0.11,
                        {},
                        {},
                        {},
                        {}};
  SweepPsPanel dip{
      "breaking strain 0.05" + normal_note, "basement fault dip [deg]", 20, 90, {}, {}, {}, {}};
  double y_max = 3.5;
  // Appends the ensemble of `value` over the runs at x; false when no run measured it.
  auto add = [&y_max](Series& series, double x, const study::CaseEnsemble& e,
                      const std::function<double(const study::CaseMeasures&)>& value,
                      std::pair<double, double> single_range) {
    std::vector<double> v;
    for (const study::CaseMeasures& m : e.runs) v.push_back(value(m));
    const study::Stats st = study::stats_of(v);
    if (st.n == 0) return false;
    const bool spread = st.n >= 2;
    const verdicts::Interval ci = verdicts::t_interval(st, 0.95);
    series.x.push_back(x);
    series.y.push_back(st.mean);
    series.lo.push_back(spread ? ci.lo : std::min(single_range.first, st.mean));
    series.hi.push_back(spread ? ci.hi : std::max(single_range.second, st.mean));
    y_max = std::max(
        y_max, 1.1 * std::max(st.mean, std::isfinite(series.hi.back()) ? series.hi.back() : 0.0));
    return true;
  };
  for (const study::CaseEnsemble& e : cases) {
    if (e.runs.empty() || sense_of(e) != sense) continue;
    const study::CaseMeasures& first = e.runs.front();
    for (auto [panel, x, on] :
         {std::tuple{&strength, first.breaking_strain,
                     std::abs(first.dip_deg - strength_dip) < 1e-9},
          std::tuple{&dip, first.dip_deg, std::abs(first.breaking_strain - 0.05) < 1e-9}}) {
      if (!on) continue;
      // The history fit (every frame) where the case has one; else the last-frame fit. One frame
      // alone trades p/s against the tip (docs/fit.md).
      const bool history = std::any_of(
          e.runs.begin(), e.runs.end(),
          [](const study::CaseMeasures& m) { return std::isfinite(m.history.value(fit::kPs)); });
      const auto record = [history](const study::CaseMeasures& m) -> const FitRecord& {
        return history ? m.history : m.fit;
      };
      const FitRecord& one = record(first);
      const std::pair<double, double> single =
          history ? study::ps_profile_range(one)
                  : std::pair<double, double>{one.value(fit::kPs) - one.sigma(fit::kPs),
                                              one.value(fit::kPs) + one.sigma(fit::kPs)};
      if (add(
              panel->fitted, x, e,
              [&](const study::CaseMeasures& m) { return record(m).value(fit::kPs); }, single))
        panel->fitted.open.push_back(
            std::any_of(e.runs.begin(), e.runs.end(),
                        [&](const study::CaseMeasures& m) { return !record(m).at_bound.empty(); }));
      // The study's estimator: converged fits (an unconverged fit's values are no minimum).
      const auto estimate = [](const study::CaseMeasures& m) -> const study::EstimatorFit* {
        const study::EstimatorFit* f = m.estimate(study::kStudyEstimator);
        return f && f->fit.present && f->converged != 0.0 ? f : nullptr;
      };
      std::pair<double, double> boot{NAN, NAN};
      if (const study::EstimatorFit* f = estimate(first); f && f->fit.bootstrap.ps.ci95.size() == 2)
        boot = {f->fit.bootstrap.ps.ci95[0], f->fit.bootstrap.ps.ci95[1]};
      if (add(
              panel->estimator, x, e,
              [&](const study::CaseMeasures& m) {
                const study::EstimatorFit* f = estimate(m);
                return f ? f->fit.value(fit::kPs) : NAN;
              },
              boot))
        panel->estimator.open.push_back(
            std::any_of(e.runs.begin(), e.runs.end(), [&](const study::CaseMeasures& m) {
              const study::EstimatorFit* f = estimate(m);
              return f && !f->fit.at_bound.empty();
            }));
      add(panel->tracked, x, e, [](const study::CaseMeasures& m) { return m.measured_ps; },
          {NAN, NAN});
      add(panel->front, x, e, [](const study::CaseMeasures& m) { return m.front_ps; }, {NAN, NAN});
    }
  }
  y_max = std::min(y_max, 20.0);
  return {strength, dip, y_max};
}

void write_sweep_ps_figure(const SweepPs& ps, const fs::path& output) {
  const SweepPsPanel &strength = ps.strength, &dip = ps.dip;
  const double y_max = ps.y_max;
  const double pw = 200, ph = 150, ml = 40, mt = 22, gap = 40, mb = 82;
  plot::write_chart(output, ml + pw + gap + pw + 12, mt + ph + mb, [&](Page& page) {
    draw_ps_panel(page, strength, ml, mt, pw, ph, y_max);
    draw_ps_panel(page, dip, ml + pw + gap, mt, pw, ph, y_max);
    // Legend under the panels.
    const double ly = mt + ph + 44;
    SeriesStyle open_fit = kFittedStyle;
    open_fit.filled = false;
    plot::draw_legend_item(
        page, ml, ly,
        {LegendItem::Kind::marker, kEstimatorStyle,
         std::string("study estimator (") + study::kStudyEstimator + ", docs/sweep.md)"});
    plot::draw_legend_item(page, ml, ly + 12,
                           {LegendItem::Kind::marker, kFittedStyle,
                            "least-squares history fit; bars: 95 % t interval"});
    plot::draw_legend_item(
        page, ml, ly + 24,
        {LegendItem::Kind::marker, open_fit, "(1 packing: profile / bootstrap); open: on a bound"});
    plot::draw_legend_item(page, ml + pw + gap, ly,
                           {LegendItem::Kind::marker, kTrackedStyle, "tracked DEM fault tip"});
    plot::draw_legend_item(page, ml + pw + gap, ly + 12,
                           {LegendItem::Kind::marker, kFrontStyle, "broken-bond fault front"});
  });
}

}  // namespace tridem::app
