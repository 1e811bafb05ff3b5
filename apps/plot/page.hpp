#pragma once
// The one drawing API of the figures, over cairo: a page measured in points (1/72 inch, x right,
// y down), drawn with typed colours, strokes, paths and text, and written as PNG (at a given
// dpi), SVG or PDF. Two layers sit on it: plot::Canvas (plot/canvas.hpp: world coordinates at
// equal scales, axes, legends, colour bars) and the x-y charts (plot/chart.hpp). Only page.cpp
// calls cairo.
//
// Usage: Page p(temp_path, format_for(target, "-o"), width_pt, height_pt); draw...; p.finish();
// then commit the AtomicOutput. Nothing is written before finish().
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace tridem::app::plot {

struct Color {
  double r = 0, g = 0, b = 0, a = 1;
};

namespace colors {
inline constexpr Color black{0, 0, 0, 1};
inline constexpr Color white{1, 1, 1, 1};
inline constexpr Color grey{0.55, 0.55, 0.55, 1};
inline constexpr Color light_grey{0.82, 0.82, 0.82, 1};
inline constexpr Color red{0.80, 0.10, 0.10, 1};
inline constexpr Color blue{0.12, 0.30, 0.70, 1};
inline constexpr Color orange{0.95, 0.60, 0.15, 1};
inline constexpr Color sand{0.93, 0.84, 0.60, 1};
inline constexpr Color green{0.20, 0.55, 0.25, 1};
}  // namespace colors

// How line ends and corners are drawn: the world figures round both (plot::Canvas), the charts
// keep square ends and mitred corners.
enum class LineCap { round, butt };
enum class LineJoin { round, miter };

struct Stroke {
  Color color = colors::black;
  double width_pt = 0.75;
  std::vector<double> dash_pt = {};  // empty = solid
  LineCap cap = LineCap::round;
  LineJoin join = LineJoin::round;
};

// A rectangle on the page [points]: left, top, width, height.
struct Rect {
  double x = 0, y = 0, w = 0, h = 0;
};

// A path on the page [points]: sub-paths of straight segments, rectangles and circles. Built
// once, then filled and/or stroked by a Page.
class Path {
 public:
  Path& move_to(const Eigen::Vector2d& p);
  Path& line_to(const Eigen::Vector2d& p);
  Path& close();
  Path& rectangle(const Rect& r);
  Path& circle(const Eigen::Vector2d& centre, double radius);  // a sub-path of its own
  [[nodiscard]] bool empty() const { return ops_.empty(); }

 private:
  friend class Page;
  enum class Kind : unsigned char { move, line, close, rectangle, circle };
  struct Op {
    Kind kind;
    double a = 0, b = 0, c = 0, d = 0;
  };
  std::vector<Op> ops_;
};

// The one typeface of the figures (sans-serif, regular) at a size.
struct Font {
  double size_pt = 8;
};

// A text's ink box relative to its origin on the baseline (y down): the ink spans x_bearing to
// x_bearing + width and y_bearing to y_bearing + height; the next text would start at advance.
struct TextExtents {
  double x_bearing = 0, y_bearing = 0, width = 0, height = 0, advance = 0;
};

// Where a text sits relative to the point given: x is the fraction of its ink width left of the
// point (0 = the ink starts there, 0.5 = centred, 1 = ends there), y the fraction of its ink
// height below it (0 = the ink's bottom at the point, 1 = its top).
struct TextAnchor {
  double x = 0, y = 0;
};
namespace anchors {
inline constexpr TextAnchor bottom_left{0, 0};
inline constexpr TextAnchor top_left{0, 1};
inline constexpr TextAnchor centre{0.5, 0.5};
}  // namespace anchors

// Text reads left to right, or bottom to top (turned a quarter left: a y-axis label).
enum class TextDirection { right, up };

enum class Format { png, svg, pdf };

// Format from the extension of `target` (.png, .svg, .pdf, case-insensitive); anything else is
// an InputError naming `field`.
[[nodiscard]] Format format_for(const std::filesystem::path& target, const std::string& field);

class Page {
 public:
  // A white page of width x height points, to be written to `file` in `format` (PNG: png_dpi
  // pixels per inch, the pixel size rounded up). Throws std::invalid_argument for a size that is
  // not positive and finite, std::runtime_error naming the file when cairo cannot create it.
  Page(std::filesystem::path file, Format format, double width_pt, double height_pt,
       double png_dpi = 300);
  ~Page();
  Page(const Page&) = delete;
  Page& operator=(const Page&) = delete;

  [[nodiscard]] double width_pt() const { return width_pt_; }
  [[nodiscard]] double height_pt() const { return height_pt_; }

  // A fill without antialiasing (antialias false) covers whole pixels of a PNG in one colour.
  void fill(const Path& path, const Color& color, bool antialias = true);
  // PNG pixels per point; 0 for the vector formats.
  [[nodiscard]] double pixels_per_pt() const { return format_ == Format::png ? px_per_pt_ : 0; }
  void stroke(const Path& path, const Stroke& stroke);
  void fill_and_stroke(const Path& path, const Color& fill, const Stroke& outline);

  [[nodiscard]] TextExtents measure(const std::string& text, const Font& font);
  // Text whose baseline starts at `origin`.
  void text(const Eigen::Vector2d& origin, const std::string& text, const Font& font,
            const Color& color = colors::black, TextDirection direction = TextDirection::right);
  // Text placed by its ink box (TextAnchor) at `at`, reading right.
  void text(const Eigen::Vector2d& at, const std::string& text, const Font& font,
            const TextAnchor& anchor, const Color& color = colors::black);

  // Everything drawn while the returned guard lives is cut to `area`; guards nest.
  class Clip {
   public:
    ~Clip();
    Clip(const Clip&) = delete;
    Clip& operator=(const Clip&) = delete;

   private:
    friend class Page;
    Clip(Page& page, const Rect& area);
    Page& page_;
  };
  [[nodiscard]] Clip clip(const Rect& area) { return Clip(*this, area); }

  // Writes the file; throws std::runtime_error naming the file on failure.
  void finish();

 private:
  void add_path(const Path& path);
  void set_color(const Color& c);
  void set_stroke(const Stroke& s);

  std::filesystem::path file_;
  Format format_;
  double width_pt_ = 0, height_pt_ = 0, px_per_pt_ = 1;
  struct Context;  // the cairo surface and its drawing context (page.cpp)
  std::unique_ptr<Context> context_;
  bool finished_ = false;
};

// Every text drawn on any page while a TextLog lives (on this thread), with its ink box on the
// page [points] and the page's size: tests check that no figure's text leaves its canvas. One
// log at a time; nothing is recorded without one.
struct PlacedText {
  std::string text;
  Rect ink;
  double page_width_pt = 0, page_height_pt = 0;
};
class TextLog {
 public:
  TextLog();
  ~TextLog();
  TextLog(const TextLog&) = delete;
  TextLog& operator=(const TextLog&) = delete;
  [[nodiscard]] const std::vector<PlacedText>& texts() const { return texts_; }
  void clear() { texts_.clear(); }

 private:
  friend class Page;
  std::vector<PlacedText> texts_;
};

// Texts' extents measured before any page exists (layout: how much room a legend needs), on one
// unscaled scratch surface.
[[nodiscard]] std::vector<TextExtents> measure_texts(const std::vector<std::string>& texts,
                                                     const Font& font);

// A PNG read back (tests): pixel (x, y) from the top left.
struct Raster {
  int width = 0, height = 0;
  std::vector<std::uint32_t> argb;  // premultiplied 0xAARRGGBB, row by row
  [[nodiscard]] Color at(int x, int y) const;
};
// Throws std::runtime_error naming the file when it is not a readable PNG.
[[nodiscard]] Raster read_png(const std::filesystem::path& file);

// `--width-px` of every figure: refused outside [200, 20000] pixels (an InputError naming it).
void check_width_px(int width_px);

}  // namespace tridem::app::plot
