// The equal-aspect world figure (see canvas.hpp), drawn through plot::Page.
#include "plot/canvas.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/format.hpp"

namespace tridem::app::plot {

namespace {

// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `target` intervals.
double nice_step(double range, int target) {
  const double raw = range / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * mag;
}

Path segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return Path().move_to(a).line_to(b);
}

}  // namespace

Canvas::Fit Canvas::fit(const Box& world, const Layout& layout) {
  const double w = world.x_max - world.x_min, h = world.y_max - world.y_min;
  if (!(std::isfinite(w) && std::isfinite(h) && w > 0 && h > 0))
    throw std::invalid_argument("plot box = [" + fmt::shortest(world.x_min) + ", " +
                                fmt::shortest(world.x_max) + "] x [" + fmt::shortest(world.y_min) +
                                ", " + fmt::shortest(world.y_max) +
                                "]: must have a positive, finite size");
  Fit f;
  f.scale = layout.plot_width_pt / w;
  f.plot_h = h * f.scale;
  if (f.plot_h > layout.max_plot_height_pt) {  // tall box: shrink to keep the page sane
    f.scale = layout.max_plot_height_pt / h;
    f.plot_h = layout.max_plot_height_pt;
  }
  f.page_w = layout.margin_left_pt + w * f.scale + layout.margin_right_pt;
  f.page_h = layout.margin_top_pt + f.plot_h + layout.margin_bottom_pt;
  return f;
}

Canvas::Canvas(std::filesystem::path file, Format format, const Box& world, const Layout& layout)
    : world_(world),
      layout_(layout),
      fit_(fit(world, layout)),
      page_(std::move(file), format, fit_.page_w, fit_.page_h, layout.png_dpi) {}

Eigen::Vector2d Canvas::to_page(const Eigen::Vector2d& p) const {
  return {layout_.margin_left_pt + (p.x() - world_.x_min) * fit_.scale,
          layout_.margin_top_pt + (world_.y_max - p.y()) * fit_.scale};
}

Rect Canvas::plot_area() const {
  return {layout_.margin_left_pt, layout_.margin_top_pt, (world_.x_max - world_.x_min) * fit_.scale,
          fit_.plot_h};
}

Path Canvas::path(const Eigen::Matrix2Xd& pts, bool close) const {
  Path p;
  for (Eigen::Index i = 0; i < pts.cols(); ++i) {
    const Eigen::Vector2d q = to_page(pts.col(i));
    if (i == 0)
      p.move_to(q);
    else
      p.line_to(q);
  }
  if (close) p.close();
  return p;
}

void Canvas::polyline(const Eigen::Matrix2Xd& pts, const Stroke& stroke) {
  if (pts.cols() < 2) return;
  const Page::Clip clip = page_.clip(plot_area());
  page_.stroke(path(pts, false), stroke);
}

void Canvas::polygon(const Eigen::Matrix2Xd& pts, const Color& fill, const Stroke* outline) {
  if (pts.cols() < 3) return;
  const Page::Clip clip = page_.clip(plot_area());
  if (outline != nullptr)
    page_.fill_and_stroke(path(pts, true), fill, *outline);
  else
    page_.fill(path(pts, true), fill);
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
  const Page::Clip clip = page_.clip(plot_area());
  // Discs under 3 pixels across in a PNG (a whole model at a screen's dpi) are drawn without
  // antialiasing: their edges would be most of their pixels, blends of neighbouring colours that
  // read no better and compress several times worse than whole pixels of the bed colours.
  double mean_radius = 0;
  for (std::size_t i = 0; i < radius.size(); ++i) mean_radius += radius[i];
  mean_radius = radius.empty() ? 0 : mean_radius / static_cast<double>(radius.size());
  const bool antialias =
      mean_radius * fit_.scale * page_.pixels_per_pt() * 2 >= 3.0 || page_.pixels_per_pt() == 0;
  // One path per colour, filled once: tens of thousands of discs stay fast.
  for (std::size_t c = 0; c < palette.size(); ++c) {
    Path discs;
    for (std::size_t i = 0; i < n; ++i) {
      // a NaN centre is a disc that is not there (a growth disc not yet deposited)
      if (colour_index[i] != static_cast<int>(c) ||
          !centres.col(static_cast<Eigen::Index>(i)).allFinite())
        continue;
      discs.circle(to_page(centres.col(static_cast<Eigen::Index>(i))),
                   (radius.size() == 1 ? radius[0] : radius[i]) * fit_.scale);
    }
    page_.fill(discs, palette[c], antialias);
  }
}

void Canvas::markers(const Eigen::Matrix2Xd& centres, double radius_pt, const Color& fill,
                     bool clip) {
  Path discs;
  for (Eigen::Index i = 0; i < centres.cols(); ++i)
    discs.circle(to_page(centres.col(i)), radius_pt);
  if (!clip) return page_.fill(discs, fill);
  const Page::Clip cut = page_.clip(plot_area());
  page_.fill(discs, fill);
}

void Canvas::rings(const Eigen::Matrix2Xd& centres, double radius_pt, const Color& colour,
                   bool clip) {
  Path circles;
  for (Eigen::Index i = 0; i < centres.cols(); ++i)
    circles.circle(to_page(centres.col(i)), radius_pt);
  auto draw = [&] {
    page_.stroke(circles, Stroke{colors::white, 2.5, {}});
    page_.stroke(circles, Stroke{colour, 1.3, {}});
  };
  if (!clip) return draw();
  const Page::Clip cut = page_.clip(plot_area());
  draw();
}

void Canvas::arrow(const Eigen::Vector2d& from, const Eigen::Vector2d& to, const Stroke& stroke,
                   double head_pt) {
  const Eigen::Vector2d a = to_page(from), b = to_page(to);
  const Eigen::Vector2d d = b - a;
  const double len = d.norm();
  if (!(len > 0)) return;
  const Eigen::Vector2d u = d / len, n(-u.y(), u.x());
  const double head = std::min(head_pt, 0.6 * len);
  const Page::Clip clip = page_.clip(plot_area());
  const Eigen::Vector2d base = b - head * u;
  page_.stroke(segment(a, base), stroke);
  const Eigen::Vector2d l = base + 0.45 * head * n, r = base - 0.45 * head * n;
  page_.fill(Path().move_to(b).line_to(l).line_to(r).close(), stroke.color);
}

void Canvas::text(const Eigen::Vector2d& at, const std::string& label, const TextAnchor& anchor,
                  const std::optional<Font>& font, const Color& color) {
  page_.text(to_page(at), label, font.value_or(this->font()), anchor, color);
}

void Canvas::axes(const std::string& x_label, const std::string& y_label, const AxisScale& x_scale,
                  const AxisScale& y_scale) {
  const Rect area = plot_area();
  const double x0 = area.x, y0 = area.y, w = area.w, h = area.h;
  const double tick = 3, size = layout_.font_pt;
  const Stroke line{colors::black, 0.6, {}};
  page_.stroke(Path().rectangle(area), line);

  // Ticks at nice values of the labelled quantity (offset + factor * world); labels centred
  // (x) or right-aligned (y) on their ink.
  auto span = [](const AxisScale& a, double w0, double w1) {
    const double v0 = a.offset + a.factor * w0, v1 = a.offset + a.factor * w1;
    return std::pair<double, double>{std::min(v0, v1), std::max(v0, v1)};
  };
  const auto [xv0, xv1] = span(x_scale, world_.x_min, world_.x_max);
  const double xs = nice_step(xv1 - xv0, 6);
  for (double v = std::ceil(xv0 / xs - 1e-9) * xs; v <= xv1 + 1e-9 * xs; v += xs) {
    const double px = to_page({(v - x_scale.offset) / x_scale.factor, world_.y_min}).x();
    page_.stroke(segment({px, y0 + h}, {px, y0 + h + tick}), line);
    const std::string s = fmt::tick(v, xs);
    const TextExtents e = page_.measure(s, font());
    page_.text({px - e.width / 2 - e.x_bearing, y0 + h + tick + 2 + size}, s, font());
  }
  const auto [yv0, yv1] = span(y_scale, world_.y_min, world_.y_max);
  const double ys = nice_step(yv1 - yv0, std::max(2, static_cast<int>(h / 40)));
  double widest = 0;
  for (double v = std::ceil(yv0 / ys - 1e-9) * ys; v <= yv1 + 1e-9 * ys; v += ys) {
    const double py = to_page({world_.x_min, (v - y_scale.offset) / y_scale.factor}).y();
    page_.stroke(segment({x0, py}, {x0 - tick, py}), line);
    const std::string s = fmt::tick(v, ys);
    const TextExtents e = page_.measure(s, font());
    widest = std::max(widest, e.width);
    page_.text({x0 - tick - 2 - e.width - e.x_bearing, py + size * 0.35}, s, font());
  }
  const TextExtents xe = page_.measure(x_label, font());
  page_.text({x0 + w / 2 - xe.width / 2 - xe.x_bearing, y0 + h + tick + 4 + 2 * size + 2}, x_label,
             font());
  const TextExtents ye = page_.measure(y_label, font());
  page_.text({std::max(size, x0 - tick - 6 - widest), y0 + h / 2 + ye.width / 2}, y_label, font(),
             colors::black, TextDirection::up);
}

void Canvas::title(const std::string& label) {
  // Left-aligned over the plot area; a title longer than the room to the page's right edge is set
  // smaller (down to the tick labels' size) and then starts further left, so none is cut.
  const double room = page_.width_pt() - layout_.margin_left_pt - 4;
  Font f{layout_.font_pt + 1};
  double width = page_.measure(label, f).advance;
  if (width > room) {
    f.size_pt = std::max(layout_.font_pt, f.size_pt * room / width);
    width = page_.measure(label, f).advance;
  }
  const double x = std::max(2.0, std::min(layout_.margin_left_pt, page_.width_pt() - 4 - width));
  page_.text({x, layout_.margin_top_pt - 7}, label, f);
}

void Canvas::scale_bar(double length_world, const std::string& label) {
  const double len = length_world * fit_.scale;
  const Rect area = plot_area();
  const double x1 = area.x + area.w - 8, y = area.y + area.h - 8;
  // A pale backing keeps bar and label legible over discs or basement.
  const TextExtents e = page_.measure(label, font());
  const double back_w = std::max(len, e.width) + 6;
  page_.fill(Path().rectangle(
                 {x1 - len / 2 - back_w / 2, y - 5 - layout_.font_pt, back_w, layout_.font_pt + 8}),
             Color{1, 1, 1, 0.75});
  page_.stroke(segment({x1 - len, y}, {x1, y}), Stroke{colors::black, 1.5, {}, LineCap::butt});
  page_.text({x1 - len / 2 - e.width / 2 - e.x_bearing, y - 3}, label, font());
}

namespace {
constexpr double kColorBarGap = 8, kColorBarWidth = 9;
}  // namespace

double Canvas::color_bar_margin_pt(const Layout& layout) {
  return kColorBarGap + kColorBarWidth + 3 + 4.5 * layout.font_pt + 1.6 * layout.font_pt;
}

void Canvas::color_bar(const ColorBar& bar) {
  if (bar.ramp.empty()) return;
  const Rect area = plot_area();
  const double x0 = area.x + area.w + kColorBarGap;
  const double top = area.y, h = area.h, size = layout_.font_pt;
  const double band = h / static_cast<double>(bar.ramp.size());
  for (std::size_t k = 0; k < bar.ramp.size(); ++k)  // overlap a hair so no seams show
    page_.fill(Path().rectangle(
                   {x0, top + h - band * static_cast<double>(k + 1), kColorBarWidth, band + 0.3}),
               bar.ramp[k]);
  const Stroke line{colors::black, 0.5, {}};
  page_.stroke(Path().rectangle({x0, top, kColorBarWidth, h}), line);
  double widest = 0;
  for (const auto& [f, label] : bar.ticks) {
    const double y = top + h * (1 - std::clamp(f, 0.0, 1.0));
    page_.stroke(segment({x0 + kColorBarWidth, y}, {x0 + kColorBarWidth + 2.5, y}), line);
    widest = std::max(widest, page_.measure(label, font()).advance);
    page_.text({x0 + kColorBarWidth + 3.5, y + size * 0.35}, label, font());
  }
  if (!bar.label.empty()) {
    const TextExtents e = page_.measure(bar.label, font());
    page_.text({x0 + kColorBarWidth + 5 + widest + size, top + h / 2 + e.width / 2}, bar.label,
               font(), colors::black, TextDirection::up);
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
  std::vector<std::string> labels;
  for (const LegendEntry& e : entries) labels.push_back(e.label);
  double widest = 0;
  for (const TextExtents& e : measure_texts(labels, Font{layout.font_pt}))
    widest = std::max(widest, e.advance);
  return legend_rows_height(entries.size(),
                            legend_per_row(plot_width_pt, legend_column_width(widest)), layout);
}

void Canvas::legend(const std::vector<LegendEntry>& entries, Place place) {
  if (entries.empty()) return;
  const double size = layout_.font_pt, row = size * 1.35, swatch = kLegendSwatch, pad = kLegendPad;
  const Rect area = plot_area();
  double widest = 0;
  for (const auto& e : entries) widest = std::max(widest, page_.measure(e.label, font()).advance);
  // Entry i sits at column i % per_row, row i / per_row.
  std::size_t per_row = 1;
  double column_w = pad * 2 + swatch + widest;
  double x = 0, y = 0;
  if (place == Place::below) {
    column_w = legend_column_width(widest);
    per_row = legend_per_row(area.w, column_w);
    x = area.x;
    y = area.y + area.h + layout_.font_pt * 3 + 10;
  } else {
    const double bw = pad * 3 + swatch + widest;
    const double bh = pad * 2 + row * static_cast<double>(entries.size());
    const bool left = place == Place::top_left || place == Place::bottom_left;
    const bool top = place == Place::top_left || place == Place::top_right;
    x = left ? area.x + 6 : area.x + area.w - 6 - bw;
    y = top ? area.y + 6 : area.y + area.h - 6 - bh;
    page_.fill_and_stroke(Path().rectangle({x, y, bw, bh}), Color{1, 1, 1, 0.85},
                          Stroke{colors::grey, 0.4, {}});
  }
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto& e = entries[i];
    const double ex = x + pad + column_w * static_cast<double>(i % per_row);
    const double cy = y + pad + row * (static_cast<double>(i / per_row) + 0.5);
    if (e.marker_pt > 0 && e.ring) {
      const Path circle = Path().circle({ex + swatch / 2, cy}, e.marker_pt);
      page_.stroke(circle, Stroke{colors::white, 2.5, {}});
      page_.stroke(circle, Stroke{e.fill, 1.3, {}});
    } else if (e.marker_pt > 0) {
      page_.fill(Path().circle({ex + swatch / 2, cy}, e.marker_pt + 0.8), colors::white);
      page_.fill(Path().circle({ex + swatch / 2, cy}, e.marker_pt), e.fill);
    } else if (e.filled) {
      page_.fill(Path().rectangle({ex, cy - size * 0.35, swatch, size * 0.7}), e.fill);
    } else {
      const double split = e.alternate ? ex + swatch / 2 : ex + swatch;
      page_.stroke(segment({ex, cy}, {split, cy}), e.line);
      if (e.alternate) {
        Stroke second = e.line;
        second.color = *e.alternate;
        page_.stroke(segment({split, cy}, {ex + swatch, cy}), second);
      }
    }
    page_.text({ex + pad + swatch, cy + size * 0.35}, e.label, font());
  }
}

}  // namespace tridem::app::plot
