// The drawing API (apps/plot/page.hpp) and the world canvas on it: fills, strokes, clips and text
// land on the pixels they should; equal aspect, format by extension, real PNG/SVG/PDF files.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/errors.hpp"
#include "plot/canvas.hpp"

namespace fs = std::filesystem;
using namespace tridem::app::plot;

namespace {
fs::path temp_file(const std::string& name) {
  return fs::temp_directory_path() / ("tridem_page_" + std::to_string(::getpid()) + "_" + name);
}

bool near(const Color& a, const Color& b, double tol = 0.02) {
  return std::abs(a.r - b.r) < tol && std::abs(a.g - b.g) < tol && std::abs(a.b - b.b) < tol &&
         std::abs(a.a - b.a) < tol;
}

// The ink's bounding box [pixels] of the pixels darker than mid-grey: x0, y0, x1, y1.
std::array<int, 4> dark_box(const Raster& r) {
  std::array<int, 4> box = {r.width, r.height, -1, -1};
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x)
      if (r.at(x, y).r < 0.5) {
        box[0] = std::min(box[0], x), box[1] = std::min(box[1], y);
        box[2] = std::max(box[2], x), box[3] = std::max(box[3], y);
      }
  return box;
}

std::string head_bytes(const fs::path& p, std::size_t n) {
  std::ifstream in(p, std::ios::binary);
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

void draw_everything(Canvas& c) {
  Eigen::Matrix2Xd line(2, 3);
  line << -40, 0, 40, 5, 8, 12;
  c.polygon(line, colors::sand);
  c.polyline(line, Stroke{colors::blue, 1.0, {3, 2}});
  Eigen::Matrix2Xd centres = Eigen::Matrix2Xd::Random(2, 2000) * 30;
  std::vector<int> idx(2000);
  for (int i = 0; i < 2000; ++i) idx[static_cast<std::size_t>(i)] = i % 2;
  c.circles(centres, {0.5}, idx, {colors::orange, colors::blue});
  c.markers(centres.leftCols(10), 1.5, colors::red);
  c.arrow({0, 0}, {10, 5}, Stroke{colors::red, 0.75, {}});
  c.text({0, -5}, "tip", anchors::centre);
  c.axes("x [length]", "y [length]");
  c.title("canvas test");
  c.scale_bar(10, "10 units");
  c.legend({{"bed", Stroke{colors::blue, 1.0, {}}, false, {}}, {"zone", {}, true, colors::sand}});
  c.legend({{"fault", Stroke{colors::black, 1.5, {}}, false, {}}}, Canvas::Place::bottom_right);
  c.legend(
      {{"a", {}, true, colors::red}, {"b", {}, true, colors::green}, {"c", {}, true, colors::blue}},
      Canvas::Place::below);
}
}  // namespace

TEST_CASE("canvas: one world unit has the same length along x and y", "[apps][plot]") {
  const fs::path p =
      fs::temp_directory_path() / ("tridem_canvas_aspect_" + std::to_string(::getpid()) + ".png");
  Canvas c(p, Format::png, Box{-50, 50, -10, 30});
  const Eigen::Vector2d o = c.to_page({0, 0}), ex = c.to_page({1, 0}), ey = c.to_page({0, 1});
  CHECK((ex - o).norm() == Approx((ey - o).norm()).epsilon(1e-12));
  CHECK(ey.y() < o.y());                          // y up on the page
  CHECK(c.page_height_pt() < c.page_width_pt());  // 100 x 40 box is landscape
}

TEST_CASE("canvas: format comes from the extension, others are input errors", "[apps][plot]") {
  CHECK(Canvas::format_for("a.png", "--plot") == Format::png);
  CHECK(Canvas::format_for("dir/a.SVG", "--plot") == Format::svg);
  CHECK(Canvas::format_for("a.pdf", "--plot") == Format::pdf);
  REQUIRE_THROWS_AS(Canvas::format_for("a.jpg", "--plot"), tridem::app::InputError);
  REQUIRE_THROWS_WITH(Canvas::format_for("a.jpg", "--plot"), Catch::StartsWith("--plot = a.jpg"));
  REQUIRE_THROWS_AS(Canvas("x.png", Format::png, Box{0, 0, 0, 1}), std::invalid_argument);
}

TEST_CASE("canvas: writes valid PNG, SVG and PDF files", "[apps][plot]") {
  const std::string stem =
      (fs::temp_directory_path() / ("tridem_canvas_" + std::to_string(::getpid()))).string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {".png", "\x89PNG"}, {".svg", "<?xml"}, {".pdf", "%PDF"}};
  for (const auto& [ext, magic] : cases) {
    const fs::path p = stem + ext;
    {
      Canvas c(p, Canvas::format_for(p, "--plot"), Box{-50, 50, -10, 30});
      draw_everything(c);
      c.finish();
    }
    INFO(p);
    REQUIRE(fs::exists(p));
    CHECK(fs::file_size(p) > 1000);
    CHECK(head_bytes(p, magic.size()) == magic);
    fs::remove(p);
  }
}

TEST_CASE("page: fills, strokes and clips land on their pixels", "[apps][plot]") {
  const fs::path p = temp_file("fill.png");
  {
    Page page(p, Format::png, 100, 50, 72);  // 72 dpi: one pixel per point
    page.fill(Path().rectangle({10, 10, 20, 20}), colors::red);
    {
      const Page::Clip clip = page.clip({50, 0, 50, 50});
      page.fill(Path().rectangle({0, 0, 100, 50}), colors::blue);  // only the right half
    }
    page.stroke(Path().move_to({5, 45}).line_to({45, 45}), Stroke{colors::green, 3, {}});
    page.fill_and_stroke(Path().circle({75, 25}, 10), colors::white, Stroke{colors::black, 2, {}});
    page.finish();
  }
  const Raster r = read_png(p);
  fs::remove(p);
  CHECK(r.width == 100);
  CHECK(r.height == 50);
  CHECK(near(r.at(20, 20), colors::red));
  CHECK(near(r.at(5, 5), colors::white));  // outside the fill, left of the clip
  CHECK(near(r.at(40, 20), colors::white));
  CHECK(near(r.at(60, 5), colors::blue));    // the clipped fill
  CHECK(near(r.at(25, 45), colors::green));  // the stroke, 3 points wide about y = 45
  CHECK(near(r.at(25, 40), colors::white));
  CHECK(near(r.at(75, 25), colors::white));  // the circle's fill
  CHECK(near(r.at(84, 25), colors::black));  // its outline, 2 points wide about x = 85
  CHECK(near(r.at(98, 48), colors::blue));   // the clip ended with its guard: blue under all
}

TEST_CASE("page: text sits where its anchor puts its ink", "[apps][plot]") {
  const fs::path p = temp_file("text.png");
  TextExtents e;
  {
    Page page(p, Format::png, 200, 100, 72);
    e = page.measure("HHHH", Font{20});
    page.text({100, 50}, "HHHH", Font{20}, anchors::centre);
    page.finish();
  }
  const std::array<int, 4> box = dark_box(read_png(p));
  CHECK(e.width > 30);
  CHECK(e.height > 10);
  CHECK((box[0] + box[2]) / 2.0 == Approx(100).margin(1.5));  // centred on the point
  CHECK((box[1] + box[3]) / 2.0 == Approx(50).margin(1.5));
  CHECK(box[2] - box[0] == Approx(e.width).margin(4));
  // The same text turned up: taller than wide, its baseline at x = 100, reading from y = 80 up.
  {
    Page page(p, Format::png, 200, 100, 72);
    page.text({100, 80}, "HHHH", Font{20}, colors::black, TextDirection::up);
    page.finish();
  }
  const std::array<int, 4> up = dark_box(read_png(p));
  fs::remove(p);
  CHECK(up[3] - up[1] == Approx(e.width).margin(4));
  CHECK(up[2] - up[0] == Approx(e.height).margin(2));
  CHECK(up[2] <= 100);
  CHECK(up[3] <= 80);
  CHECK(up[3] >= 77);
}

TEST_CASE("page: bad sizes and unreadable PNGs are errors", "[apps][plot]") {
  CHECK_THROWS_AS(Page(temp_file("bad.png"), Format::png, 0, 10), std::invalid_argument);
  CHECK_THROWS_AS(Page(temp_file("bad.png"), Format::png, 10, NAN), std::invalid_argument);
  CHECK_THROWS_AS(read_png(temp_file("missing.png")), std::runtime_error);
  CHECK_FALSE(fs::exists(temp_file("bad.png")));
  const std::vector<TextExtents> e = measure_texts({"wide text", "w"}, Font{8});
  REQUIRE(e.size() == 2);
  CHECK(e[0].advance > e[1].advance);
}
