// The cairo canvas: equal aspect, format by extension, and real PNG/SVG/PDF files.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/errors.hpp"
#include "plot/canvas.hpp"

namespace fs = std::filesystem;
using namespace tridem::app::plot;

namespace {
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
  c.text({0, -5}, "tip", 0, 0.5, 0.5);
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
