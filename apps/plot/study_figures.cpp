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

// Paper figs 4-10: the last four stored frames, stacked top to bottom in step order.
void plot_frames(const RunData& run, const fs::path& output) {
  if (run.frames.empty()) throw input_error("input", "run file", "has no frames to draw");
  std::vector<const RunFrame*> frames;
  for (const auto& [step, f] : run.frames) frames.push_back(&f);
  if (frames.size() > 4) frames.erase(frames.begin(), frames.end() - 4);
  const double depth = 6.0;  // basement shown below the cover [length]
  const double height = cover_top(run) + 4.0, gap = 4.0, pitch = height + depth + gap;
  const auto n = static_cast<double>(frames.size());
  const plot::Box box{0, run.width, -depth - (n - 1) * pitch, height};
  AtomicOutput out(output, "-o");
  plot::Layout layout;
  layout.plot_width_pt = 330;
  layout.max_plot_height_pt = 2000;
  Canvas c(out.temp_path(), Canvas::format_for(output, "-o"), box, layout);
  const std::vector<Color> palette = {dem_palette::bed_light, dem_palette::bed_dark, dem_palette::welded};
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
  // The key is in the title: a boxed legend would hide part of the top panel's cover.
  std::snprintf(title, sizeof title, "dip %.0f deg, breaking strain %.3g, %ld discs (red: broken bonds; dark grey: welded)",
                run.fault_dip_deg, run.breaking_strain, static_cast<long>(run.particles));
  c.title(title);
  c.axes("x [length units; 1 = 250 m]", "y [length units], panels offset");
  c.scale_bar(4.0, "1 km");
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
  const plot::Box box{0, run.width, -4.0, top};
  AtomicOutput out(output, "-o");
  plot::Layout layout;
  layout.plot_width_pt = 330;
  Canvas c(out.temp_path(), Canvas::format_for(output, "-o"), box, layout);
  const RunFrame& f = start->second;
  if (f.footwall_outline.cols() > 2) c.polygon(f.footwall_outline, dem_palette::footwall);
  if (f.hanging_wall_outline.cols() > 2) c.polygon(f.hanging_wall_outline, dem_palette::hanging_wall);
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
  std::vector<Canvas::LegendEntry> legend = {{"displacement x " + std::to_string(static_cast<int>(o.exaggeration)), Stroke{}, false, {}}};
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
    legend.push_back({"best-fit trishear zone (apex " + std::to_string(static_cast<int>(std::lround(apex_deg))) + " deg)", zone, false, {}});
  }
  char title[200];
  std::snprintf(title, sizeof title, "displacement %ld-%ld, dip %.0f deg, breaking strain %.3g", a, b, run.fault_dip_deg,
                run.breaking_strain);
  c.title(title);
  c.axes("x [length units; 1 = 250 m]", "y [length units]");
  c.scale_bar(4.0, "1 km");
  c.legend(legend);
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
  // Data: fitted p/s as circles with bars (filled; open when the fit sits on a bound), tracked-tip
  // p/s as open squares, clipped to the panel (a bar may reach below p/s = 0).
  cairo_save(cr);
  cairo_rectangle(cr, left, top, w, h);
  cairo_clip(cr);
  for (std::size_t k = 0; k < p.fitted.x.size(); ++k) {
    const double x = X(p.fitted.x[k]), y = Y(p.fitted.y[k]);
    cairo_set_line_width(cr, 0.75);
    if (std::isfinite(p.fitted.lo[k]) && std::isfinite(p.fitted.hi[k])) {
      cairo_move_to(cr, x, Y(p.fitted.lo[k]));
      cairo_line_to(cr, x, Y(p.fitted.hi[k]));
      for (double end : {p.fitted.lo[k], p.fitted.hi[k]}) {
        cairo_move_to(cr, x - 2, Y(end));
        cairo_line_to(cr, x + 2, Y(end));
      }
      cairo_stroke(cr);
    }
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
    cairo_rectangle(cr, X(p.tracked.x[k]) - 2.5, Y(p.tracked.y[k]) - 2.5, 5, 5);
    cairo_stroke(cr);
  }
  cairo_set_source_rgb(cr, 0.80, 0.20, 0.10);
  for (std::size_t k = 0; k < p.front.x.size(); ++k) triangle(cr, X(p.front.x[k]), Y(p.front.y[k]));
  cairo_restore(cr);
}

// p/s against breaking strain (cases at 45 deg) and against dip (cases at 0.05), for a sweep
// folder; a panel with fewer than one case is drawn empty with its axes.
void plot_sweep_folder(const fs::path& dir, const fs::path& output) {
  const std::vector<study::CaseMeasures> rows = study::measure_folder(dir, {}, study::MeasureOptions{});
  if (rows.empty()) throw input_error("input", dir.string(), "no finished case in this sweep folder");
  Panel strength{"dip 45 deg", "breaking strain", 0, 0.11, {}, {}};
  Panel dip{"breaking strain 0.05", "basement fault dip [deg]", 20, 90, {}, {}};
  double y_max = 3.5;
  for (const study::CaseMeasures& m : rows) {
    for (auto [panel, x, on] : {std::tuple{&strength, m.breaking_strain, std::abs(m.dip_deg - 45) < 1e-9},
                                std::tuple{&dip, m.dip_deg, std::abs(m.breaking_strain - 0.05) < 1e-9}}) {
      if (!on) continue;
      // The history fit (every frame) with its p/s-profile range; else the last-frame fit with
      // one sigma. One frame alone trades p/s against the tip (docs/fit.md).
      const bool history = std::isfinite(m.history.value(fit::kPs));
      const FitRecord& f = history ? m.history : m.fit;
      const double ps = f.value(fit::kPs);
      if (std::isfinite(ps)) {
        auto [lo, hi] = history ? study::ps_profile_range(f) : std::pair<double, double>{ps - f.sigma(fit::kPs), ps + f.sigma(fit::kPs)};
        if (history && std::isfinite(lo)) {  // the bar always spans the best fit itself
          lo = std::min(lo, ps);
          hi = std::max(hi, ps);
        }
        panel->fitted.x.push_back(x);
        panel->fitted.y.push_back(ps);
        panel->fitted.lo.push_back(lo);
        panel->fitted.hi.push_back(hi);
        panel->fitted.open.push_back(!f.at_bound.empty());
        y_max = std::max(y_max, 1.1 * std::max(ps, std::isfinite(hi) ? hi : 0.0));
      }
      if (std::isfinite(m.measured_ps)) {
        panel->tracked.x.push_back(x);
        panel->tracked.y.push_back(m.measured_ps);
        y_max = std::max(y_max, 1.1 * m.measured_ps);
      }
      if (std::isfinite(m.front_ps)) {
        panel->front.x.push_back(x);
        panel->front.y.push_back(m.front_ps);
        y_max = std::max(y_max, 1.1 * m.front_ps);
      }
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
  cairo_show_text(cr.get(), "trishear fit, all frames; bar: p/s profile within 1 %");
  cairo_new_sub_path(cr.get());
  cairo_arc(cr.get(), ml + 4, ly + 9, 2.5, 0, 2 * std::numbers::pi);
  cairo_set_line_width(cr.get(), 0.75);
  cairo_stroke(cr.get());
  cairo_move_to(cr.get(), ml + 12, ly + 12);
  cairo_show_text(cr.get(), "open: a fitted parameter on its bound");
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
