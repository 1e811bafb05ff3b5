// The x-y charts on the drawing API (apps/plot/chart.hpp): a chart page has the size asked for,
// its series, bands and lines sit at their values, and what lies outside the frame is cut.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "common/errors.hpp"
#include "plot/chart.hpp"
#include "simulate_test_util.hpp"

namespace fs = std::filesystem;
using namespace tridem::app::plot;

namespace {

constexpr double kPxPerPt = 300.0 / 72.0;  // charts are written at 300 dpi

fs::path temp_file(const std::string& name) {
  return fs::temp_directory_path() / ("tridem_chart_" + std::to_string(::getpid()) + "_" + name);
}

bool near(const Color& a, const Color& b, double tol = 0.03) {
  return std::abs(a.r - b.r) < tol && std::abs(a.g - b.g) < tol && std::abs(a.b - b.b) < tol;
}

// The pixel at page point (x, y).
Color at_pt(const Raster& r, double x, double y) {
  return r.at(static_cast<int>(x * kPxPerPt), static_cast<int>(y * kPxPerPt));
}

const ChartFrame kFrame{40, 20, 200, 100, 0, 10, 0, 10};
const Color kBand{0.95, 0.60, 0.15, 1};

void draw_test_chart(Page& page) {
  draw_frame(page, kFrame, "title", "x label", "y label");
  const Page::Clip clip = page.clip(kFrame.area());
  draw_band(page, kFrame, 7, 9, kBand);
  draw_target_line(page, kFrame, 2, colors::green);
  Series s;
  s.x = {5, 8};
  s.y = {5, 10.1};  // the second point's marker straddles the frame's top
  s.lo = {3, NAN};
  s.hi = {6, NAN};
  draw_series(page, kFrame, s, SeriesStyle{Marker::square, true, colors::red, 0});
}

}  // namespace

TEST_CASE("chart: series, bands and lines sit at their values, cut to the frame", "[apps][plot]") {
  const fs::path p = temp_file("chart.png");
  write_chart(p, 260, 150, draw_test_chart);
  const Raster r = read_png(p);
  fs::remove(p);
  CHECK(r.width == static_cast<int>(std::ceil(260 * kPxPerPt)));
  CHECK(r.height == static_cast<int>(std::ceil(150 * kPxPerPt)));
  // The point (5, 5) at the frame's centre, its bar from 3 to 6 above and below it.
  CHECK(kFrame.X(5) == Approx(140));
  CHECK(kFrame.Y(5) == Approx(70));
  CHECK(near(at_pt(r, 140, 70), colors::red));
  CHECK(near(at_pt(r, 140, kFrame.Y(3.3)), colors::red));  // the bar
  CHECK(near(at_pt(r, 145, kFrame.Y(3.3)), colors::white));
  CHECK(near(at_pt(r, 100, kFrame.Y(8)), kBand));  // the band from 7 to 9
  CHECK(near(at_pt(r, 100, kFrame.Y(6.5)), colors::white));
  CHECK(near(at_pt(r, 100.8, kFrame.Y(2)), colors::green));  // a dash of the target line
  // The point at y = 10.1 is cut at the frame: its marker spans page y 16.5 to 21.5.
  CHECK(kFrame.Y(10.1) == Approx(19));
  CHECK(near(at_pt(r, kFrame.X(8), 18), colors::white));
  CHECK(near(at_pt(r, kFrame.X(8), 20.8), colors::red));
  // The frame itself, and tick labels left of it.
  CHECK(near(at_pt(r, 40, 60), colors::black, 0.3));
  bool label = false;
  for (double x = 20; x < 36; x += 0.25) label = label || at_pt(r, x, kFrame.Y(5) - 0.5).r < 0.5;
  CHECK(label);
}

TEST_CASE("chart: a log x axis, SVG pages, bad extensions", "[apps][plot]") {
  const ChartFrame f{40, 20, 200, 100, 0.01, 1, 0, 1, true};
  CHECK(f.X(0.1) == Approx(140));  // a decade is half the width
  CHECK(f.X(1) == Approx(240));
  const fs::path svg = temp_file("chart.svg");
  write_chart(svg, 260, 150, [&](Page& page) { draw_frame(page, f, "log", "x", "y"); });
  CHECK(tridem_test::slurp(svg).find("<svg") != std::string::npos);
  fs::remove(svg);
  const fs::path gif = temp_file("chart.gif");
  CHECK_THROWS_AS(write_chart(gif, 260, 150, draw_test_chart), tridem::app::InputError);
  CHECK_FALSE(fs::exists(gif));
}
