// x-y charts (see chart.hpp), drawn through plot::Page.
#include "plot/chart.hpp"

#include <algorithm>
#include <cmath>

#include "common/atomic_file.hpp"
#include "common/format.hpp"

namespace tridem::app::plot {

namespace {

const Font kChartFont{8};

Path segment(double x0, double y0, double x1, double y1) {
  return Path().move_to({x0, y0}).line_to({x1, y1});
}

}  // namespace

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

Stroke chart_stroke(const Color& colour, double width_pt, std::vector<double> dash_pt) {
  return Stroke{colour, width_pt, std::move(dash_pt), LineCap::butt, LineJoin::miter};
}

void draw_marker(Page& page, double x, double y, const SeriesStyle& s, bool open) {
  Path shape;
  switch (s.marker) {
    case Marker::disc:
      shape.circle({x, y}, 2.5);
      break;
    case Marker::square:
      shape.rectangle({x - 2.5, y - 2.5, 5, 5});
      break;
    case Marker::triangle:
      shape.move_to({x, y - 3.2}).line_to({x + 3, y + 2.2}).line_to({x - 3, y + 2.2}).close();
      break;
    case Marker::diamond:
      shape.move_to({x, y - 3.2})
          .line_to({x + 3.2, y})
          .line_to({x, y + 3.2})
          .line_to({x - 3.2, y})
          .close();
      break;
  }
  if (s.filled && !open)
    page.fill(shape, s.colour);
  else
    page.fill_and_stroke(shape, colors::white, chart_stroke(s.colour, 0.75));
}

void draw_frame(Page& page, const ChartFrame& f, const std::string& title,
                const std::string& x_label, const std::string& y_label) {
  const Stroke line = chart_stroke(colors::black, 0.6);
  page.stroke(Path().rectangle(f.area()), line);
  // Labels centred (x) or right-aligned (y) on their advance box.
  auto x_tick = [&](double v, const std::string& label) {
    page.stroke(segment(f.X(v), f.top + f.h, f.X(v), f.top + f.h + 3), line);
    const TextExtents e = page.measure(label, kChartFont);
    page.text({f.X(v) - e.width / 2, f.top + f.h + 12}, label, kChartFont);
  };
  if (f.log_x) {
    for (double decade = std::pow(10.0, std::floor(std::log10(f.x_min))); decade <= f.x_max;
         decade *= 10)
      for (double m : {1.0, 2.0, 5.0})
        if (m * decade >= f.x_min * (1 - 1e-9) && m * decade <= f.x_max * (1 + 1e-9))
          x_tick(m * decade, fmt::tick(m * decade, decade));
  } else {
    const double xs = nice_step(f.x_max - f.x_min, 5);
    for (double v = std::ceil(f.x_min / xs - 1e-9) * xs; v <= f.x_max + 1e-9; v += xs)
      x_tick(v, fmt::tick(v, xs));
  }
  const double ys = nice_step(f.y_max - f.y_min, 5);
  double widest = 0;
  for (double v = std::ceil(f.y_min / ys - 1e-9) * ys; v <= f.y_max + 1e-9; v += ys) {
    page.stroke(segment(f.left - 3, f.Y(v), f.left, f.Y(v)), line);
    const std::string label = fmt::tick(v, ys);
    const TextExtents e = page.measure(label, kChartFont);
    widest = std::max(widest, e.width);
    page.text({f.left - 5 - e.width, f.Y(v) + 3}, label, kChartFont);
  }
  const TextExtents xe = page.measure(x_label, kChartFont);
  page.text({f.left + f.w / 2 - xe.width / 2, f.top + f.h + 24}, x_label, kChartFont);
  const TextExtents te = page.measure(title, kChartFont);
  page.text({f.left + f.w / 2 - te.width / 2, f.top - 6}, title, kChartFont);
  const TextExtents ye = page.measure(y_label, kChartFont);
  page.text({f.left - 5 - widest - 6, f.top + f.h / 2 + ye.width / 2}, y_label, kChartFont,
            colors::black, TextDirection::up);
}

void draw_series(Page& page, const ChartFrame& f, const Series& s, const SeriesStyle& style,
                 SeriesPart part) {
  for (std::size_t k = 0; k < s.x.size(); ++k) {
    const double x = f.X(s.x[k]) + style.offset_pt;
    if (part != SeriesPart::markers && std::isfinite(s.lo[k]) && std::isfinite(s.hi[k])) {
      Path bar = segment(x, f.Y(s.lo[k]), x, f.Y(s.hi[k]));
      for (double end : {s.lo[k], s.hi[k]})
        bar.move_to({x - 2, f.Y(end)}).line_to({x + 2, f.Y(end)});
      page.stroke(bar, chart_stroke(style.colour, 0.75));
    }
    if (part == SeriesPart::bars) continue;
    if (part == SeriesPart::markers && !(s.y[k] >= f.y_min && s.y[k] <= f.y_max)) continue;
    draw_marker(page, x, f.Y(s.y[k]), style, k < s.open.size() && s.open[k]);
  }
}

void draw_legend_item(Page& page, double x, double baseline, const LegendItem& item) {
  const double cy = baseline - 3;
  switch (item.kind) {
    case LegendItem::Kind::marker:
      draw_marker(page, x + 4, cy, item.style, false);
      break;
    case LegendItem::Kind::band:
      page.fill(Path().rectangle({x - 1, cy - 3, 10, 6}), item.style.colour);
      break;
    case LegendItem::Kind::dashed_line:
      page.stroke(segment(x - 1, cy, x + 9, cy), chart_stroke(item.style.colour, 0.9, {3, 2}));
      break;
    case LegendItem::Kind::text:
      break;
  }
  page.text({x + 12, baseline}, item.text, kChartFont);
}

void draw_target_line(Page& page, const ChartFrame& f, double y, const Color& colour) {
  page.stroke(segment(f.left, f.Y(y), f.left + f.w, f.Y(y)), chart_stroke(colour, 0.9, {3, 2}));
}

void draw_band(Page& page, const ChartFrame& f, double y_lo, double y_hi, const Color& colour) {
  page.fill(Path().rectangle({f.left, f.Y(y_hi), f.w, f.Y(y_lo) - f.Y(y_hi)}), colour);
}

void write_chart(const std::filesystem::path& output, double width, double height,
                 const std::function<void(Page&)>& draw) {
  const Format format = format_for(output, "-o");
  AtomicOutput out(output, "-o");
  {
    Page page(out.temp_path(), format, width, height, 300);
    draw(page);
    page.finish();
  }
  out.commit();
}

}  // namespace tridem::app::plot
