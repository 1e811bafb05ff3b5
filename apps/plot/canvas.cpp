#include "plot/canvas.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "common/errors.hpp"

namespace tridem::app::plot {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `target` intervals.
double nice_step(double range, int target) {
  const double raw = range / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * mag;
}

std::string format_number(double v, double step) {
  if (std::abs(v) < 1e-9 * step) v = 0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

void set_color(cairo_t* cr, const Color& c) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a);
}

}  // namespace

Format Canvas::format_for(const std::filesystem::path& target, const std::string& field) {
  const std::string ext = lower(target.extension().string());
  if (ext == ".png") return Format::png;
  if (ext == ".svg") return Format::svg;
  if (ext == ".pdf") return Format::pdf;
  throw input_error(field, target.string(), "a figure must end in .png, .svg or .pdf");
}

Canvas::Canvas(std::filesystem::path file, Format format, const Box& world, const Layout& layout)
    : file_(std::move(file)), format_(format), world_(world), layout_(layout) {
  const double w = world.x_max - world.x_min, h = world.y_max - world.y_min;
  if (!(std::isfinite(w) && std::isfinite(h) && w > 0 && h > 0))
    throw std::invalid_argument("plot box = [" + std::to_string(world.x_min) + ", " +
                                std::to_string(world.x_max) + "] x [" +
                                std::to_string(world.y_min) + ", " + std::to_string(world.y_max) +
                                "]: must have a positive, finite size");
  scale_ = layout_.plot_width_pt / w;
  plot_h_ = h * scale_;
  if (plot_h_ > layout_.max_plot_height_pt) {  // tall box: shrink to keep the page sane
    scale_ = layout_.max_plot_height_pt / h;
    plot_h_ = layout_.max_plot_height_pt;
  }
  page_w_ = layout_.margin_left_pt + w * scale_ + layout_.margin_right_pt;
  page_h_ = layout_.margin_top_pt + plot_h_ + layout_.margin_bottom_pt;

  const double px_per_pt = layout_.png_dpi / 72.0;
  switch (format_) {
    case Format::png:
      surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32,
                                            static_cast<int>(std::ceil(page_w_ * px_per_pt)),
                                            static_cast<int>(std::ceil(page_h_ * px_per_pt)));
      break;
    case Format::svg:
      surface_ = cairo_svg_surface_create(file_.c_str(), page_w_, page_h_);
      break;
    case Format::pdf:
      surface_ = cairo_pdf_surface_create(file_.c_str(), page_w_, page_h_);
      break;
  }
  if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) {
    const std::string why = cairo_status_to_string(cairo_surface_status(surface_));
    cairo_surface_destroy(surface_);
    surface_ = nullptr;
    throw std::runtime_error("cairo: cannot create figure " + file_.string() + ": " + why);
  }
  cr_ = cairo_create(surface_);
  if (format_ == Format::png) cairo_scale(cr_, px_per_pt, px_per_pt);
  cairo_set_source_rgb(cr_, 1, 1, 1);  // opaque white page
  cairo_paint(cr_);
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
}

Canvas::~Canvas() {
  if (cr_ != nullptr) cairo_destroy(cr_);
  if (surface_ != nullptr) {
    // An unfinished SVG/PDF surface would flush a partial file on destruction; that file is the
    // caller's temporary, removed by AtomicOutput.
    cairo_surface_destroy(surface_);
  }
}

Eigen::Vector2d Canvas::to_page(const Eigen::Vector2d& p) const {
  return {layout_.margin_left_pt + (p.x() - world_.x_min) * scale_,
          layout_.margin_top_pt + (world_.y_max - p.y()) * scale_};
}

void Canvas::begin_clip() {
  cairo_save(cr_);
  cairo_rectangle(cr_, layout_.margin_left_pt, layout_.margin_top_pt,
                  (world_.x_max - world_.x_min) * scale_, plot_h_);
  cairo_clip(cr_);
}

void Canvas::end_clip() {
  cairo_restore(cr_);
}

void Canvas::set_stroke(const Stroke& s) {
  set_color(cr_, s.color);
  cairo_set_line_width(cr_, s.width_pt);
  cairo_set_dash(cr_, s.dash_pt.empty() ? nullptr : s.dash_pt.data(),
                 static_cast<int>(s.dash_pt.size()), 0);
}

void Canvas::path(const Eigen::Matrix2Xd& pts, bool close) {
  cairo_new_path(cr_);
  for (Eigen::Index i = 0; i < pts.cols(); ++i) {
    const Eigen::Vector2d q = to_page(pts.col(i));
    if (i == 0)
      cairo_move_to(cr_, q.x(), q.y());
    else
      cairo_line_to(cr_, q.x(), q.y());
  }
  if (close) cairo_close_path(cr_);
}

void Canvas::polyline(const Eigen::Matrix2Xd& pts, const Stroke& stroke) {
  if (pts.cols() < 2) return;
  begin_clip();
  path(pts, false);
  set_stroke(stroke);
  cairo_stroke(cr_);
  end_clip();
}

void Canvas::polygon(const Eigen::Matrix2Xd& pts, const Color& fill, const Stroke* outline) {
  if (pts.cols() < 3) return;
  begin_clip();
  path(pts, true);
  set_color(cr_, fill);
  if (outline != nullptr) {
    cairo_fill_preserve(cr_);
    set_stroke(*outline);
    cairo_stroke(cr_);
  } else {
    cairo_fill(cr_);
  }
  end_clip();
}

void Canvas::circles(const Eigen::Matrix2Xd& centres, const std::vector<double>& radius,
                     const std::vector<int>& colour_index, const std::vector<Color>& palette) {
  const auto n = static_cast<std::size_t>(centres.cols());
  if (radius.size() != n && radius.size() != 1)
    throw std::invalid_argument("circles: radius has " + std::to_string(radius.size()) +
                                " entries for " + std::to_string(n) + " centres");
  if (colour_index.size() != n)
    throw std::invalid_argument("circles: colour_index has " + std::to_string(colour_index.size()) +
                                " entries for " + std::to_string(n) + " centres");
  begin_clip();
  // One path per colour, filled once: tens of thousands of discs stay fast.
  for (std::size_t c = 0; c < palette.size(); ++c) {
    cairo_new_path(cr_);
    bool any = false;
    for (std::size_t i = 0; i < n; ++i) {
      // a NaN centre is a disc that is not there (a growth disc not yet deposited)
      if (colour_index[i] != static_cast<int>(c) ||
          !centres.col(static_cast<Eigen::Index>(i)).allFinite())
        continue;
      const Eigen::Vector2d q = to_page(centres.col(static_cast<Eigen::Index>(i)));
      const double r = (radius.size() == 1 ? radius[0] : radius[i]) * scale_;
      cairo_new_sub_path(cr_);
      cairo_arc(cr_, q.x(), q.y(), r, 0, 2 * M_PI);
      any = true;
    }
    if (any) {
      set_color(cr_, palette[c]);
      cairo_fill(cr_);
    }
  }
  end_clip();
}

void Canvas::markers(const Eigen::Matrix2Xd& centres, double radius_pt, const Color& fill) {
  begin_clip();
  cairo_new_path(cr_);
  for (Eigen::Index i = 0; i < centres.cols(); ++i) {
    const Eigen::Vector2d q = to_page(centres.col(i));
    cairo_new_sub_path(cr_);
    cairo_arc(cr_, q.x(), q.y(), radius_pt, 0, 2 * M_PI);
  }
  set_color(cr_, fill);
  cairo_fill(cr_);
  end_clip();
}

void Canvas::arrow(const Eigen::Vector2d& from, const Eigen::Vector2d& to, const Stroke& stroke,
                   double head_pt) {
  const Eigen::Vector2d a = to_page(from), b = to_page(to);
  const Eigen::Vector2d d = b - a;
  const double len = d.norm();
  if (!(len > 0)) return;
  const Eigen::Vector2d u = d / len, n(-u.y(), u.x());
  const double head = std::min(head_pt, 0.6 * len);
  begin_clip();
  set_stroke(stroke);
  cairo_move_to(cr_, a.x(), a.y());
  const Eigen::Vector2d base = b - head * u;
  cairo_line_to(cr_, base.x(), base.y());
  cairo_stroke(cr_);
  const Eigen::Vector2d l = base + 0.45 * head * n, r = base - 0.45 * head * n;
  cairo_move_to(cr_, b.x(), b.y());
  cairo_line_to(cr_, l.x(), l.y());
  cairo_line_to(cr_, r.x(), r.y());
  cairo_close_path(cr_);
  set_color(cr_, stroke.color);
  cairo_fill(cr_);
  end_clip();
}

void Canvas::text(const Eigen::Vector2d& at, const std::string& label, double size_pt,
                  double anchor_x, double anchor_y, const Color& color) {
  const Eigen::Vector2d q = to_page(at);
  cairo_set_font_size(cr_, size_pt > 0 ? size_pt : layout_.font_pt);
  cairo_text_extents_t ext;
  cairo_text_extents(cr_, label.c_str(), &ext);
  set_color(cr_, color);
  cairo_move_to(cr_, q.x() - anchor_x * ext.width - ext.x_bearing,
                q.y() + anchor_y * ext.height - (ext.height + ext.y_bearing));
  cairo_show_text(cr_, label.c_str());
}

void Canvas::axes(const std::string& x_label, const std::string& y_label, const AxisScale& x_scale,
                  const AxisScale& y_scale) {
  const double x0 = layout_.margin_left_pt, y0 = layout_.margin_top_pt;
  const double w = (world_.x_max - world_.x_min) * scale_, h = plot_h_;
  const double tick = 3, font = layout_.font_pt;
  set_stroke(Stroke{colors::black, 0.6, {}});
  cairo_rectangle(cr_, x0, y0, w, h);
  cairo_stroke(cr_);
  cairo_set_font_size(cr_, font);
  cairo_text_extents_t ext;

  // Ticks at nice values of the labelled quantity (offset + factor * world).
  auto span = [](const AxisScale& a, double w0, double w1) {
    const double v0 = a.offset + a.factor * w0, v1 = a.offset + a.factor * w1;
    return std::pair<double, double>{std::min(v0, v1), std::max(v0, v1)};
  };
  const auto [xv0, xv1] = span(x_scale, world_.x_min, world_.x_max);
  const double xs = nice_step(xv1 - xv0, 6);
  for (double v = std::ceil(xv0 / xs - 1e-9) * xs; v <= xv1 + 1e-9 * xs; v += xs) {
    const double px = to_page({(v - x_scale.offset) / x_scale.factor, world_.y_min}).x();
    cairo_move_to(cr_, px, y0 + h);
    cairo_line_to(cr_, px, y0 + h + tick);
    cairo_stroke(cr_);
    const std::string s = format_number(v, xs);
    cairo_text_extents(cr_, s.c_str(), &ext);
    cairo_move_to(cr_, px - ext.width / 2 - ext.x_bearing, y0 + h + tick + 2 + font);
    cairo_show_text(cr_, s.c_str());
  }
  const auto [yv0, yv1] = span(y_scale, world_.y_min, world_.y_max);
  const double ys = nice_step(yv1 - yv0, std::max(2, static_cast<int>(h / 40)));
  double widest = 0;
  for (double v = std::ceil(yv0 / ys - 1e-9) * ys; v <= yv1 + 1e-9 * ys; v += ys) {
    const double py = to_page({world_.x_min, (v - y_scale.offset) / y_scale.factor}).y();
    cairo_move_to(cr_, x0, py);
    cairo_line_to(cr_, x0 - tick, py);
    cairo_stroke(cr_);
    const std::string s = format_number(v, ys);
    cairo_text_extents(cr_, s.c_str(), &ext);
    widest = std::max(widest, ext.width);
    cairo_move_to(cr_, x0 - tick - 2 - ext.width - ext.x_bearing, py + font * 0.35);
    cairo_show_text(cr_, s.c_str());
  }
  cairo_text_extents(cr_, x_label.c_str(), &ext);
  cairo_move_to(cr_, x0 + w / 2 - ext.width / 2 - ext.x_bearing, y0 + h + tick + 4 + 2 * font + 2);
  cairo_show_text(cr_, x_label.c_str());
  cairo_save(cr_);
  cairo_text_extents(cr_, y_label.c_str(), &ext);
  cairo_move_to(cr_, std::max(font, x0 - tick - 6 - widest), y0 + h / 2 + ext.width / 2);
  cairo_rotate(cr_, -M_PI / 2);
  cairo_show_text(cr_, y_label.c_str());
  cairo_restore(cr_);
}

void Canvas::title(const std::string& label) {
  cairo_set_font_size(cr_, layout_.font_pt + 1);
  cairo_text_extents_t ext;
  cairo_text_extents(cr_, label.c_str(), &ext);
  set_color(cr_, colors::black);
  cairo_move_to(cr_, layout_.margin_left_pt, layout_.margin_top_pt - 7);
  cairo_show_text(cr_, label.c_str());
}

void Canvas::scale_bar(double length_world, const std::string& label) {
  const double len = length_world * scale_;
  const double x1 = layout_.margin_left_pt + (world_.x_max - world_.x_min) * scale_ - 8;
  const double y = layout_.margin_top_pt + plot_h_ - 8;
  // A pale backing keeps bar and label legible over discs or basement.
  cairo_set_font_size(cr_, layout_.font_pt);
  cairo_text_extents_t label_ext;
  cairo_text_extents(cr_, label.c_str(), &label_ext);
  const double back_w = std::max(len, label_ext.width) + 6;
  cairo_rectangle(cr_, x1 - len / 2 - back_w / 2, y - 5 - layout_.font_pt, back_w,
                  layout_.font_pt + 8);
  cairo_set_source_rgba(cr_, 1, 1, 1, 0.75);
  cairo_fill(cr_);
  set_stroke(Stroke{colors::black, 1.5, {}});
  cairo_set_line_cap(cr_, CAIRO_LINE_CAP_BUTT);
  cairo_move_to(cr_, x1 - len, y);
  cairo_line_to(cr_, x1, y);
  cairo_stroke(cr_);
  cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
  cairo_set_font_size(cr_, layout_.font_pt);
  cairo_text_extents_t ext;
  cairo_text_extents(cr_, label.c_str(), &ext);
  cairo_move_to(cr_, x1 - len / 2 - ext.width / 2 - ext.x_bearing, y - 3);
  cairo_show_text(cr_, label.c_str());
}

namespace {
constexpr double kColorBarGap = 8, kColorBarWidth = 9;
}  // namespace

double Canvas::color_bar_margin_pt(const Layout& layout) {
  return kColorBarGap + kColorBarWidth + 3 + 4.5 * layout.font_pt + 1.6 * layout.font_pt;
}

void Canvas::color_bar(const ColorBar& bar) {
  if (bar.ramp.empty()) return;
  const double x0 = layout_.margin_left_pt + (world_.x_max - world_.x_min) * scale_ + kColorBarGap;
  const double top = layout_.margin_top_pt, h = plot_h_, font = layout_.font_pt;
  const double band = h / static_cast<double>(bar.ramp.size());
  for (std::size_t k = 0; k < bar.ramp.size(); ++k) {  // overlap a hair so no seams show
    cairo_rectangle(cr_, x0, top + h - band * static_cast<double>(k + 1), kColorBarWidth,
                    band + 0.3);
    set_color(cr_, bar.ramp[k]);
    cairo_fill(cr_);
  }
  set_stroke(Stroke{colors::black, 0.5, {}});
  cairo_rectangle(cr_, x0, top, kColorBarWidth, h);
  cairo_stroke(cr_);
  cairo_set_font_size(cr_, font);
  cairo_text_extents_t ext;
  double widest = 0;
  for (const auto& [f, label] : bar.ticks) {
    const double y = top + h * (1 - std::clamp(f, 0.0, 1.0));
    cairo_move_to(cr_, x0 + kColorBarWidth, y);
    cairo_line_to(cr_, x0 + kColorBarWidth + 2.5, y);
    cairo_stroke(cr_);
    cairo_text_extents(cr_, label.c_str(), &ext);
    widest = std::max(widest, ext.x_advance);
    cairo_move_to(cr_, x0 + kColorBarWidth + 3.5, y + font * 0.35);
    cairo_show_text(cr_, label.c_str());
  }
  if (!bar.label.empty()) {
    cairo_save(cr_);
    cairo_text_extents(cr_, bar.label.c_str(), &ext);
    cairo_move_to(cr_, x0 + kColorBarWidth + 5 + widest + font, top + h / 2 + ext.width / 2);
    cairo_rotate(cr_, -M_PI / 2);
    cairo_show_text(cr_, bar.label.c_str());
    cairo_restore(cr_);
  }
}

namespace {
constexpr double kLegendSwatch = 14, kLegendPad = 4, kLegendColumnPt = 120;

// Columns of a legend below the plot: as wide as the widest entry (at least kLegendColumnPt), as
// many as fit the plot's width.
double legend_column_width(double widest_label_pt) {
  return std::max(kLegendPad * 2 + kLegendSwatch + widest_label_pt, kLegendColumnPt);
}
std::size_t legend_per_row(double plot_width_pt, double column_w) {
  return std::max<std::size_t>(1, static_cast<std::size_t>(plot_width_pt / column_w));
}
double legend_rows_height(std::size_t entries, std::size_t per_row, const Layout& layout) {
  return static_cast<double>((entries + per_row - 1) / per_row) * layout.font_pt * 1.35 +
         2 * kLegendPad;
}
}  // namespace

double Canvas::legend_height_below(std::size_t entries, double plot_width_pt,
                                   const Layout& layout) {
  return legend_rows_height(entries, legend_per_row(plot_width_pt, kLegendColumnPt), layout);
}

double Canvas::legend_height_below(const std::vector<LegendEntry>& entries, double plot_width_pt,
                                   const Layout& layout) {
  cairo_surface_t* scratch = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1);
  cairo_t* cr = cairo_create(scratch);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, layout.font_pt);
  double widest = 0;
  cairo_text_extents_t ext;
  for (const LegendEntry& e : entries) {
    cairo_text_extents(cr, e.label.c_str(), &ext);
    widest = std::max(widest, ext.x_advance);
  }
  cairo_destroy(cr);
  cairo_surface_destroy(scratch);
  return legend_rows_height(entries.size(),
                            legend_per_row(plot_width_pt, legend_column_width(widest)), layout);
}

void Canvas::legend(const std::vector<LegendEntry>& entries, Place place) {
  if (entries.empty()) return;
  const double font = layout_.font_pt, row = font * 1.35, swatch = kLegendSwatch, pad = kLegendPad;
  const double plot_w = (world_.x_max - world_.x_min) * scale_;
  cairo_set_font_size(cr_, font);
  double widest = 0;
  cairo_text_extents_t ext;
  for (const auto& e : entries) {
    cairo_text_extents(cr_, e.label.c_str(), &ext);
    widest = std::max(widest, ext.x_advance);
  }
  // Entry i sits at column i % per_row, row i / per_row.
  std::size_t per_row = 1;
  double column_w = pad * 2 + swatch + widest;
  double x = 0, y = 0, bw = 0, bh = 0;
  if (place == Place::below) {
    column_w = legend_column_width(widest);
    per_row = legend_per_row(plot_w, column_w);
    x = layout_.margin_left_pt;
    y = layout_.margin_top_pt + plot_h_ + layout_.font_pt * 3 + 10;
  } else {
    bw = pad * 3 + swatch + widest;
    bh = pad * 2 + row * static_cast<double>(entries.size());
    const bool left = place == Place::top_left || place == Place::bottom_left;
    const bool top = place == Place::top_left || place == Place::top_right;
    x = left ? layout_.margin_left_pt + 6 : layout_.margin_left_pt + plot_w - 6 - bw;
    y = top ? layout_.margin_top_pt + 6 : layout_.margin_top_pt + plot_h_ - 6 - bh;
    cairo_rectangle(cr_, x, y, bw, bh);
    cairo_set_source_rgba(cr_, 1, 1, 1, 0.85);
    cairo_fill_preserve(cr_);
    set_stroke(Stroke{colors::grey, 0.4, {}});
    cairo_stroke(cr_);
  }
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto& e = entries[i];
    const double ex = x + pad + column_w * static_cast<double>(i % per_row);
    const double cy = y + pad + row * (static_cast<double>(i / per_row) + 0.5);
    if (e.filled) {
      cairo_rectangle(cr_, ex, cy - font * 0.35, swatch, font * 0.7);
      set_color(cr_, e.fill);
      cairo_fill(cr_);
    } else {
      const double split = e.alternate ? ex + swatch / 2 : ex + swatch;
      set_stroke(e.line);
      cairo_move_to(cr_, ex, cy);
      cairo_line_to(cr_, split, cy);
      cairo_stroke(cr_);
      if (e.alternate) {
        Stroke second = e.line;
        second.color = *e.alternate;
        set_stroke(second);
        cairo_move_to(cr_, split, cy);
        cairo_line_to(cr_, ex + swatch, cy);
        cairo_stroke(cr_);
      }
    }
    set_color(cr_, colors::black);
    cairo_move_to(cr_, ex + pad + swatch, cy + font * 0.35);
    cairo_show_text(cr_, e.label.c_str());
  }
}

void Canvas::finish() {
  if (finished_) return;
  cairo_status_t status = cairo_status(cr_);
  if (status == CAIRO_STATUS_SUCCESS) {
    if (format_ == Format::png) {
      cairo_surface_flush(surface_);
      status = cairo_surface_write_to_png(surface_, file_.c_str());
    } else {
      cairo_show_page(cr_);
      cairo_surface_finish(surface_);
      status = cairo_surface_status(surface_);
    }
  }
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error("cairo: cannot write figure " + file_.string() + ": " +
                             cairo_status_to_string(status));
  finished_ = true;
}

}  // namespace tridem::app::plot
