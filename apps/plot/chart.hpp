#pragma once
// x-y charts on a plot::Page (plot/page.hpp), for the study figures' p/s and calibration panels:
// a plot area with its ticks and labels, series of points with error bars, target bands and
// lines, legend entries, and the page written as PNG (300 dpi), SVG or PDF. Coordinates are page
// points. Chart lines keep square ends and mitred corners (LineCap::butt, LineJoin::miter).
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "plot/page.hpp"

namespace tridem::app::plot {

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
  Color colour = colors::black;
  double offset_pt = 0;
};

// A tick step of about span / target: 1, 2, 2.5 or 5 times a power of ten.
double nice_step(double span, int target);

// A chart's plot area on the page [points] and the ranges it shows; a log x axis when log_x.
struct ChartFrame {
  double left, top, w, h;
  double x_min, x_max, y_min, y_max;
  bool log_x = false;
  [[nodiscard]] double X(double x) const;
  [[nodiscard]] double Y(double y) const;
  [[nodiscard]] Rect area() const { return {left, top, w, h}; }
};

// A chart line of `width_pt` (square ends, mitred corners).
[[nodiscard]] Stroke chart_stroke(const Color& colour, double width_pt,
                                  std::vector<double> dash_pt = {});

// A marker centred at page (x, y): 5 points across, 0.75-point outline; open markers are white
// inside (the bar does not show through).
void draw_marker(Page& page, double x, double y, const SeriesStyle& s, bool open);

// The frame, its ticks and tick labels (x: 1-2-5 per decade on a log axis), the x label below,
// the title above and the y label rotated left of the tick labels, in 8-point text. Nothing is
// cut: the caller leaves ~40 points below, ~16 above and ~30 left.
void draw_frame(Page& page, const ChartFrame& f, const std::string& title,
                const std::string& x_label, const std::string& y_label);

// The points of a series with their bars (lo to hi, none where either end is NaN); the caller
// clips the bars to the frame (page.clip(f.area())). A marker on the frame's edge (p/s = 0 on a
// bound) would be cut in half there, so callers draw the bars clipped and then the markers
// unclipped: SeriesPart::markers draws only the points inside the frame's y range.
enum class SeriesPart { all, bars, markers };
void draw_series(Page& page, const ChartFrame& f, const Series& s, const SeriesStyle& style,
                 SeriesPart part = SeriesPart::all);

// One legend entry: its symbol centred 3 points above the text's baseline at x + 4, the text
// from x + 12.
struct LegendItem {
  enum class Kind { marker, band, dashed_line, text } kind = Kind::marker;
  SeriesStyle style;  // marker: the series' look; band and line: the colour; text: no symbol
  std::string text;
};
void draw_legend_item(Page& page, double x, double baseline, const LegendItem& item);

// A dashed horizontal line across the frame at y (a target value).
void draw_target_line(Page& page, const ChartFrame& f, double y, const Color& colour);
// A band across the frame from y_lo to y_hi (a target range); the caller clips to the frame.
void draw_band(Page& page, const ChartFrame& f, double y_lo, double y_hi, const Color& colour);

// Draws a chart page of width x height points with `draw` (white background) and writes it to
// `output` (PNG at 300 dpi, SVG or PDF by extension; else an InputError naming -o), atomically.
void write_chart(const std::filesystem::path& output, double width, double height,
                 const std::function<void(Page&)>& draw);

}  // namespace tridem::app::plot
