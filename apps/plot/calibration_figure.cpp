// The calibration figure (see calibration_figure.hpp): a sweep folder's ensemble measures
// against a swept key's value, drawn as plot/chart x-y panels.
#include "plot/calibration_figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

#include "common/errors.hpp"
#include "config/simulate_config.hpp"
#include "config/toml_file.hpp"
#include "plot/chart.hpp"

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

}  // namespace

std::map<std::string, std::string> run_settings(const fs::path& run_dir) {
  const fs::path file = run_dir / "case.toml";
  std::ifstream in(file);
  if (!in)
    throw input_error("input", run_dir.string(), "no readable case.toml in this case directory");
  std::ostringstream text;
  text << in.rdbuf();
  const toml::table resolved = parse_toml_text(
      resolved_config_toml(resolve_simulate_config(text.str(), file.string()), true),
      file.string());
  std::map<std::string, std::string> settings;
  for (const auto& [key, value] : resolved) settings[std::string(key.str())] = toml_text(value);
  settings.erase("seed");
  // Listed only when not the default (the hashes of the runs made before they existed): every
  // case has a value, so that cases compare key by key.
  settings.emplace("resolution", "1");
  settings.emplace("sense", "\"reverse\"");
  return settings;
}

namespace {

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// A TOML number's value; NaN for anything else.
double toml_number(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size() ? v : NAN;
}

// A TOML value as a legend shows it: strings without their quotes.
std::string shown_value(const std::string& text) {
  return text.size() >= 2 && text.front() == '"' && text.back() == '"'
             ? text.substr(1, text.size() - 2)
             : text;
}

// The unit of a simulate key ("" for none), as its flag's help gives it.
std::string key_unit(const std::string& key) {
  std::string unit;
  dem::for_each_param([&](const auto& spec) {
    if (spec.key == key) unit = spec.unit;
  });
  return unit;
}

const std::function<double(const study::CaseMeasures&)>& table_measure(const std::string& name) {
  for (const auto& column : study::table_columns())
    if (column.name == name) return column.number;
  throw std::logic_error("no table column " + name);
}

// A panel of the calibration figure: table columns (docs/sweep.md) drawn filled, then open;
// the paper's target as a shaded band and/or a dashed line.
struct CalibrationPanel {
  std::string title, y_label;
  std::vector<std::string> columns;
  double band_lo = NAN, band_hi = NAN, target = NAN;
  double y_min = NAN, y_max = NAN;  // fixed range (NaN: from the data and the target)
};

const std::vector<SeriesStyle>& series_styles() {
  static const std::vector<SeriesStyle> styles = {
      {Marker::disc, true, plot::colors::black, 0},
      {Marker::square, true, plot::colors::blue, 0},
      {Marker::triangle, true, Color{0.80, 0.20, 0.10, 1}, 0},
      {Marker::diamond, true, plot::colors::green, 0},
      {Marker::disc, true, plot::colors::orange, 0},
      {Marker::square, true, plot::colors::grey, 0}};
  return styles;
}

const Color kTargetBand{0.95, 0.60, 0.15, 0.25};
const Color kTargetLine{0.80, 0.10, 0.10, 1};

}  // namespace

Calibration calibration_cases(const fs::path& dir, const std::string& x_key) {
  if (x_key.empty())
    throw input_error(
        "--x", "\"\"",
        "--figure calibration needs the simulate key the cases differ in (e.g. --x gravity)");
  std::string key = x_key;
  std::replace(key.begin(), key.end(), '_', '-');
  const std::vector<study::CaseRuns> groups = study::group_seeds(dir, study::folder_case_runs(dir));
  if (groups.empty()) throw input_error("input", dir.string(), "no case in this sweep folder");
  std::vector<std::map<std::string, std::string>> settings;
  for (const study::CaseRuns& g : groups) settings.push_back(run_settings(dir / g.runs.front()));
  if (settings.front().count(key) == 0)
    throw input_error(
        "--x", x_key,
        "not a tridem simulate key that changes results (tridem simulate --help lists them)");
  std::vector<std::string> differing;
  // (a named pair, not a structured binding: clang 14, the fuzz build's compiler, cannot capture
  // a binding in a lambda)
  for (const auto& setting : settings.front())
    if (std::any_of(settings.begin(), settings.end(),
                    [&](const auto& s) { return s.at(setting.first) != setting.second; }))
      differing.push_back(setting.first);
  if (std::find(differing.begin(), differing.end(), key) == differing.end())
    throw input_error(
        "--x", x_key,
        "every case of " + dir.string() + " has " + key + " = " + settings.front().at(key) +
            "; the x axis needs a key whose value differs between the cases (" +
            (differing.empty() ? "no key differs" : "they differ in " + joined(differing)) + ")");
  std::erase(differing, key);
  if (differing.size() > 1)
    throw input_error("--x", x_key,
                      "the cases differ in " + joined(differing) + " besides " + key +
                          "; the figure draws one series per value of one more key at most");
  Calibration c;
  c.x_key = key;
  c.series_key = differing.empty() ? "" : differing.front();
  auto shared = [&](const std::string& k) {
    const bool same = std::all_of(settings.begin(), settings.end(),
                                  [&](const auto& s) { return s.at(k) == settings.front().at(k); });
    return same ? toml_number(settings.front().at(k)) : NAN;
  };
  c.dip_deg = shared("dip");
  c.cover_thickness = shared("cover-thickness");
  std::vector<std::string> series_order;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    CalibrationCase one{groups[g],
                        toml_number(settings[g].at(key)),
                        c.series_key.empty() ? "" : settings[g].at(c.series_key),
                        {}};
    if (!std::isfinite(one.x))
      throw input_error("--x", x_key,
                        "must be a number in every case (case " + groups[g].name + ": " + key +
                            " = " + settings[g].at(key) + ")");
    if (std::find(series_order.begin(), series_order.end(), one.series) == series_order.end())
      series_order.push_back(one.series);
    c.cases.push_back(std::move(one));
  }
  auto rank = [&](const CalibrationCase& k) {
    return std::find(series_order.begin(), series_order.end(), k.series) - series_order.begin();
  };
  std::stable_sort(c.cases.begin(), c.cases.end(),
                   [&](const CalibrationCase& a, const CalibrationCase& b) {
                     return rank(a) != rank(b) ? rank(a) < rank(b) : a.x < b.x;
                   });
  return c;
}

void measure_calibration(const fs::path& dir, Calibration& c) {
  std::vector<study::CaseRuns> runs;
  for (const CalibrationCase& k : c.cases) runs.push_back(k.runs);
  std::vector<study::CaseEnsemble> ensembles =
      study::measure_ensembles(dir, runs, study::MeasureOptions{});
  for (std::size_t k = 0; k < c.cases.size(); ++k) c.cases[k].ensemble = std::move(ensembles[k]);
}

// Five panels against the x key's value: (a) forelimb mean dip with the paper's 25 +- 5 deg
// (statement S4, Fig. 4d), (b) the fault in the cover (corner -> tracked tip, filled; the front
// cluster's main fault, open) with the basement dip, (c) zone width, (d) the fraction of packings
// whose front breached the cover, (e) the footwall's cover level with the cover thickness. A
// point is the mean over a case's packings, its bar +- one sd (none with one packing); one
// series per value of the series key. Log x axis when the values span more than a factor 4.
void plot_calibration(const Calibration& c, const std::string& input, const fs::path& output) {
  if (std::none_of(c.cases.begin(), c.cases.end(),
                   [](const CalibrationCase& k) { return !k.ensemble.runs.empty(); }))
    throw input_error("input", input, "no finished case in this sweep folder");
  std::vector<std::string> series_values;
  double x_lo = INFINITY, x_hi = -INFINITY;
  for (const CalibrationCase& k : c.cases) {
    if (std::find(series_values.begin(), series_values.end(), k.series) == series_values.end())
      series_values.push_back(k.series);
    x_lo = std::min(x_lo, k.x);
    x_hi = std::max(x_hi, k.x);
  }
  const bool log_x = x_lo > 0 && x_hi / x_lo > 4;
  double x_min = x_lo - 0.08 * (x_hi - x_lo), x_max = x_hi + 0.08 * (x_hi - x_lo);
  if (log_x) {
    const double pad = std::pow(x_hi / x_lo, 0.08);
    x_min = x_lo / pad;
    x_max = x_hi * pad;
  }
  const std::string unit = key_unit(c.x_key);
  const std::string x_label =
      c.x_key + (unit.empty() ? "" : " [" + unit + "]") + (log_x ? " (log scale)" : "");
  const std::vector<CalibrationPanel> panels = {
      {"(a) forelimb mean dip", "dip [deg]", {"forelimb_dip_deg"}, 20, 30, NAN, NAN, NAN},
      {"(b) fault angle in the cover",
       "angle from horizontal [deg]",
       {"fault_angle_in_cover_deg", "front_cluster_angle_deg"},
       NAN,
       NAN,
       c.dip_deg,
       NAN,
       NAN},
      {"(c) deformation zone width", "width [km]", {"zone_width_km"}, NAN, NAN, NAN, NAN, NAN},
      {"(d) front breached the cover",
       "fraction of packings",
       {"front_breached"},
       NAN,
       NAN,
       NAN,
       -0.05,
       1.05},
      {"(e) cover level, footwall",
       "level [length units]",
       {"footwall_level"},
       NAN,
       NAN,
       c.cover_thickness,
       NAN,
       NAN}};
  const std::vector<SeriesStyle>& styles = series_styles();
  // Legend under the panels, two columns: the series (when there are several), then what (b)'s
  // open markers, the band and the lines mean.
  std::vector<LegendItem> legend;
  if (!c.series_key.empty())
    for (std::size_t s = 0; s < series_values.size(); ++s)
      legend.push_back({LegendItem::Kind::marker, styles[s % styles.size()],
                        c.series_key + " = " + shown_value(series_values[s])});
  if (legend.size() % 2 == 1) legend.push_back({LegendItem::Kind::text, {}, ""});
  legend.push_back({LegendItem::Kind::marker,
                    {Marker::disc, false, plot::colors::black, 0},
                    "(b) open: front cluster main fault; filled: corner to tip"});
  legend.push_back({LegendItem::Kind::band,
                    {Marker::disc, true, kTargetBand, 0},
                    "(a) paper's forelimb dip, 25 +- 5 deg (Fig. 4d)"});
  legend.push_back({LegendItem::Kind::dashed_line,
                    {Marker::disc, true, kTargetLine, 0},
                    "(b) basement dip, (e) cover thickness"});
  legend.push_back({LegendItem::Kind::text, {}, "points: mean over packings, bars +- 1 sd"});
  const std::size_t columns = 3, legend_columns = 2;
  const double pw = 165, ph = 120, ml = 50, mt = 22, col_gap = 62, row_gap = 62, mr = 14;
  const double width =
      ml + static_cast<double>(columns) * pw + static_cast<double>(columns - 1) * col_gap + mr;
  const double legend_top = mt + 2 * ph + row_gap + 46;
  const auto legend_rows =
      static_cast<double>((legend.size() + legend_columns - 1) / legend_columns);
  const double height = legend_top + legend_rows * 12 + 6;
  plot::write_chart(output, width, height, [&](Page& page) {
    for (std::size_t p = 0; p < panels.size(); ++p) {
      const CalibrationPanel& panel = panels[p];
      // One Series per (column, series value); m-th of them offset (m - (count - 1) / 2) x 4.5 pt.
      std::vector<std::pair<Series, SeriesStyle>> drawn;
      double lo = INFINITY, hi = -INFINITY;
      const std::size_t count = panel.columns.size() * series_values.size();
      for (std::size_t col = 0; col < panel.columns.size(); ++col)
        for (std::size_t s = 0; s < series_values.size(); ++s) {
          const auto& measure = table_measure(panel.columns[col]);
          Series series;
          for (const CalibrationCase& k : c.cases) {
            if (k.series != series_values[s]) continue;
            std::vector<double> v;
            for (const study::CaseMeasures& m : k.ensemble.runs) v.push_back(measure(m));
            const study::Stats st = study::stats_of(v);
            if (st.n == 0) continue;
            series.x.push_back(k.x);
            series.y.push_back(st.mean);
            series.lo.push_back(st.n >= 2 ? st.mean - st.sd : NAN);
            series.hi.push_back(st.n >= 2 ? st.mean + st.sd : NAN);
            for (double y : {st.mean, series.lo.back(), series.hi.back()})
              if (std::isfinite(y)) lo = std::min(lo, y), hi = std::max(hi, y);
          }
          SeriesStyle style = styles[s % styles.size()];
          style.filled = col == 0;
          const std::size_t m = col * series_values.size() + s;
          style.offset_pt = (static_cast<double>(m) - 0.5 * static_cast<double>(count - 1)) * 4.5;
          drawn.emplace_back(std::move(series), style);
        }
      for (double y : {panel.band_lo, panel.band_hi, panel.target})
        if (std::isfinite(y)) lo = std::min(lo, y), hi = std::max(hi, y);
      if (!std::isfinite(lo)) lo = 0, hi = 1;
      const double pad = hi > lo ? 0.1 * (hi - lo) : 1.0;
      const double y_min = std::isfinite(panel.y_min) ? panel.y_min : lo - pad;
      const double y_max = std::isfinite(panel.y_max) ? panel.y_max : hi + pad;
      const double left = ml + static_cast<double>(p % columns) * (pw + col_gap);
      const double top = mt + static_cast<double>(p / columns) * (ph + row_gap);
      const ChartFrame f{left, top, pw, ph, x_min, x_max, y_min, y_max, log_x};
      {
        const Page::Clip clip = page.clip(f.area());
        if (std::isfinite(panel.band_lo))
          plot::draw_band(page, f, panel.band_lo, panel.band_hi, kTargetBand);
        if (std::isfinite(panel.target)) plot::draw_target_line(page, f, panel.target, kTargetLine);
        for (const auto& [series, style] : drawn)
          draw_series(page, f, series, style, SeriesPart::bars);
      }
      for (const auto& [series, style] : drawn)
        draw_series(page, f, series, style, SeriesPart::markers);
      draw_frame(page, f, panel.title, x_label, panel.y_label);
    }
    const double column_width = (width - ml - mr) / static_cast<double>(legend_columns);
    for (std::size_t i = 0; i < legend.size(); ++i)
      plot::draw_legend_item(page, ml + static_cast<double>(i % legend_columns) * column_width,
                             legend_top + static_cast<double>(i / legend_columns) * 12, legend[i]);
  });
}

}  // namespace tridem::app
