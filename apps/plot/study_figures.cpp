// Study figures (see study_figures.hpp). Frames and vectors are drawn on plot::Canvas (equal
// scales, no vertical exaggeration); the p/s charts are x-y charts drawn with cairo directly.
#include "plot/study_figures.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "dem/observers.hpp"
#include "io/run_file.hpp"
#include "plot/canvas.hpp"
#include "plot/dem_frame.hpp"
#include "study/cases.hpp"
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
  std::vector<bool> open;            // drawn open: the fit has a parameter on a bound
};

struct Panel {
  std::string title, x_label;
  double x_min, x_max;
  Series fitted, tracked, front;
};

double nice_step(double span, int target) {
  const double raw = span / target, mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (raw <= m * mag) return m * mag;
  return 10 * mag;
}

// Open upward triangle marker centred at (x, y) [points].
void triangle(cairo_t* cr, double x, double y) {
  cairo_move_to(cr, x, y - 3.2);
  cairo_line_to(cr, x + 3, y + 2.2);
  cairo_line_to(cr, x - 3, y + 2.2);
  cairo_close_path(cr);
  cairo_stroke(cr);
}

void draw_panel(cairo_t* cr, const Panel& p, double left, double top, double w, double h, double y_max) {
  auto X = [&](double x) { return left + (x - p.x_min) / (p.x_max - p.x_min) * w; };
  auto Y = [&](double y) { return top + h - y / y_max * h; };
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 0.6);
  cairo_rectangle(cr, left, top, w, h);
  cairo_stroke(cr);
  cairo_set_font_size(cr, 8);
  cairo_text_extents_t e;
  const double xs = nice_step(p.x_max - p.x_min, 5);
  for (double v = std::ceil(p.x_min / xs - 1e-9) * xs; v <= p.x_max + 1e-9; v += xs) {
    cairo_move_to(cr, X(v), top + h);
    cairo_line_to(cr, X(v), top + h + 3);
    cairo_stroke(cr);
    char t[32];
    std::snprintf(t, sizeof t, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
    cairo_text_extents(cr, t, &e);
    cairo_move_to(cr, X(v) - e.width / 2, top + h + 12);
    cairo_show_text(cr, t);
  }
  const double ys = nice_step(y_max, 5);
  for (double v = 0; v <= y_max + 1e-9; v += ys) {
    cairo_move_to(cr, left - 3, Y(v));
    cairo_line_to(cr, left, Y(v));
    cairo_stroke(cr);
    char t[32];
    std::snprintf(t, sizeof t, "%g", v);
    cairo_text_extents(cr, t, &e);
    cairo_move_to(cr, left - 5 - e.width, Y(v) + 3);
    cairo_show_text(cr, t);
  }
  cairo_text_extents(cr, p.x_label.c_str(), &e);
  cairo_move_to(cr, left + w / 2 - e.width / 2, top + h + 24);
  cairo_show_text(cr, p.x_label.c_str());
  cairo_text_extents(cr, p.title.c_str(), &e);
  cairo_move_to(cr, left + w / 2 - e.width / 2, top - 6);
  cairo_show_text(cr, p.title.c_str());
  cairo_save(cr);
  cairo_move_to(cr, left - 24, top + h / 2 + 10);
  cairo_rotate(cr, -std::numbers::pi / 2);
  cairo_show_text(cr, "p/s");
  cairo_restore(cr);
  // Data: fitted p/s as circles (filled; open when a packing's fit sits on a bound), tracked-tip p/s as
  // open squares, front p/s as open triangles, each with its bar, clipped to the panel (a bar may
  // reach below p/s = 0).
  cairo_save(cr);
  cairo_rectangle(cr, left, top, w, h);
  cairo_clip(cr);
  // An error bar from lo to hi at page x (none where either end is NaN).
  auto bar = [&](double x, double lo, double hi) {
    if (!std::isfinite(lo) || !std::isfinite(hi)) return;
    cairo_set_line_width(cr, 0.75);
    cairo_move_to(cr, x, Y(lo));
    cairo_line_to(cr, x, Y(hi));
    for (double end : {lo, hi}) {
      cairo_move_to(cr, x - 2, Y(end));
      cairo_line_to(cr, x + 2, Y(end));
    }
    cairo_stroke(cr);
  };
  // The three estimates of a case side by side (page offsets), so their bars stay apart.
  constexpr double kTrackedOffset = -5, kFrontOffset = 5;
  for (std::size_t k = 0; k < p.fitted.x.size(); ++k) {
    const double x = X(p.fitted.x[k]), y = Y(p.fitted.y[k]);
    bar(x, p.fitted.lo[k], p.fitted.hi[k]);
    cairo_new_sub_path(cr);
    cairo_arc(cr, x, y, 2.5, 0, 2 * std::numbers::pi);
    if (p.fitted.open[k]) {
      cairo_set_source_rgb(cr, 1, 1, 1);
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_stroke(cr);
    } else {
      cairo_fill(cr);
    }
  }
  cairo_set_source_rgb(cr, 0.12, 0.30, 0.70);
  for (std::size_t k = 0; k < p.tracked.x.size(); ++k) {
    const double x = X(p.tracked.x[k]) + kTrackedOffset;
    bar(x, p.tracked.lo[k], p.tracked.hi[k]);
    cairo_rectangle(cr, x - 2.5, Y(p.tracked.y[k]) - 2.5, 5, 5);
    cairo_stroke(cr);
  }
  cairo_set_source_rgb(cr, 0.80, 0.20, 0.10);
  for (std::size_t k = 0; k < p.front.x.size(); ++k) {
    const double x = X(p.front.x[k]) + kFrontOffset;
    bar(x, p.front.lo[k], p.front.hi[k]);
    triangle(cr, x, Y(p.front.y[k]));
  }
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
  Panel strength{"dip 45 deg", "breaking strain", 0, 0.11, {}, {}, {}};
  Panel dip{"breaking strain 0.05", "basement fault dip [deg]", 20, 90, {}, {}, {}};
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
  const double width = ml + pw + gap + pw + 12, height = mt + ph + mb;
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
  draw_panel(cr.get(), strength, ml, mt, pw, ph, y_max);
  draw_panel(cr.get(), dip, ml + pw + gap, mt, pw, ph, y_max);
  // Legend under the panels.
  cairo_set_source_rgb(cr.get(), 0, 0, 0);
  const double ly = mt + ph + 44;
  cairo_arc(cr.get(), ml + 4, ly - 3, 2.5, 0, 2 * std::numbers::pi);
  cairo_fill(cr.get());
  cairo_move_to(cr.get(), ml + 12, ly);
  cairo_show_text(cr.get(), "trishear fit, all frames; bars: +-1 sd over packings");
  cairo_new_sub_path(cr.get());
  cairo_arc(cr.get(), ml + 4, ly + 9, 2.5, 0, 2 * std::numbers::pi);
  cairo_set_line_width(cr.get(), 0.75);
  cairo_stroke(cr.get());
  cairo_move_to(cr.get(), ml + 12, ly + 12);
  cairo_show_text(cr.get(), "(1 packing: p/s profile within 1 %); open: on a bound");
  cairo_set_source_rgb(cr.get(), 0.12, 0.30, 0.70);
  cairo_rectangle(cr.get(), ml + pw + gap + 1.5, ly - 5.5, 5, 5);
  cairo_stroke(cr.get());
  cairo_set_source_rgb(cr.get(), 0, 0, 0);
  cairo_move_to(cr.get(), ml + pw + gap + 12, ly);
  cairo_show_text(cr.get(), "tracked DEM fault tip");
  cairo_set_source_rgb(cr.get(), 0.80, 0.20, 0.10);
  cairo_set_line_width(cr.get(), 0.75);
  triangle(cr.get(), ml + pw + gap + 4, ly + 9);
  cairo_set_source_rgb(cr.get(), 0, 0, 0);
  cairo_move_to(cr.get(), ml + pw + gap + 12, ly + 12);
  cairo_show_text(cr.get(), "broken-bond fault front");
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

}  // namespace

void add_study_plot_options(CLI::App& cmd, StudyPlotOptions& o) {
  cmd.add_option("--figure", o.figure, "run file: frames (four frames stacked) or vectors (a displacement window); "
                                       "a sweep folder: p/s charts")
      ->check(CLI::IsMember({"auto", "frames", "vectors"}))
      ->capture_default_str();
  cmd.add_option("--window", o.window, "vectors: displacement window a_b (default: the first stored)");
  cmd.add_option("--exaggeration", o.exaggeration, "vectors: displacement drawn this many times its length")
      ->capture_default_str();
  cmd.add_option("--grid", o.grid, "vectors: averaging cell [length]")->capture_default_str();
  cmd.add_option("--fit", o.fit_file, "vectors: velocity fit JSON (default: fit-velocity-<a_b>.json beside the run)");
}

bool plot_study(const StudyPlotOptions& o, const fs::path& input, const fs::path& output) {
  std::error_code ec;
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
