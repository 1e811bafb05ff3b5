#include "plot/ps_figure.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "common/format.hpp"
#include "plot/calibration_figure.hpp"
#include "plot/chart.hpp"
#include "study/ensemble.hpp"
#include "study/estimators.hpp"
#include "study/folder.hpp"
#include "study/verdicts/ancova.hpp"
#include "study/verdicts/stats.hpp"

namespace tridem::app {

namespace {

namespace fs = std::filesystem;
using plot::ChartFrame;
using plot::LegendItem;
using plot::Marker;
using plot::Page;
using plot::Series;
using plot::SeriesPart;
using plot::SeriesStyle;

const std::vector<SeriesStyle>& styles() {
  static const std::vector<SeriesStyle> s = {
      {Marker::disc, true, plot::colors::black, 0},
      {Marker::square, true, plot::colors::blue, 0},
      {Marker::triangle, true, plot::Color{0.80, 0.20, 0.10, 1}, 0},
      {Marker::diamond, true, plot::colors::green, 0},
      {Marker::disc, true, plot::colors::orange, 0},
      {Marker::square, true, plot::colors::grey, 0}};
  return s;
}

std::string shown(const std::string& text) {
  return text.size() >= 2 && text.front() == '"' ? text.substr(1, text.size() - 2) : text;
}

double number(const std::string& text) {
  std::istringstream in(text);
  double v = NAN;
  in >> v;
  return in && in.eof() ? v : NAN;
}

struct PsPoint {
  std::string series;
  double x = NAN;
  verdicts::Stats ps;
  verdicts::Interval ci{NAN, NAN};
  int on_bound = 0;
  std::vector<double> run_x, run_ps;  // every packing's x and p/s (the trend tests)
};

// The trend of p/s against x (log10 x on a log axis) over the runs of `points`: the OLS slope
// with its 95 % t interval and the one-sided Jonckheere-Terpstra p of p/s increasing with x (the
// points as ordered groups), as in the paper study's trend rows (docs/sweep.md).
std::string trend_row(const std::string& name, const std::vector<const PsPoint*>& points,
                      bool log_x) {
  std::vector<double> x, y;
  std::vector<const PsPoint*> sorted = points;
  std::sort(sorted.begin(), sorted.end(), [](auto* a, auto* b) { return a->x < b->x; });
  std::vector<std::vector<double>> groups;
  for (const PsPoint* p : sorted) {
    for (std::size_t r = 0; r < p->run_ps.size(); ++r) {
      x.push_back(log_x ? std::log10(p->run_x[r]) : p->run_x[r]);
      y.push_back(p->run_ps[r]);
    }
    groups.push_back(p->run_ps);
  }
  const verdicts::SlopeTest t = verdicts::ols_slope(x, y);
  const verdicts::JTTest jt = verdicts::jonckheere_terpstra(groups);
  std::ostringstream row;
  row << '"' << name << "\"," << t.n << ',' << (log_x ? "log10" : "linear") << ','
      << fmt::shortest(t.slope) << ',' << fmt::shortest(t.lo) << ',' << fmt::shortest(t.hi) << ','
      << fmt::shortest(t.p) << ',' << fmt::shortest(jt.p_increasing) << '\n';
  return row.str();
}

// Do the series collapse onto one line of p/s against x (log10 x on a log axis)? The analysis of
// covariance of the packings' p/s (verdicts/ancova.hpp): the common slope, each series' offset
// from the first, and the F tests of the offsets and of a line per series against one line.
std::string collapse_rows(const std::vector<PsPoint>& points,
                          const std::vector<std::string>& series, bool log_x) {
  std::vector<double> x, y;
  std::vector<int> group;
  for (const PsPoint& p : points) {
    const auto g = std::find(series.begin(), series.end(), p.series) - series.begin();
    for (std::size_t r = 0; r < p.run_ps.size(); ++r) {
      x.push_back(log_x ? std::log10(p.run_x[r]) : p.run_x[r]);
      y.push_back(p.run_ps[r]);
      group.push_back(static_cast<int>(g));
    }
  }
  const verdicts::CollapseTest t = verdicts::collapse_test(x, y, group);
  auto name = [](const std::string& s) { return s.empty() ? std::string("every case") : s; };
  std::ostringstream csv;
  csv << "quantity,series,value,t95_lo,t95_hi,df1,df2,p,runs,x_scale\n";
  const std::string tail = "," + std::to_string(t.n) + (log_x ? ",log10" : ",linear") + "\n";
  csv << "common slope,all," << fmt::shortest(t.slope) << ',' << fmt::shortest(t.slope_ci.lo) << ','
      << fmt::shortest(t.slope_ci.hi) << ",,,," << tail;
  for (std::size_t g = 0; g < t.offset.size(); ++g)
    csv << "offset,\"" << name(series[g + 1]) << " - " << name(series[0]) << "\","
        << fmt::shortest(t.offset[g]) << ',' << fmt::shortest(t.offset_ci[g].lo) << ','
        << fmt::shortest(t.offset_ci[g].hi) << ",,,," << tail;
  csv << "F offsets per series,all," << fmt::shortest(t.offsets.statistic) << ",,,"
      << fmt::shortest(t.offsets.df) << ',' << fmt::shortest(t.offsets_df2) << ','
      << fmt::shortest(t.offsets.p) << tail;
  csv << "F a line per series,all," << fmt::shortest(t.lines.statistic) << ",,,"
      << fmt::shortest(t.lines.df) << ',' << fmt::shortest(t.lines_df2) << ','
      << fmt::shortest(t.lines.p) << tail;
  return csv.str();
}

// The study estimator's converged p/s of a run (NaN without one).
double study_ps(const study::CaseMeasures& m, bool& on_bound) {
  const study::EstimatorFit* f = m.estimate(study::kStudyEstimator);
  if (!f || !f->fit.present || f->converged == 0.0) return NAN;
  on_bound = !f->fit.at_bound.empty();
  return f->fit.value(fit::kPs);
}

}  // namespace

void plot_ps_figure(const fs::path& dir, const std::string& x_name,
                    const std::vector<std::string>& series_keys, const fs::path& output) {
  if (x_name.empty())
    throw input_error("--x", "\"\"",
                      "--figure ps needs the x axis: a simulate key (e.g. breaking-strain) or a "
                      "table column (e.g. gravity_number)");
  const std::vector<study::CaseRuns> groups = study::group_seeds(dir, study::folder_case_runs(dir));
  if (groups.empty()) throw input_error("input", dir.string(), "no case in this sweep folder");
  std::vector<std::map<std::string, std::string>> settings;
  for (const study::CaseRuns& g : groups) settings.push_back(run_settings(dir / g.runs.front()));
  std::string x_key = x_name;
  std::replace(x_key.begin(), x_key.end(), '_', '-');
  const bool x_is_key = settings.front().count(x_key) != 0;
  const study::Column<study::CaseMeasures>* x_column = nullptr;
  for (const auto& c : study::table_columns())
    if (c.name == x_name) x_column = &c;
  if (!x_is_key && x_column == nullptr)
    throw input_error("--x", x_name,
                      "neither a tridem simulate key that changes results nor a table.csv column "
                      "(docs/sweep.md)");
  const auto differs = [&](const std::string& k) {
    return std::any_of(settings.begin(), settings.end(), [&](const auto& s) {
      return !s.count(k) || s.at(k) != settings.front().at(k);
    });
  };
  std::vector<std::string> keys = series_keys;
  for (std::string& k : keys) {
    std::replace(k.begin(), k.end(), '_', '-');
    if (settings.front().count(k) == 0)
      throw input_error("--series", k, "not a tridem simulate key that changes results");
  }
  if (series_keys.empty())
    for (const auto& [k, v] : settings.front())
      if (k != x_key && differs(k)) keys.push_back(k);

  std::vector<PsPoint> points;
  const std::vector<study::CaseEnsemble> ensembles =
      study::measure_ensembles(dir, groups, study::MeasureOptions{});
  for (std::size_t g = 0; g < groups.size(); ++g) {
    PsPoint p;
    for (const std::string& k : keys)
      p.series += (p.series.empty() ? "" : ", ") + k + " = " + shown(settings[g].at(k));
    std::vector<double> ps, xs;
    for (const study::CaseMeasures& m : ensembles[g].runs) {
      bool bound = false;
      const double v = study_ps(m, bound);
      if (!std::isfinite(v)) continue;
      ps.push_back(v);
      p.on_bound += bound;
      if (x_column) xs.push_back(x_column->number(m));
      p.run_ps.push_back(v);
      p.run_x.push_back(x_column ? xs.back() : number(settings[g].at(x_key)));
    }
    if (ps.empty()) continue;
    p.x = x_is_key ? number(settings[g].at(x_key)) : verdicts::stats_of(xs).mean;
    p.ps = verdicts::stats_of(ps);
    if (p.ps.n >= 2) p.ci = verdicts::t_interval(p.ps, 0.95);
    if (std::isfinite(p.x)) points.push_back(p);
  }
  if (points.empty())
    throw input_error("input", dir.string(), "no case with a converged study-estimator fit");

  std::vector<std::string> series;
  double x_lo = INFINITY, x_hi = -INFINITY, y_hi = 3.5;
  for (const PsPoint& p : points) {
    if (std::find(series.begin(), series.end(), p.series) == series.end())
      series.push_back(p.series);
    x_lo = std::min(x_lo, p.x);
    x_hi = std::max(x_hi, p.x);
    y_hi = std::max(y_hi, 1.1 * (std::isfinite(p.ci.hi) ? p.ci.hi : p.ps.mean));
  }
  const bool log_x = x_lo > 0 && x_hi / x_lo > 4;
  double x_min = x_lo - 0.08 * (x_hi - x_lo + 1e-9), x_max = x_hi + 0.08 * (x_hi - x_lo + 1e-9);
  if (log_x) {
    const double pad = std::pow(x_hi / x_lo, 0.08);
    x_min = x_lo / pad;
    x_max = x_hi * pad;
  }

  std::ostringstream csv;
  csv << "series,x,n,ps_mean,ps_sd,ps_t95_lo,ps_t95_hi,on_bound\n";
  for (const PsPoint& p : points)
    csv << '"' << (p.series.empty() ? "every case" : p.series) << "\"," << fmt::shortest(p.x) << ','
        << p.ps.n << ',' << fmt::shortest(p.ps.mean) << ',' << fmt::shortest(p.ps.sd) << ','
        << fmt::shortest(p.ci.lo) << ',' << fmt::shortest(p.ci.hi) << ',' << p.on_bound << '\n';
  fs::path table = output;
  table.replace_extension(".csv");
  study::write_text_file(table, csv.str());
  std::string trends =
      "series,runs,x_scale,slope,slope_t95_lo,slope_t95_hi,p_slope,jt_p_increasing\n";
  std::vector<const PsPoint*> all;
  for (const std::string& name : series) {
    std::vector<const PsPoint*> of;
    for (const PsPoint& p : points)
      if (p.series == name) of.push_back(&p);
    all.insert(all.end(), of.begin(), of.end());
    trends += trend_row(name.empty() ? "every case" : name, of, log_x);
  }
  if (series.size() > 1) trends += trend_row("pooled", all, log_x);
  fs::path trend_table = output;
  trend_table.replace_extension();
  trend_table += "-trend.csv";
  study::write_text_file(trend_table, trends);
  if (series.size() > 1) {
    fs::path collapse_table = output;
    collapse_table.replace_extension();
    collapse_table += "-collapse.csv";
    study::write_text_file(collapse_table, collapse_rows(points, series, log_x));
  }

  const double pw = 300, ph = 190, ml = 46, mt = 22, mr = 14;
  const double legend_top = mt + ph + 46;
  const double height = legend_top + 12.0 * static_cast<double>(series.size() + 1) + 6;
  const std::string x_label =
      (x_is_key ? x_key : x_name) + (log_x ? " (log scale)" : "") + (x_is_key ? "" : ", measured");
  plot::write_chart(output, ml + pw + mr, height, [&](Page& page) {
    const ChartFrame f{ml, mt, pw, ph, x_min, x_max, 0, std::min(y_hi, 20.0), log_x};
    std::vector<std::pair<Series, SeriesStyle>> drawn;
    {
      const Page::Clip clip = page.clip(f.area());  // the bars; the markers after, unclipped
      for (std::size_t s = 0; s < series.size(); ++s) {
        Series line;
        for (const PsPoint& p : points) {
          if (p.series != series[s]) continue;
          line.x.push_back(p.x);
          line.y.push_back(p.ps.mean);
          line.lo.push_back(p.ci.lo);
          line.hi.push_back(p.ci.hi);
          line.open.push_back(p.on_bound > 0);
        }
        SeriesStyle style = styles()[s % styles().size()];
        style.offset_pt =
            (static_cast<double>(s) - 0.5 * static_cast<double>(series.size() - 1)) * 5;
        draw_series(page, f, line, style, SeriesPart::bars);
        drawn.emplace_back(std::move(line), style);
      }
    }
    for (const auto& [line, style] : drawn) draw_series(page, f, line, style, SeriesPart::markers);
    draw_frame(page, f, std::string("p/s, study estimator (") + study::kStudyEstimator + ")",
               x_label, "p/s");
    for (std::size_t s = 0; s < series.size(); ++s)
      plot::draw_legend_item(page, ml, legend_top + 12.0 * static_cast<double>(s),
                             {LegendItem::Kind::marker, styles()[s % styles().size()],
                              series[s].empty() ? std::string("every case") : series[s]});
    plot::draw_legend_item(page, ml, legend_top + 12.0 * static_cast<double>(series.size()),
                           {LegendItem::Kind::text,
                            {},
                            "mean over packings, bars 95 % t interval; open: a fit on a bound"});
  });
}

}  // namespace tridem::app
