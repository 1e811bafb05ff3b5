// x-y charts (see chart.hpp).
#include "plot/chart.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "common/atomic_file.hpp"

namespace tridem::app::plot {

double ChartFrame::X(double x) const {
  if (log_x) return left + std::log(x / x_min) / std::log(x_max / x_min) * w;
  return left + (x - x_min) / (x_max - x_min) * w;
}

double ChartFrame::Y(double y) const {
  return top + h - (y - y_min) / (y_max - y_min) * h;
}

double nice_step(double span, int target) {
  const double raw = span / target, mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (raw <= m * mag) return m * mag;
  return 10 * mag;
}

void set_colour(cairo_t* cr, const Color& c) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a);
}

void draw_marker(cairo_t* cr, double x, double y, const SeriesStyle& s, bool open) {
  cairo_new_sub_path(cr);
  switch (s.marker) {
    case Marker::disc:
      cairo_arc(cr, x, y, 2.5, 0, 2 * std::numbers::pi);
      break;
    case Marker::square:
      cairo_rectangle(cr, x - 2.5, y - 2.5, 5, 5);
      break;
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

void draw_frame(cairo_t* cr, const ChartFrame& f, const std::string& title,
                const std::string& x_label, const std::string& y_label) {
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
    for (double decade = std::pow(10.0, std::floor(std::log10(f.x_min))); decade <= f.x_max;
         decade *= 10)
      for (double m : {1.0, 2.0, 5.0})
        if (m * decade >= f.x_min * (1 - 1e-9) && m * decade <= f.x_max * (1 + 1e-9))
          x_tick(m * decade);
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

void draw_legend_item(cairo_t* cr, double x, double baseline, const LegendItem& item) {
  const double cy = baseline - 3;
  switch (item.kind) {
    case LegendItem::Kind::marker:
      draw_marker(cr, x + 4, cy, item.style, false);
      break;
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
    case LegendItem::Kind::text:
      break;
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_move_to(cr, x + 12, baseline);
  cairo_show_text(cr, item.text.c_str());
}

void write_chart(const std::filesystem::path& output, double width, double height,
                 const std::function<void(cairo_t*)>& draw) {
  const Format format = Canvas::format_for(output, "-o");
  AtomicOutput out(output, "-o");
  const double scale = format == Format::png ? 300.0 / 72.0 : 1.0;  // PNG at 300 dpi
  cairo_surface_t* surface = nullptr;
  switch (format) {
    case Format::png:
      surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, static_cast<int>(width * scale),
                                           static_cast<int>(height * scale));
      break;
    case Format::svg:
      surface = cairo_svg_surface_create(out.temp_path().c_str(), width, height);
      break;
    case Format::pdf:
      surface = cairo_pdf_surface_create(out.temp_path().c_str(), width, height);
      break;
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
    if (format == Format::png)
      status = cairo_surface_write_to_png(surface, out.temp_path().c_str());
    else {
      cairo_surface_finish(surface);
      status = cairo_surface_status(surface);
    }
  }
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error("cairo: cannot write " + output.string() + ": " +
                             cairo_status_to_string(status));
  out.commit();
}

void draw_target_line(cairo_t* cr, const ChartFrame& f, double y, const Color& colour) {
  const double dash[] = {3, 2};
  set_colour(cr, colour);
  cairo_set_line_width(cr, 0.9);
  cairo_set_dash(cr, dash, 2, 0);
  cairo_move_to(cr, f.left, f.Y(y));
  cairo_line_to(cr, f.left + f.w, f.Y(y));
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
}

}  // namespace tridem::app::plot
