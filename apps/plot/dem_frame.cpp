#include "plot/dem_frame.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <memory>
#include <sstream>

#include "common/atomic_file.hpp"
#include "common/errors.hpp"

namespace tridem::app {

namespace {

constexpr double kMetresPerUnit = 250.0;  // Finch et al. (2003)

struct Rgb {
  double r, g, b;
};
// Two alternating bed colours (the paper's idiom), welded discs and basement in greys.
constexpr Rgb kBedLight{0.95, 0.80, 0.45};
constexpr Rgb kBedDark{0.30, 0.50, 0.75};
constexpr Rgb kWelded{0.45, 0.45, 0.45};
constexpr Rgb kHangingWall{0.66, 0.66, 0.66};
constexpr Rgb kFootwall{0.76, 0.76, 0.76};
constexpr Rgb kInk{0.08, 0.08, 0.08};
constexpr Rgb kCrack{0.75, 0.05, 0.05};

void set(cairo_t* cr, Rgb c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

enum class Format { png, svg, pdf };

Format format_of(const std::filesystem::path& output) {
  std::string ext = output.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".png") return Format::png;
  if (ext == ".svg") return Format::svg;
  if (ext == ".pdf") return Format::pdf;
  throw input_error("-o", output.string(), "the figure format comes from the extension: .png, .svg or .pdf");
}

// World (length units, y up) -> device (pixels or points, y down), same scale on both axes.
struct View {
  double x0, y1, scale, left, top;
  [[nodiscard]] double X(double x) const { return left + (x - x0) * scale; }
  [[nodiscard]] double Y(double y) const { return top + (y1 - y) * scale; }
};

void polygon(cairo_t* cr, const View& v, const Eigen::Matrix2Xd& outline) {
  for (Eigen::Index k = 0; k < outline.cols(); ++k) {
    const double x = v.X(outline(0, k)), y = v.Y(outline(1, k));
    if (k == 0)
      cairo_move_to(cr, x, y);
    else
      cairo_line_to(cr, x, y);
  }
  cairo_close_path(cr);
}

// "Nice" tick spacing: 1, 2 or 5 times a power of ten, about `target` ticks over `span`.
double tick_step(double span, int target) {
  const double raw = span / std::max(target, 1);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

// Largest 1, 2 or 5 times a power of ten not above `v` (scale-bar lengths).
double nice_floor(double v) {
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= v) return m * p;
  return p;
}

std::string number(double v) {
  std::ostringstream s;
  s << (std::abs(v) < 1e-9 ? 0.0 : v);
  return s.str();
}

void text(cairo_t* cr, double x, double y, const std::string& s, double align_x, double align_y) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - align_x * e.width - e.x_bearing, y - align_y * e.height - e.y_bearing);
  cairo_show_text(cr, s.c_str());
}

}  // namespace

long resolve_frame(const RunData& run, const std::string& frame) {
  if (run.frames.empty()) throw input_error("--frame", frame, "the run file holds no frames");
  if (frame == "last") return run.frames.rbegin()->first;
  long step = -1;
  const auto [end, ec] = std::from_chars(frame.data(), frame.data() + frame.size(), step);
  std::string stored;
  for (const auto& [s, f] : run.frames) stored += (stored.empty() ? "" : ", ") + std::to_string(s);
  if (ec != std::errc{} || end != frame.data() + frame.size() || run.frames.count(step) == 0)
    throw input_error("--frame", frame, "must be a stored frame step or last; stored: " + stored);
  return step;
}

void plot_dem_frame(const RunData& run, const DemFramePlot& options, const std::filesystem::path& output) {
  const Format format = format_of(output);
  if (options.width_px < 200 || options.width_px > 20000)
    throw input_error("--width-px", options.width_px, "must lie in [200, 20000]");
  const long step = resolve_frame(run, options.frame);
  const RunFrame& f = run.frames.at(step);
  const Eigen::Matrix2Xd& pos = f.position;
  const long n = static_cast<long>(pos.cols());

  // World window: the model's width; from a little below the basement top to above the cover.
  double top = run.basement_top_y;
  for (long i = 0; i < n; ++i) top = std::max(top, pos(1, i) + run.radius(i));
  const double depth_shown = std::max(4.0, 0.12 * (top - run.basement_top_y));
  const double x0 = 0.0, x1 = run.width;
  const double y0 = run.basement_top_y - depth_shown, y1 = top + 1.0;

  const bool vector_format = format != Format::png;
  const double page_w = vector_format ? options.width_px / 2.0 : options.width_px;
  const double font = std::max(9.0, page_w / 110.0);
  const double left = 5.0 * font, right = 1.5 * font, top_margin = 3.2 * font, bottom = 4.0 * font;
  const double scale = (page_w - left - right) / (x1 - x0);
  const double page_h = top_margin + bottom + (y1 - y0) * scale;
  const View v{x0, y1, scale, left, top_margin};

  AtomicOutput out(output, "-o");
  cairo_surface_t* surface = nullptr;
  switch (format) {
    case Format::png:
      surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, static_cast<int>(std::ceil(page_w)),
                                           static_cast<int>(std::ceil(page_h)));
      break;
    case Format::svg: surface = cairo_svg_surface_create(out.temp_path().c_str(), page_w, page_h); break;
    case Format::pdf: surface = cairo_pdf_surface_create(out.temp_path().c_str(), page_w, page_h); break;
  }
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface_owner(surface, cairo_surface_destroy);
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error("cairo: cannot create the figure surface for " + output.string());
  cairo_t* cr = cairo_create(surface);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr_owner(cr, cairo_destroy);

  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, font);

  // Plot area clip: basement polygons extend below the window.
  cairo_save(cr);
  cairo_rectangle(cr, v.X(x0), v.Y(y1), (x1 - x0) * scale, (y1 - y0) * scale);
  cairo_clip(cr);

  // Basement blocks.
  for (const auto& [outline, colour] : {std::pair{&f.footwall_outline, kFootwall}, std::pair{&f.hanging_wall_outline, kHangingWall}}) {
    if (outline->cols() < 3) continue;
    polygon(cr, v, *outline);
    set(cr, colour);
    cairo_fill_preserve(cr);
    set(cr, kInk);
    cairo_set_line_width(cr, std::max(0.6, 0.08 * scale));
    cairo_stroke(cr);
  }

  // Discs by bed, two alternating colours; welded discs grey.
  for (long i = 0; i < n; ++i) {
    const bool welded = !run.kind.empty() && run.kind[i] != 0;
    set(cr, welded ? kWelded : (run.bed.empty() || run.bed[i] % 2 == 0 ? kBedLight : kBedDark));
    cairo_new_sub_path(cr);
    cairo_arc(cr, v.X(pos(0, i)), v.Y(pos(1, i)), run.radius(i) * scale, 0, 2 * M_PI);
    cairo_fill(cr);
  }

  // Broken bonds as cracks: a short segment across the line of centres at the contact point,
  // so the broken bonds of a fault zone draw as the fault trace.
  set(cr, kCrack);
  cairo_set_line_width(cr, std::max(0.7, 0.18 * scale));
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (std::size_t k = 0; k < run.break_step.size(); ++k) {
    if (run.break_step[k] < 0 || run.break_step[k] > step) continue;
    const int i = run.bond_i[k], j = run.bond_j[k];
    const Eigen::Vector2d a = pos.col(i), b = pos.col(j);
    const Eigen::Vector2d d = b - a;
    const double r = d.norm();
    if (r <= 0) continue;
    const Eigen::Vector2d u = d / r, normal(-u.y(), u.x());
    const Eigen::Vector2d contact = a + u * (r * run.radius(i) / (run.radius(i) + run.radius(j)));
    const double half = 0.7 * std::min(run.radius(i), run.radius(j));
    const Eigen::Vector2d p = contact - half * normal, q = contact + half * normal;
    cairo_move_to(cr, v.X(p.x()), v.Y(p.y()));
    cairo_line_to(cr, v.X(q.x()), v.Y(q.y()));
  }
  cairo_stroke(cr);
  cairo_restore(cr);

  // Frame, axes with ticks in length units.
  set(cr, kInk);
  cairo_set_line_width(cr, std::max(0.8, font / 12.0));
  cairo_rectangle(cr, v.X(x0), v.Y(y1), (x1 - x0) * scale, (y1 - y0) * scale);
  cairo_stroke(cr);
  const double tick = 0.4 * font;
  const double dx = tick_step(x1 - x0, 10);
  for (double x = std::ceil(x0 / dx) * dx; x <= x1 + 1e-9; x += dx) {
    cairo_move_to(cr, v.X(x), v.Y(y0));
    cairo_line_to(cr, v.X(x), v.Y(y0) + tick);
    cairo_stroke(cr);
    text(cr, v.X(x), v.Y(y0) + tick + 0.3 * font, number(x), 0.5, 0.0);
  }
  const double dy = tick_step(y1 - y0, 4);
  for (double y = std::ceil(y0 / dy) * dy; y <= y1 + 1e-9; y += dy) {
    cairo_move_to(cr, v.X(x0), v.Y(y));
    cairo_line_to(cr, v.X(x0) - tick, v.Y(y));
    cairo_stroke(cr);
    text(cr, v.X(x0) - tick - 0.3 * font, v.Y(y), number(y), 1.0, 0.5);
  }
  text(cr, v.X(0.5 * (x0 + x1)), v.Y(y0) + 2.2 * font, "x [length units; 1 unit = 250 m]", 0.5, 0.0);
  cairo_save(cr);
  cairo_move_to(cr, 0, 0);
  cairo_translate(cr, 1.0 * font, v.Y(0.5 * (y0 + y1)));
  cairo_rotate(cr, -M_PI / 2);
  text(cr, 0, 0, "y [length units]", 0.5, 0.5);
  cairo_restore(cr);

  // Scale bar in km (below the axis, right-aligned).
  const double bar_units = nice_floor((x1 - x0) * kMetresPerUnit / 1000.0 / 10.0) * 1000.0 / kMetresPerUnit;
  const double bar_x1 = v.X(x1), bar_x0 = bar_x1 - bar_units * scale, bar_y = v.Y(y0) + 3.3 * font;
  cairo_set_line_width(cr, std::max(1.5, font / 4.0));
  cairo_move_to(cr, bar_x0, bar_y);
  cairo_line_to(cr, bar_x1, bar_y);
  cairo_stroke(cr);
  text(cr, bar_x0 - 0.4 * font, bar_y, number(bar_units * kMetresPerUnit / 1000.0) + " km", 1.0, 0.5);

  // Title: what is shown.
  std::ostringstream title;
  title.precision(4);
  title << "step " << step << "   slip " << f.slip << " units (" << f.slip * kMetresPerUnit / 1000.0
        << " km)   fault dip " << run.fault_dip_deg << "\u00b0   breaking strain " << run.breaking_strain
        << "   broken bonds " << f.broken_bonds << " (red)";
  text(cr, v.X(x0), 1.4 * font, title.str(), 0.0, 0.5);

  cr_owner.reset();
  if (format == Format::png) {
    if (cairo_surface_write_to_png(surface, out.temp_path().c_str()) != CAIRO_STATUS_SUCCESS)
      throw std::runtime_error("cairo: cannot write " + out.temp_path().string());
  } else {
    cairo_surface_finish(surface);
    if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS)
      throw std::runtime_error("cairo: cannot write " + out.temp_path().string());
  }
  surface_owner.reset();
  out.commit();
}

}  // namespace tridem::app
