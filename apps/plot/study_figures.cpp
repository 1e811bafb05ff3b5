// Study figures (see study_figures.hpp). Frames and vectors are drawn on plot::Canvas (equal
// scales, no vertical exaggeration); the p/s charts are x-y charts drawn with cairo directly.
#include "plot/study_figures.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "config/simulate_config.hpp"
#include "config/toml_file.hpp"
#include "dem/observers.hpp"
#include "io/run_file.hpp"
#include "plot/canvas.hpp"
#include "plot/dem_frame.hpp"
#include "study/cases.hpp"
#include "study/ensemble.hpp"
#include "study/folder.hpp"
#include "study/measure.hpp"

namespace tridem::app {

namespace {

namespace fs = std::filesystem;
using plot::Canvas;
using plot::Color;
using plot::Stroke;

constexpr double kDeg = 180.0 / std::numbers::pi;

Eigen::Matrix2Xd shifted(const Eigen::Matrix2Xd& points, double dy) {
  Eigen::Matrix2Xd out = points;
  out.row(1).array() += dy;
  return out;
}

// Height of the tallest frame's cover [length].
double cover_top(const RunData& run) {
  double top = 0;
  for (const auto& [step, f] : run.frames)
    for (Eigen::Index i = 0; i < f.position.cols(); ++i) top = std::max(top, f.position(1, i) + run.radius[i]);
  return top;
}

// The frames of paper figs 4-10: those at the paper's steps (330,000, 660,000, 858,000 and
// 1,056,000 of 1,056,000; scaled to the run's length, as tridem sweep stores them) when the run
// has them all, else its last four.
std::vector<const RunFrame*> paper_frames(const RunData& run) {
  const std::vector<long> paper = study::paper_frame_steps(run.steps);
  std::vector<const RunFrame*> frames;
  for (long step : paper) {
    const auto f = run.frames.find(step);
    if (f == run.frames.end()) break;
    frames.push_back(&f->second);
  }
  if (frames.size() == paper.size()) return frames;
  frames.clear();
  for (const auto& [step, f] : run.frames) frames.push_back(&f);
  if (frames.size() > 4) frames.erase(frames.begin(), frames.end() - 4);
  return frames;
}

// Paper figs 4-10: four frames (paper_frames), stacked top to bottom in step order.
void plot_frames(const RunData& run, const fs::path& output) {
  if (run.frames.empty()) throw input_error("input", "run file", "has no frames to draw");
  const std::vector<const RunFrame*> frames = paper_frames(run);
  const double depth = 6.0;  // basement shown below the cover [length]
  const double height = cover_top(run) + 4.0, gap = 4.0, pitch = height + depth + gap;
  const auto n = static_cast<double>(frames.size());
  const plot::Box box{0, run.width, -depth - (n - 1) * pitch, height};
  const std::vector<Color> palette = {dem_palette::bed_light, dem_palette::bed_dark, dem_palette::welded};
  // The key sits below the axes: inside, a boxed legend would hide part of the top panel's cover.
  // Labels of at most ~20 characters: the legend's columns are 120 pt wide.
  const std::vector<Canvas::LegendEntry> legend = {{"marker beds", Stroke{}, true, dem_palette::bed_light},
                                                   {"(alternate beds)", Stroke{}, true, dem_palette::bed_dark},
                                                   {"welded to basement", Stroke{}, true, dem_palette::welded},
                                                   {"broken bond", Stroke{dem_palette::crack, 1.0, {}}, false, {}}};
  AtomicOutput out(output, "-o");
  plot::Layout layout;
  layout.plot_width_pt = 330;
  layout.max_plot_height_pt = 2000;
  layout.margin_bottom_pt += Canvas::legend_height_below(legend.size(), layout.plot_width_pt, layout) + 4;
  Canvas c(out.temp_path(), Canvas::format_for(output, "-o"), box, layout);
  std::vector<int> colour(run.bed.size());
  for (std::size_t i = 0; i < run.bed.size(); ++i)
    colour[i] = run.kind[i] != 0 ? 2 : (run.bed[i] % 2 == 0 ? 0 : 1);
  std::vector<double> radius(run.radius.data(), run.radius.data() + run.radius.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const RunFrame& f = *frames[k];
    const double dy = -static_cast<double>(k) * pitch;
    // Basement blocks, cut at the panel's bottom so panels do not overlap.
    auto clip = [&](const Eigen::Matrix2Xd& outline) {
      Eigen::Matrix2Xd o = outline;
      for (Eigen::Index q = 0; q < o.cols(); ++q) o(1, q) = std::max(o(1, q), -depth);
      return shifted(o, dy);
    };
    if (f.footwall_outline.cols() > 2) c.polygon(clip(f.footwall_outline), dem_palette::footwall);
    if (f.hanging_wall_outline.cols() > 2) c.polygon(clip(f.hanging_wall_outline), dem_palette::hanging_wall);
    c.circles(shifted(f.position, dy), radius, colour, palette);
    // Broken bonds at this frame, as short dark-red segments between the two discs.
    for (std::size_t b = 0; b < f.bond_intact.size(); ++b) {
      if (f.bond_intact[b] != 0) continue;
      Eigen::Matrix2Xd seg(2, 2);
      seg.col(0) = f.position.col(run.bond_i[b]);
      seg.col(1) = f.position.col(run.bond_j[b]);
      c.polyline(shifted(seg, dy), Stroke{dem_palette::crack, 0.5, {}});
    }
    char label[160];
    std::snprintf(label, sizeof label, "(%c) step %ld, slip %.1f (%.2f km), %ld bonds broken", static_cast<char>('a' + k),
                  f.step, f.slip, f.slip * 0.25, f.broken_bonds);
    c.text({1.0, dy + height - 0.5}, label, 0, 0, 1);
  }
  char title[160];
  std::snprintf(title, sizeof title, "dip %.0f deg, breaking strain %.3g, %ld discs", run.fault_dip_deg,
                run.breaking_strain, static_cast<long>(run.particles));
  c.title(title);
  c.axes("x [length units; 1 = 250 m]", "y [length units], panels offset");
  c.scale_bar(4.0, "1 km");
  c.legend(legend, Canvas::Place::below);
  c.finish();
  out.commit();
}

// Paper fig. 11: displacement over a window, averaged on a grid, drawn exaggerated from the
// window-start positions, with the best-fit trishear zone (fault, zone boundaries) over it.
void plot_vectors(const RunData& run, const fs::path& input, const StudyPlotOptions& o, const fs::path& output) {
  if (run.displacement.empty()) throw input_error("input", input.string(), "has no displacement windows (/displacement)");
  if (!(o.exaggeration > 0)) throw input_error("--exaggeration", o.exaggeration, "must be > 0");
  if (!(o.grid > 0)) throw input_error("--grid", o.grid, "must be > 0");
  auto window = run.displacement.begin();
  if (!o.window.empty()) {
    std::string stored;
    for (auto it = run.displacement.begin(); it != run.displacement.end(); ++it) {
      const std::string key = study::window_key(it->first.first, it->first.second);
      stored += (stored.empty() ? "" : ", ") + key;
      if (key == o.window) window = it;
    }
    if (study::window_key(window->first.first, window->first.second) != o.window)
      throw input_error("--window", o.window, "not a stored displacement window (stored: " + stored + ")");
  }
  const auto [a, b] = window->first;
  const auto start = run.frames.find(a);
  if (start == run.frames.end())
    throw input_error("--window", study::window_key(a, b),
                      "the run file has no frame at the window start (tridem sweep stores one; with simulate add "
                      "--frames " + std::to_string(a) + ",...)");
  const Eigen::Matrix2Xd& pos = start->second.position;
  const dem::GriddedField g = dem::grid_displacement(pos, window->second, o.grid);

  const double top = cover_top(run) + 1.0;
  // The central part, as the paper's Fig. 11: 1.5 cover thicknesses (at least 10 units) each
  // side of the moved basement corner.
  const dem::Geometry geometry = study::run_geometry(run);
  const RunFrame& f = start->second;
  const double corner_x = run.tip_x + f.slip * geometry.up_dip().x();
  const double half = std::max(10.0, 1.5 * (top - run.basement_top_y));
  const plot::Box box{std::max(0.0, corner_x - half), std::min(run.width, corner_x + half), -4.0, top};
  // The transition zone shaded: cells of free discs whose mean displacement along the fault lies
  // between 1 - transition_fraction and transition_fraction of the slip increment (neither the
  // rigid hanging wall nor the fixed footwall; the cells dem::transition_zone measures).
  const study::MeasureOptions measure;
  const double increment = static_cast<double>(b - a) * run.slip_per_step;
  std::vector<Eigen::Index> free;
  for (std::size_t i = 0; i < run.kind.size(); ++i)
    if (run.kind[i] == 0) free.push_back(static_cast<Eigen::Index>(i));
  Eigen::Matrix2Xd free_pos(2, static_cast<Eigen::Index>(free.size())), free_disp(2, free_pos.cols());
  for (std::size_t k = 0; k < free.size(); ++k) {
    free_pos.col(static_cast<Eigen::Index>(k)) = pos.col(free[k]);
    free_disp.col(static_cast<Eigen::Index>(k)) = window->second.col(free[k]);
  }
  const dem::GriddedField zone_cells = dem::grid_displacement(free_pos, free_disp, measure.transition_cell);
  const Color shade{0.95, 0.60, 0.15, 0.35};
  std::vector<Canvas::LegendEntry> legend = {{"displacement x " + std::to_string(static_cast<int>(o.exaggeration)), Stroke{}, false, {}}};
  if (increment > 0) {
    // Labels of at most ~20 characters: the legend's columns are 120 pt wide.
    legend.push_back({"transition " + std::to_string(static_cast<int>(std::lround(100 * (1 - measure.transition_fraction)))) + "-" +
                          std::to_string(static_cast<int>(std::lround(100 * measure.transition_fraction))) + " %",
                      Stroke{}, true, shade});
  }
  plot::Layout layout;
  layout.plot_width_pt = 330;
  layout.margin_bottom_pt += Canvas::legend_height_below(legend.size() + 1, layout.plot_width_pt, layout) + 4;
  AtomicOutput out(output, "-o");
  Canvas c(out.temp_path(), Canvas::format_for(output, "-o"), box, layout);
  if (f.footwall_outline.cols() > 2) c.polygon(f.footwall_outline, dem_palette::footwall);
  if (f.hanging_wall_outline.cols() > 2) c.polygon(f.hanging_wall_outline, dem_palette::hanging_wall);
  if (increment > 0)
    for (int r = 0; r < zone_cells.ny; ++r)
      for (int col = 0; col < zone_cells.nx; ++col) {
        if (zone_cells.count(r, col) == 0) continue;
        const double along = (zone_cells.ux(r, col) * geometry.up_dip().x() + zone_cells.uy(r, col) * geometry.up_dip().y()) / increment;
        if (along >= measure.transition_fraction || along <= 1 - measure.transition_fraction) continue;
        const double x0 = zone_cells.x0 + col * zone_cells.dx, y0 = zone_cells.y0 + r * zone_cells.dx;
        Eigen::Matrix2Xd cell(2, 4);
        cell << x0, x0 + zone_cells.dx, x0 + zone_cells.dx, x0, y0, y0, y0 + zone_cells.dx, y0 + zone_cells.dx;
        c.polygon(cell, shade);
      }
  for (int r = 0; r < g.ny; ++r)
    for (int col = 0; col < g.nx; ++col) {
      if (g.count(r, col) == 0) continue;
      const Eigen::Vector2d from(g.x0 + (col + 0.5) * g.dx, g.y0 + (r + 0.5) * g.dx);
      const Eigen::Vector2d u(g.ux(r, col), g.uy(r, col));
      if (u.norm() * o.exaggeration < 0.05 * o.grid) continue;
      c.arrow(from, from + o.exaggeration * u, Stroke{plot::colors::black, 0.4, {}}, 2.0);
    }
  // Best-fit zone: tip, fault line and the two boundaries at fault -/+ apex/2 (DESIGN section 3).
  const fs::path fit_file =
      o.fit_file.empty() ? study::velocity_fit_path(input.parent_path(), study::window_key(a, b)) : fs::path(o.fit_file);
  const FitRecord velocity_fit = study::read_case_fit(fit_file);
  const double apex_deg = velocity_fit.value(fit::kApex), fault_deg = velocity_fit.value(fit::kFaultAngle);
  if (velocity_fit.present && std::isfinite(velocity_fit.value(fit::kTipX)) && std::isfinite(apex_deg)) {
    const double fault = (std::isfinite(fault_deg) ? fault_deg : run.fault_dip_deg) / kDeg;
    const double half = 0.5 * apex_deg / kDeg, reach = 2.0 * top;
    const Eigen::Vector2d tip(velocity_fit.value(fit::kTipX), velocity_fit.value(fit::kTipY));
    auto ray = [&](double angle, const Stroke& s) {
      Eigen::Matrix2Xd line(2, 2);
      line.col(0) = tip;
      line.col(1) = tip + reach * Eigen::Vector2d(std::cos(angle), std::sin(angle));
      c.polyline(line, s);
    };
    const Stroke zone{plot::colors::red, 1.0, {}};
    ray(fault - half, zone);
    ray(fault + half, zone);
    ray(fault, Stroke{plot::colors::red, 0.75, {3, 2}});
    c.markers(tip.replicate(1, 1), 2.5, plot::colors::red);
    legend.push_back({"trishear, apex " + std::to_string(static_cast<int>(std::lround(apex_deg))) + " deg", zone, false, {}});
  }
  char title[200];
  // The shaded cells: displacement along the fault between 15 and 85 % of the window's slip.
  std::snprintf(title, sizeof title, "steps %ld-%ld, dip %.0f deg, eps_b %.3g; shaded: %.0f-%.0f %% of slip", a, b,
                run.fault_dip_deg, run.breaking_strain, 100 * (1 - measure.transition_fraction), 100 * measure.transition_fraction);
  c.title(title);
  c.axes("x [length units; 1 = 250 m]", "y [length units]");
  c.scale_bar(4.0, "1 km");
  c.legend(legend, Canvas::Place::below);
  c.finish();
  out.commit();
}

// ---- x-y charts (cairo) -------------------------------------------------------------------

struct Series {
  std::vector<double> x, y, lo, hi;  // bar from lo to hi (NaN: no bar)
  std::vector<bool> open;            // drawn open (empty: every point filled)
};

enum class Marker { disc, square, triangle, diamond };

// How a series is drawn: its marker, filled or open (white inside), colour, and a page offset
// along x [points] so that series at the same x stay apart.
struct SeriesStyle {
  Marker marker = Marker::disc;
  bool filled = true;
  Color colour = plot::colors::black;
  double offset_pt = 0;
};

double nice_step(double span, int target) {
  const double raw = span / target, mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (raw <= m * mag) return m * mag;
  return 10 * mag;
}

// A chart's plot area on the page [points] and the ranges it shows; a log x axis when log_x.
struct ChartFrame {
  double left, top, w, h;
  double x_min, x_max, y_min, y_max;
  bool log_x = false;
  [[nodiscard]] double X(double x) const {
    if (log_x) return left + std::log(x / x_min) / std::log(x_max / x_min) * w;
    return left + (x - x_min) / (x_max - x_min) * w;
  }
  [[nodiscard]] double Y(double y) const { return top + h - (y - y_min) / (y_max - y_min) * h; }
};

void set_colour(cairo_t* cr, const Color& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

// A marker centred at page (x, y): 5 points across, 0.75-point outline; open markers are white
// inside (the bar does not show through).
void draw_marker(cairo_t* cr, double x, double y, const SeriesStyle& s, bool open) {
  cairo_new_sub_path(cr);
  switch (s.marker) {
    case Marker::disc: cairo_arc(cr, x, y, 2.5, 0, 2 * std::numbers::pi); break;
    case Marker::square: cairo_rectangle(cr, x - 2.5, y - 2.5, 5, 5); break;
    case Marker::triangle:
      cairo_move_to(cr, x, y - 3.2);
      cairo_line_to(cr, x + 3, y + 2.2);
      cairo_line_to(cr, x - 3, y + 2.2);
      cairo_close_path(cr);
      break;
    case Marker::diamond:
      cairo_move_to(cr, x, y - 3.2);
      cairo_line_to(cr, x + 3.2, y);
      cairo_line_to(cr, x, y + 3.2);
      cairo_line_to(cr, x - 3.2, y);
      cairo_close_path(cr);
      break;
  }
  set_colour(cr, s.colour);
  if (s.filled && !open) {
    cairo_fill(cr);
    return;
  }
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_fill_preserve(cr);
  set_colour(cr, s.colour);
  cairo_set_line_width(cr, 0.75);
  cairo_stroke(cr);
}

// The frame, its ticks and tick labels (x: 1-2-5 per decade on a log axis), the x label below,
// the title above and the y label rotated left of the tick labels. Nothing is cut: the caller
// leaves ~40 points below, ~16 above and ~30 left.
void draw_frame(cairo_t* cr, const ChartFrame& f, const std::string& title, const std::string& x_label,
                const std::string& y_label) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 0.6);
  cairo_rectangle(cr, f.left, f.top, f.w, f.h);
  cairo_stroke(cr);
  cairo_set_font_size(cr, 8);
  cairo_text_extents_t e;
  auto label = [&](double v) {
    char t[32];
    std::snprintf(t, sizeof t, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
    return std::string(t);
  };
  auto x_tick = [&](double v) {
    cairo_move_to(cr, f.X(v), f.top + f.h);
    cairo_line_to(cr, f.X(v), f.top + f.h + 3);
    cairo_stroke(cr);
    const std::string t = label(v);
    cairo_text_extents(cr, t.c_str(), &e);
    cairo_move_to(cr, f.X(v) - e.width / 2, f.top + f.h + 12);
    cairo_show_text(cr, t.c_str());
  };
  if (f.log_x) {
    for (double decade = std::pow(10.0, std::floor(std::log10(f.x_min))); decade <= f.x_max; decade *= 10)
      for (double m : {1.0, 2.0, 5.0})
        if (m * decade >= f.x_min * (1 - 1e-9) && m * decade <= f.x_max * (1 + 1e-9)) x_tick(m * decade);
  } else {
    const double xs = nice_step(f.x_max - f.x_min, 5);
    for (double v = std::ceil(f.x_min / xs - 1e-9) * xs; v <= f.x_max + 1e-9; v += xs) x_tick(v);
  }
  const double ys = nice_step(f.y_max - f.y_min, 5);
  double widest = 0;
  for (double v = std::ceil(f.y_min / ys - 1e-9) * ys; v <= f.y_max + 1e-9; v += ys) {
    cairo_move_to(cr, f.left - 3, f.Y(v));
    cairo_line_to(cr, f.left, f.Y(v));
    cairo_stroke(cr);
    const std::string t = label(v);
    cairo_text_extents(cr, t.c_str(), &e);
    widest = std::max(widest, e.width);
    cairo_move_to(cr, f.left - 5 - e.width, f.Y(v) + 3);
    cairo_show_text(cr, t.c_str());
  }
  cairo_text_extents(cr, x_label.c_str(), &e);
  cairo_move_to(cr, f.left + f.w / 2 - e.width / 2, f.top + f.h + 24);
  cairo_show_text(cr, x_label.c_str());
  cairo_text_extents(cr, title.c_str(), &e);
  cairo_move_to(cr, f.left + f.w / 2 - e.width / 2, f.top - 6);
  cairo_show_text(cr, title.c_str());
  cairo_text_extents(cr, y_label.c_str(), &e);
  cairo_save(cr);
  cairo_move_to(cr, f.left - 5 - widest - 6, f.top + f.h / 2 + e.width / 2);
  cairo_rotate(cr, -std::numbers::pi / 2);
  cairo_show_text(cr, y_label.c_str());
  cairo_restore(cr);
}

// The points of a series with their bars (lo to hi, none where either end is NaN), clipped to the
// frame by the caller.
void draw_series(cairo_t* cr, const ChartFrame& f, const Series& s, const SeriesStyle& style) {
  for (std::size_t k = 0; k < s.x.size(); ++k) {
    const double x = f.X(s.x[k]) + style.offset_pt;
    if (std::isfinite(s.lo[k]) && std::isfinite(s.hi[k])) {
      set_colour(cr, style.colour);
      cairo_set_line_width(cr, 0.75);
      cairo_move_to(cr, x, f.Y(s.lo[k]));
      cairo_line_to(cr, x, f.Y(s.hi[k]));
      for (double end : {s.lo[k], s.hi[k]}) {
        cairo_move_to(cr, x - 2, f.Y(end));
        cairo_line_to(cr, x + 2, f.Y(end));
      }
      cairo_stroke(cr);
    }
    draw_marker(cr, x, f.Y(s.y[k]), style, k < s.open.size() && s.open[k]);
  }
}

// One legend entry: its symbol centred 3 points above the text's baseline at x + 4, the text
// from x + 12.
struct LegendItem {
  enum class Kind { marker, band, dashed_line, text } kind = Kind::marker;
  SeriesStyle style;  // marker: the series' look; band and line: the colour; text: no symbol
  std::string text;
};

void draw_legend_item(cairo_t* cr, double x, double baseline, const LegendItem& item) {
  const double cy = baseline - 3;
  switch (item.kind) {
    case LegendItem::Kind::marker: draw_marker(cr, x + 4, cy, item.style, false); break;
    case LegendItem::Kind::band:
      set_colour(cr, item.style.colour);
      cairo_rectangle(cr, x - 1, cy - 3, 10, 6);
      cairo_fill(cr);
      break;
    case LegendItem::Kind::dashed_line: {
      const double dash[] = {3, 2};
      set_colour(cr, item.style.colour);
      cairo_set_line_width(cr, 0.9);
      cairo_set_dash(cr, dash, 2, 0);
      cairo_move_to(cr, x - 1, cy);
      cairo_line_to(cr, x + 9, cy);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
      break;
    }
    case LegendItem::Kind::text: break;
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_move_to(cr, x + 12, baseline);
  cairo_show_text(cr, item.text.c_str());
}

// Draws a chart page of width x height points with `draw` and writes it to `output` (PNG at 300
// dpi, SVG or PDF by extension), atomically.
void write_chart(const fs::path& output, double width, double height, const std::function<void(cairo_t*)>& draw) {
  const plot::Format format = Canvas::format_for(output, "-o");
  AtomicOutput out(output, "-o");
  const double scale = format == plot::Format::png ? 300.0 / 72.0 : 1.0;  // PNG at 300 dpi
  cairo_surface_t* surface = nullptr;
  switch (format) {
    case plot::Format::png:
      surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, static_cast<int>(width * scale), static_cast<int>(height * scale));
      break;
    case plot::Format::svg: surface = cairo_svg_surface_create(out.temp_path().c_str(), width, height); break;
    case plot::Format::pdf: surface = cairo_pdf_surface_create(out.temp_path().c_str(), width, height); break;
  }
  std::unique_ptr<cairo_t, void (*)(cairo_t*)> cr(cairo_create(surface), cairo_destroy);
  cairo_scale(cr.get(), scale, scale);
  cairo_set_source_rgb(cr.get(), 1, 1, 1);
  cairo_paint(cr.get());
  cairo_select_font_face(cr.get(), "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr.get(), 8);
  draw(cr.get());
  cr.reset();
  cairo_status_t status = cairo_surface_status(surface);
  if (status == CAIRO_STATUS_SUCCESS) {
    if (format == plot::Format::png) status = cairo_surface_write_to_png(surface, out.temp_path().c_str());
    else {
      cairo_surface_finish(surface);
      status = cairo_surface_status(surface);
    }
  }
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error("cairo: cannot write " + output.string() + ": " + cairo_status_to_string(status));
  out.commit();
}

struct PsPanel {
  std::string title, x_label;
  double x_min, x_max;
  Series fitted, tracked, front;
};

// The p/s styles: fitted p/s as circles (filled; open when a packing's fit sits on a bound),
// tracked-tip p/s as open squares, front p/s as open triangles, side by side (page offsets) so
// their bars stay apart.
const SeriesStyle kFittedStyle{Marker::disc, true, plot::colors::black, 0};
const SeriesStyle kTrackedStyle{Marker::square, false, plot::colors::blue, -5};
const SeriesStyle kFrontStyle{Marker::triangle, false, Color{0.80, 0.20, 0.10, 1}, 5};

void draw_ps_panel(cairo_t* cr, const PsPanel& p, double left, double top, double w, double h, double y_max) {
  const ChartFrame f{left, top, w, h, p.x_min, p.x_max, 0, y_max};
  draw_frame(cr, f, p.title, p.x_label, "p/s");
  // Clipped to the panel (a bar may reach below p/s = 0).
  cairo_save(cr);
  cairo_rectangle(cr, left, top, w, h);
  cairo_clip(cr);
  draw_series(cr, f, p.fitted, kFittedStyle);
  draw_series(cr, f, p.tracked, kTrackedStyle);
  draw_series(cr, f, p.front, kFrontStyle);
  cairo_restore(cr);
}

// p/s against breaking strain (cases at 45 deg) and against dip (cases at 0.05), for a sweep
// folder; a panel with fewer than one case is drawn empty with its axes. Each case is the
// ensemble of its packings (study::measure_ensembles, seeds grouped as packings): a point is the
// mean over the packings, its bar +- one sd; with one packing the history fit's p/s-profile range
// (the fitted p/s) and no bar (tracked tip, front).
void plot_sweep_folder(const fs::path& dir, const fs::path& output) {
  const std::vector<study::CaseEnsemble> cases =
      study::measure_ensembles(dir, study::group_seeds(dir, study::folder_case_runs(dir)), study::MeasureOptions{});
  if (std::none_of(cases.begin(), cases.end(), [](const study::CaseEnsemble& e) { return !e.runs.empty(); }))
    throw input_error("input", dir.string(), "no finished case in this sweep folder");
  PsPanel strength{"dip 45 deg", "breaking strain", 0, 0.11, {}, {}, {}};
  PsPanel dip{"breaking strain 0.05", "basement fault dip [deg]", 20, 90, {}, {}, {}};
  double y_max = 3.5;
  // Appends the ensemble of `value` over the runs at x; false when no run measured it.
  auto add = [&y_max](Series& series, double x, const study::CaseEnsemble& e, const std::function<double(const study::CaseMeasures&)>& value,
                      std::pair<double, double> single_range) {
    std::vector<double> v;
    for (const study::CaseMeasures& m : e.runs) v.push_back(value(m));
    const study::Stats st = study::stats_of(v);
    if (st.n == 0) return false;
    const bool spread = st.n >= 2;
    series.x.push_back(x);
    series.y.push_back(st.mean);
    series.lo.push_back(spread ? st.mean - st.sd : std::min(single_range.first, st.mean));
    series.hi.push_back(spread ? st.mean + st.sd : std::max(single_range.second, st.mean));
    y_max = std::max(y_max, 1.1 * std::max(st.mean, std::isfinite(series.hi.back()) ? series.hi.back() : 0.0));
    return true;
  };
  for (const study::CaseEnsemble& e : cases) {
    if (e.runs.empty()) continue;
    const study::CaseMeasures& first = e.runs.front();
    for (auto [panel, x, on] : {std::tuple{&strength, first.breaking_strain, std::abs(first.dip_deg - 45) < 1e-9},
                                std::tuple{&dip, first.dip_deg, std::abs(first.breaking_strain - 0.05) < 1e-9}}) {
      if (!on) continue;
      // The history fit (every frame) where the case has one; else the last-frame fit. One frame
      // alone trades p/s against the tip (docs/fit.md).
      const bool history = std::any_of(e.runs.begin(), e.runs.end(), [](const study::CaseMeasures& m) { return std::isfinite(m.history.value(fit::kPs)); });
      const auto record = [history](const study::CaseMeasures& m) -> const FitRecord& { return history ? m.history : m.fit; };
      const FitRecord& one = record(first);
      const std::pair<double, double> single =
          history ? study::ps_profile_range(one)
                  : std::pair<double, double>{one.value(fit::kPs) - one.sigma(fit::kPs), one.value(fit::kPs) + one.sigma(fit::kPs)};
      if (add(panel->fitted, x, e, [&](const study::CaseMeasures& m) { return record(m).value(fit::kPs); }, single))
        panel->fitted.open.push_back(std::any_of(e.runs.begin(), e.runs.end(), [&](const study::CaseMeasures& m) { return !record(m).at_bound.empty(); }));
      add(panel->tracked, x, e, [](const study::CaseMeasures& m) { return m.measured_ps; }, {NAN, NAN});
      add(panel->front, x, e, [](const study::CaseMeasures& m) { return m.front_ps; }, {NAN, NAN});
    }
  }
  y_max = std::min(y_max, 20.0);
  const double pw = 200, ph = 150, ml = 40, mt = 22, gap = 40, mb = 70;
  write_chart(output, ml + pw + gap + pw + 12, mt + ph + mb, [&](cairo_t* cr) {
    draw_ps_panel(cr, strength, ml, mt, pw, ph, y_max);
    draw_ps_panel(cr, dip, ml + pw + gap, mt, pw, ph, y_max);
    // Legend under the panels.
    const double ly = mt + ph + 44;
    SeriesStyle open_fit = kFittedStyle;
    open_fit.filled = false;
    draw_legend_item(cr, ml, ly, {LegendItem::Kind::marker, kFittedStyle, "trishear fit, all frames; bars: +-1 sd over packings"});
    draw_legend_item(cr, ml, ly + 12, {LegendItem::Kind::marker, open_fit, "(1 packing: p/s profile within 1 %); open: on a bound"});
    draw_legend_item(cr, ml + pw + gap, ly, {LegendItem::Kind::marker, kTrackedStyle, "tracked DEM fault tip"});
    draw_legend_item(cr, ml + pw + gap, ly + 12, {LegendItem::Kind::marker, kFrontStyle, "broken-bond fault front"});
  });
}

// ---- calibration figure --------------------------------------------------------------------

// The physics settings of a run (key -> TOML value text) as `tridem simulate --config case.toml`
// resolves them (every key, defaults included), without its seed.
std::map<std::string, std::string> run_settings(const fs::path& run_dir) {
  const fs::path file = run_dir / "case.toml";
  std::ifstream in(file);
  if (!in) throw input_error("input", run_dir.string(), "no readable case.toml in this case directory");
  std::ostringstream text;
  text << in.rdbuf();
  const toml::table resolved =
      parse_toml_text(resolved_config_toml(resolve_simulate_config(text.str(), file.string()), true), file.string());
  std::map<std::string, std::string> settings;
  for (const auto& [key, value] : resolved) settings[std::string(key.str())] = toml_text(value);
  settings.erase("seed");
  return settings;
}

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
  return text.size() >= 2 && text.front() == '"' && text.back() == '"' ? text.substr(1, text.size() - 2) : text;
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
      {Marker::disc, true, plot::colors::black, 0},         {Marker::square, true, plot::colors::blue, 0},
      {Marker::triangle, true, Color{0.80, 0.20, 0.10, 1}, 0}, {Marker::diamond, true, plot::colors::green, 0},
      {Marker::disc, true, plot::colors::orange, 0},        {Marker::square, true, plot::colors::grey, 0}};
  return styles;
}

const Color kTargetBand{0.95, 0.60, 0.15, 0.25};
const Color kTargetLine{0.80, 0.10, 0.10, 1};

}  // namespace

Calibration calibration_cases(const fs::path& dir, const std::string& x_key) {
  if (x_key.empty())
    throw input_error("--x", "\"\"", "--figure calibration needs the simulate key the cases differ in (e.g. --x gravity)");
  std::string key = x_key;
  std::replace(key.begin(), key.end(), '_', '-');
  const std::vector<study::CaseRuns> groups = study::group_seeds(dir, study::folder_case_runs(dir));
  if (groups.empty()) throw input_error("input", dir.string(), "no case in this sweep folder");
  std::vector<std::map<std::string, std::string>> settings;
  for (const study::CaseRuns& g : groups) settings.push_back(run_settings(dir / g.runs.front()));
  if (settings.front().count(key) == 0)
    throw input_error("--x", x_key, "not a tridem simulate key that changes results (tridem simulate --help lists them)");
  std::vector<std::string> differing;
  for (const auto& [k, value] : settings.front())
    if (std::any_of(settings.begin(), settings.end(), [&](const auto& s) { return s.at(k) != value; })) differing.push_back(k);
  if (std::find(differing.begin(), differing.end(), key) == differing.end())
    throw input_error("--x", x_key, "every case of " + dir.string() + " has " + key + " = " + settings.front().at(key) +
                                        "; the x axis needs a key whose value differs between the cases (" +
                                        (differing.empty() ? "no key differs" : "they differ in " + joined(differing)) + ")");
  std::erase(differing, key);
  if (differing.size() > 1)
    throw input_error("--x", x_key, "the cases differ in " + joined(differing) + " besides " + key +
                                        "; the figure draws one series per value of one more key at most");
  Calibration c;
  c.x_key = key;
  c.series_key = differing.empty() ? "" : differing.front();
  auto shared = [&](const std::string& k) {
    const bool same = std::all_of(settings.begin(), settings.end(), [&](const auto& s) { return s.at(k) == settings.front().at(k); });
    return same ? toml_number(settings.front().at(k)) : NAN;
  };
  c.dip_deg = shared("dip");
  c.cover_thickness = shared("cover-thickness");
  std::vector<std::string> series_order;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    CalibrationCase one{groups[g], toml_number(settings[g].at(key)),
                        c.series_key.empty() ? "" : settings[g].at(c.series_key), {}};
    if (!std::isfinite(one.x))
      throw input_error("--x", x_key, "must be a number in every case (case " + groups[g].name + ": " + key + " = " +
                                          settings[g].at(key) + ")");
    if (std::find(series_order.begin(), series_order.end(), one.series) == series_order.end()) series_order.push_back(one.series);
    c.cases.push_back(std::move(one));
  }
  auto rank = [&](const CalibrationCase& k) { return std::find(series_order.begin(), series_order.end(), k.series) - series_order.begin(); };
  std::stable_sort(c.cases.begin(), c.cases.end(), [&](const CalibrationCase& a, const CalibrationCase& b) {
    return rank(a) != rank(b) ? rank(a) < rank(b) : a.x < b.x;
  });
  return c;
}

void measure_calibration(const fs::path& dir, Calibration& c) {
  std::vector<study::CaseRuns> runs;
  for (const CalibrationCase& k : c.cases) runs.push_back(k.runs);
  std::vector<study::CaseEnsemble> ensembles = study::measure_ensembles(dir, runs, study::MeasureOptions{});
  for (std::size_t k = 0; k < c.cases.size(); ++k) c.cases[k].ensemble = std::move(ensembles[k]);
}

// Five panels against the x key's value: (a) forelimb mean dip with the paper's 25 +- 5 deg
// (statement S4, Fig. 4d), (b) the fault in the cover (corner -> tracked tip, filled; the front
// cluster's main fault, open) with the basement dip, (c) zone width, (d) the fraction of packings
// whose front breached the cover, (e) the footwall's cover level with the cover thickness. A
// point is the mean over a case's packings, its bar +- one sd (none with one packing); one
// series per value of the series key. Log x axis when the values span more than a factor 4.
void plot_calibration(const Calibration& c, const std::string& input, const fs::path& output) {
  if (std::none_of(c.cases.begin(), c.cases.end(), [](const CalibrationCase& k) { return !k.ensemble.runs.empty(); }))
    throw input_error("input", input, "no finished case in this sweep folder");
  std::vector<std::string> series_values;
  double x_lo = INFINITY, x_hi = -INFINITY;
  for (const CalibrationCase& k : c.cases) {
    if (std::find(series_values.begin(), series_values.end(), k.series) == series_values.end()) series_values.push_back(k.series);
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
  const std::string x_label = c.x_key + (unit.empty() ? "" : " [" + unit + "]") + (log_x ? " (log scale)" : "");
  const std::vector<CalibrationPanel> panels = {
      {"(a) forelimb mean dip", "dip [deg]", {"forelimb_dip_deg"}, 20, 30, NAN, NAN, NAN},
      {"(b) fault angle in the cover", "angle from horizontal [deg]", {"fault_angle_in_cover_deg", "front_cluster_angle_deg"},
       NAN, NAN, c.dip_deg, NAN, NAN},
      {"(c) deformation zone width", "width [km]", {"zone_width_km"}, NAN, NAN, NAN, NAN, NAN},
      {"(d) front breached the cover", "fraction of packings", {"front_breached"}, NAN, NAN, NAN, -0.05, 1.05},
      {"(e) cover level, footwall", "level [length units]", {"footwall_level"}, NAN, NAN, c.cover_thickness, NAN, NAN}};
  const std::vector<SeriesStyle>& styles = series_styles();
  // Legend under the panels, two columns: the series (when there are several), then what (b)'s
  // open markers, the band and the lines mean.
  std::vector<LegendItem> legend;
  if (!c.series_key.empty())
    for (std::size_t s = 0; s < series_values.size(); ++s)
      legend.push_back({LegendItem::Kind::marker, styles[s % styles.size()], c.series_key + " = " + shown_value(series_values[s])});
  if (legend.size() % 2 == 1) legend.push_back({LegendItem::Kind::text, {}, ""});
  legend.push_back({LegendItem::Kind::marker, {Marker::disc, false, plot::colors::black, 0},
                    "(b) open: front cluster main fault; filled: corner to tip"});
  legend.push_back({LegendItem::Kind::band, {Marker::disc, true, kTargetBand, 0}, "(a) paper's forelimb dip, 25 +- 5 deg (Fig. 4d)"});
  legend.push_back({LegendItem::Kind::dashed_line, {Marker::disc, true, kTargetLine, 0}, "(b) basement dip, (e) cover thickness"});
  legend.push_back({LegendItem::Kind::text, {}, "points: mean over packings, bars +- 1 sd"});
  const std::size_t columns = 3, legend_columns = 2;
  const double pw = 165, ph = 120, ml = 50, mt = 22, col_gap = 62, row_gap = 62, mr = 14;
  const double width = ml + static_cast<double>(columns) * pw + static_cast<double>(columns - 1) * col_gap + mr;
  const double legend_top = mt + 2 * ph + row_gap + 46;
  const auto legend_rows = static_cast<double>((legend.size() + legend_columns - 1) / legend_columns);
  const double height = legend_top + legend_rows * 12 + 6;
  write_chart(output, width, height, [&](cairo_t* cr) {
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
      cairo_save(cr);
      cairo_rectangle(cr, left, top, pw, ph);
      cairo_clip(cr);
      if (std::isfinite(panel.band_lo)) {
        set_colour(cr, kTargetBand);
        cairo_rectangle(cr, left, f.Y(panel.band_hi), pw, f.Y(panel.band_lo) - f.Y(panel.band_hi));
        cairo_fill(cr);
      }
      if (std::isfinite(panel.target)) {
        const double dash[] = {3, 2};
        set_colour(cr, kTargetLine);
        cairo_set_line_width(cr, 0.9);
        cairo_set_dash(cr, dash, 2, 0);
        cairo_move_to(cr, left, f.Y(panel.target));
        cairo_line_to(cr, left + pw, f.Y(panel.target));
        cairo_stroke(cr);
        cairo_set_dash(cr, nullptr, 0, 0);
      }
      for (const auto& [series, style] : drawn) draw_series(cr, f, series, style);
      cairo_restore(cr);
      draw_frame(cr, f, panel.title, x_label, panel.y_label);
    }
    const double column_width = (width - ml - mr) / static_cast<double>(legend_columns);
    for (std::size_t i = 0; i < legend.size(); ++i)
      draw_legend_item(cr, ml + static_cast<double>(i % legend_columns) * column_width,
                       legend_top + static_cast<double>(i / legend_columns) * 12, legend[i]);
  });
}

void add_study_plot_options(CLI::App& cmd, StudyPlotOptions& o) {
  cmd.add_option("--figure", o.figure, "run file: frames (four frames stacked) or vectors (a displacement window); "
                                       "a sweep folder: p/s charts, or calibration (measures against --x)")
      ->check(CLI::IsMember({"auto", "frames", "vectors", "calibration"}))
      ->capture_default_str();
  cmd.add_option("--x", o.x_key, "calibration: the simulate key on the x axis (e.g. gravity); the cases may differ "
                                 "in one more key, drawn as one series per value");
  cmd.add_option("--window", o.window, "vectors: displacement window a_b (default: the first stored)");
  cmd.add_option("--exaggeration", o.exaggeration, "vectors: displacement drawn this many times its length")
      ->capture_default_str();
  cmd.add_option("--grid", o.grid, "vectors: averaging cell [length]")->capture_default_str();
  cmd.add_option("--fit", o.fit_file, "vectors: velocity fit JSON (default: fit-velocity-<a_b>.json beside the run)");
}

bool plot_study(const StudyPlotOptions& o, const fs::path& input, const fs::path& output) {
  std::error_code ec;
  if (o.figure == "calibration") {
    if (!fs::is_directory(input, ec)) throw input_error("input", input.string(), "--figure calibration needs a sweep folder");
    if (output.empty()) throw input_error("-o", "\"\"", "an output figure (.png, .svg or .pdf) is required");
    (void)Canvas::format_for(output, "-o");
    Calibration calibration = calibration_cases(input, o.x_key);
    measure_calibration(input, calibration);
    plot_calibration(calibration, input.string(), output);
    return true;
  }
  if (!o.x_key.empty()) throw input_error("--x", o.x_key, "only with --figure calibration");
  if (fs::is_directory(input, ec)) {
    if (output.empty()) throw input_error("-o", "\"\"", "an output figure (.png, .svg or .pdf) is required");
    plot_sweep_folder(input, output);
    return true;
  }
  if (o.figure == "auto") return false;
  if (output.empty()) throw input_error("-o", "\"\"", "an output figure (.png, .svg or .pdf) is required");
  if (!is_run_file(input)) throw input_error("input", input.string(), "--figure " + o.figure + " needs a DEM run file");
  const RunData run = read_run_file(input, "input");
  if (o.figure == "frames") plot_frames(run, output);
  else plot_vectors(run, input, o, output);
  return true;
}

}  // namespace tridem::app
