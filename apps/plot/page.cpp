// The drawing API over cairo (see page.hpp): the one file of the apps that calls cairo.
#include "plot/page.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "common/errors.hpp"
#include "common/format.hpp"

namespace tridem::app::plot {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

void select_font(cairo_t* cr, const Font& font) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, font.size_pt);
}

TextExtents extents_of(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  return {e.x_bearing, e.y_bearing, e.width, e.height, e.x_advance};
}

thread_local TextLog* current_log = nullptr;

}  // namespace

TextLog::TextLog() {
  if (current_log != nullptr) throw std::logic_error("plot::TextLog: one log at a time");
  current_log = this;
}

TextLog::~TextLog() {
  current_log = nullptr;
}

struct Page::Context {
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
  ~Context() {
    if (cr != nullptr) cairo_destroy(cr);
    // An unfinished SVG/PDF surface flushes a partial file on destruction; that file is the
    // caller's temporary, removed by AtomicOutput.
    if (surface != nullptr) cairo_surface_destroy(surface);
  }
};

// ---- paths -----------------------------------------------------------------------------------

Path& Path::move_to(const Eigen::Vector2d& p) {
  ops_.push_back({Kind::move, p.x(), p.y()});
  return *this;
}

Path& Path::line_to(const Eigen::Vector2d& p) {
  ops_.push_back({Kind::line, p.x(), p.y()});
  return *this;
}

Path& Path::close() {
  ops_.push_back({Kind::close});
  return *this;
}

Path& Path::rectangle(const Rect& r) {
  ops_.push_back({Kind::rectangle, r.x, r.y, r.w, r.h});
  return *this;
}

Path& Path::circle(const Eigen::Vector2d& centre, double radius) {
  ops_.push_back({Kind::circle, centre.x(), centre.y(), radius});
  return *this;
}

// ---- the page --------------------------------------------------------------------------------

Format format_for(const std::filesystem::path& target, const std::string& field) {
  const std::string ext = lower(target.extension().string());
  if (ext == ".png") return Format::png;
  if (ext == ".svg") return Format::svg;
  if (ext == ".pdf") return Format::pdf;
  throw input_error(field, target.string(), "a figure must end in .png, .svg or .pdf");
}

Page::Page(std::filesystem::path file, Format format, double width_pt, double height_pt,
           double png_dpi)
    : file_(std::move(file)),
      format_(format),
      width_pt_(width_pt),
      height_pt_(height_pt),
      context_(std::make_unique<Context>()) {
  if (!(std::isfinite(width_pt) && std::isfinite(height_pt) && width_pt > 0 && height_pt > 0))
    throw std::invalid_argument("page size = " + fmt::shortest(width_pt) + " x " +
                                fmt::shortest(height_pt) + " pt: must be positive and finite");
  const double px_per_pt = png_dpi / 72.0;
  px_per_pt_ = px_per_pt;
  switch (format_) {
    case Format::png:
      // The page is opaque (painted white below): RGB24, so the PNG has no alpha channel.
      context_->surface = cairo_image_surface_create(
          CAIRO_FORMAT_RGB24, static_cast<int>(std::ceil(width_pt * px_per_pt)),
          static_cast<int>(std::ceil(height_pt * px_per_pt)));
      break;
    case Format::svg:
      context_->surface = cairo_svg_surface_create(file_.c_str(), width_pt, height_pt);
      break;
    case Format::pdf:
      context_->surface = cairo_pdf_surface_create(file_.c_str(), width_pt, height_pt);
      break;
  }
  if (cairo_surface_status(context_->surface) != CAIRO_STATUS_SUCCESS) {
    const std::string why = cairo_status_to_string(cairo_surface_status(context_->surface));
    cairo_surface_destroy(context_->surface);
    context_->surface = nullptr;
    throw std::runtime_error("cairo: cannot create figure " + file_.string() + ": " + why);
  }
  context_->cr = cairo_create(context_->surface);
  if (format_ == Format::png) cairo_scale(context_->cr, px_per_pt, px_per_pt);
  cairo_set_source_rgb(context_->cr, 1, 1, 1);  // opaque white page
  cairo_paint(context_->cr);
  select_font(context_->cr, Font{});
}

Page::~Page() = default;

void Page::add_path(const Path& path) {
  cairo_new_path(context_->cr);
  for (const Path::Op& op : path.ops_) switch (op.kind) {
      case Path::Kind::move:
        cairo_move_to(context_->cr, op.a, op.b);
        break;
      case Path::Kind::line:
        cairo_line_to(context_->cr, op.a, op.b);
        break;
      case Path::Kind::close:
        cairo_close_path(context_->cr);
        break;
      case Path::Kind::rectangle:
        cairo_rectangle(context_->cr, op.a, op.b, op.c, op.d);
        break;
      case Path::Kind::circle:
        cairo_new_sub_path(context_->cr);
        cairo_arc(context_->cr, op.a, op.b, op.c, 0, 2 * std::numbers::pi);
        break;
    }
}

void Page::set_color(const Color& c) {
  cairo_set_source_rgba(context_->cr, c.r, c.g, c.b, c.a);
}

void Page::set_stroke(const Stroke& s) {
  set_color(s.color);
  cairo_set_line_width(context_->cr, s.width_pt);
  cairo_set_dash(context_->cr, s.dash_pt.empty() ? nullptr : s.dash_pt.data(),
                 static_cast<int>(s.dash_pt.size()), 0);
  cairo_set_line_cap(context_->cr,
                     s.cap == LineCap::round ? CAIRO_LINE_CAP_ROUND : CAIRO_LINE_CAP_BUTT);
  cairo_set_line_join(context_->cr,
                      s.join == LineJoin::round ? CAIRO_LINE_JOIN_ROUND : CAIRO_LINE_JOIN_MITER);
}

void Page::fill(const Path& path, const Color& color, bool antialias) {
  if (path.empty()) return;
  add_path(path);
  set_color(color);
  if (!antialias) cairo_set_antialias(context_->cr, CAIRO_ANTIALIAS_NONE);
  cairo_fill(context_->cr);
  if (!antialias) cairo_set_antialias(context_->cr, CAIRO_ANTIALIAS_DEFAULT);
}

void Page::stroke(const Path& path, const Stroke& stroke) {
  if (path.empty()) return;
  add_path(path);
  set_stroke(stroke);
  cairo_stroke(context_->cr);
}

void Page::fill_and_stroke(const Path& path, const Color& fill, const Stroke& outline) {
  if (path.empty()) return;
  add_path(path);
  set_color(fill);
  cairo_fill_preserve(context_->cr);
  set_stroke(outline);
  cairo_stroke(context_->cr);
}

TextExtents Page::measure(const std::string& text, const Font& font) {
  cairo_set_font_size(context_->cr, font.size_pt);
  return extents_of(context_->cr, text);
}

void Page::text(const Eigen::Vector2d& origin, const std::string& text, const Font& font,
                const Color& color, TextDirection direction) {
  cairo_set_font_size(context_->cr, font.size_pt);
  if (current_log != nullptr) {
    // The ink box (TextExtents) on the page; a text turned up maps its (u, v) to (v, -u).
    const TextExtents e = extents_of(context_->cr, text);
    const Rect ink =
        direction == TextDirection::right
            ? Rect{origin.x() + e.x_bearing, origin.y() + e.y_bearing, e.width, e.height}
            : Rect{origin.x() + e.y_bearing, origin.y() - e.x_bearing - e.width, e.height, e.width};
    current_log->texts_.push_back({text, ink, width_pt_, height_pt_});
  }
  set_color(color);
  cairo_new_path(context_->cr);
  cairo_move_to(context_->cr, origin.x(), origin.y());
  if (direction == TextDirection::right) {
    cairo_show_text(context_->cr, text.c_str());
    return;
  }
  cairo_save(context_->cr);
  cairo_rotate(context_->cr, -std::numbers::pi / 2);
  cairo_show_text(context_->cr, text.c_str());
  cairo_restore(context_->cr);
}

void Page::text(const Eigen::Vector2d& at, const std::string& text, const Font& font,
                const TextAnchor& anchor, const Color& color) {
  const TextExtents e = measure(text, font);
  this->text({at.x() - anchor.x * e.width - e.x_bearing,
              at.y() + anchor.y * e.height - (e.height + e.y_bearing)},
             text, font, color);
}

Page::Clip::Clip(Page& page, const Rect& area) : page_(page) {
  cairo_save(page_.context_->cr);
  cairo_new_path(page_.context_->cr);
  cairo_rectangle(page_.context_->cr, area.x, area.y, area.w, area.h);
  cairo_clip(page_.context_->cr);
}

Page::Clip::~Clip() {
  cairo_restore(page_.context_->cr);
}

void Page::finish() {
  if (finished_) return;
  cairo_status_t status = cairo_status(context_->cr);
  if (status == CAIRO_STATUS_SUCCESS) {
    if (format_ == Format::png) {
      cairo_surface_flush(context_->surface);
      status = cairo_surface_write_to_png(context_->surface, file_.c_str());
    } else {
      cairo_show_page(context_->cr);
      cairo_surface_finish(context_->surface);
      status = cairo_surface_status(context_->surface);
    }
  }
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error("cairo: cannot write figure " + file_.string() + ": " +
                             cairo_status_to_string(status));
  finished_ = true;
}

std::vector<TextExtents> measure_texts(const std::vector<std::string>& texts, const Font& font) {
  cairo_surface_t* scratch = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1);
  cairo_t* cr = cairo_create(scratch);
  select_font(cr, font);
  std::vector<TextExtents> out;
  for (const std::string& text : texts) out.push_back(extents_of(cr, text));
  cairo_destroy(cr);
  cairo_surface_destroy(scratch);
  return out;
}

// ---- PNG read back ---------------------------------------------------------------------------

Color Raster::at(int x, int y) const {
  const std::uint32_t p = argb.at(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                                  static_cast<std::size_t>(x));
  const double a = ((p >> 24) & 0xff) / 255.0;
  auto channel = [&](int shift) { return a > 0 ? ((p >> shift) & 0xff) / 255.0 / a : 0.0; };
  return {channel(16), channel(8), channel(0), a};
}

Raster read_png(const std::filesystem::path& file) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(file.c_str());
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    const std::string why = cairo_status_to_string(cairo_surface_status(s));
    cairo_surface_destroy(s);
    throw std::runtime_error("cairo: cannot read PNG " + file.string() + ": " + why);
  }
  cairo_surface_flush(s);
  Raster r;
  r.width = cairo_image_surface_get_width(s);
  r.height = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  const bool alpha = cairo_image_surface_get_format(s) == CAIRO_FORMAT_ARGB32;
  r.argb.resize(static_cast<std::size_t>(r.width) * static_cast<std::size_t>(r.height));
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x) {
      std::uint32_t p = reinterpret_cast<const std::uint32_t*>(data + y * stride)[x];
      if (!alpha) p |= 0xff000000u;  // RGB24: the top byte is unused
      r.argb[static_cast<std::size_t>(y) * static_cast<std::size_t>(r.width) +
             static_cast<std::size_t>(x)] = p;
    }
  cairo_surface_destroy(s);
  return r;
}

void check_width_px(int width_px) {
  if (width_px < 200 || width_px > 20000)
    throw input_error("--width-px", width_px, "must lie in [200, 20000]");
}

}  // namespace tridem::app::plot
