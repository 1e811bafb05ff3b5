#pragma once
// A figure in world (model length) coordinates with equal aspect, drawn on a plot::Page
// (plot/page.hpp): one world unit is the same length along x and y, so folds are drawn without
// vertical exaggeration. The plot area sits inside margins that hold the axes, labels and title.
// Defaults are sized for a journal column (about 12 cm wide, 7-9 pt text, 0.75 pt lines).
//
// Usage: Canvas c(temp_path, Canvas::format_for(target, "--plot"), box); draw...; c.finish();
// then commit the AtomicOutput. Nothing is written before finish().
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "plot/page.hpp"

namespace tridem::app::plot {

struct Box {
  double x_min, x_max, y_min, y_max;
};

// Tick labels of an axis whose world coordinate is not the quantity shown (charts drawn on the
// equal-aspect canvas, e.g. a misfit map): label value = offset + factor * world.
struct AxisScale {
  double offset = 0, factor = 1;
};

// A vertical colour bar in the right margin, beside the plot area over its full height.
struct ColorBar {
  std::vector<Color> ramp;                            // bottom to top, drawn as equal bands
  std::vector<std::pair<double, std::string>> ticks;  // (fraction of the height in [0, 1], label)
  std::string label;                                  // drawn rotated, right of the tick labels
};

struct Layout {
  double plot_width_pt = 300;  // width of the plot area; its height follows from the aspect
  double margin_left_pt = 42;
  double margin_right_pt = 12;
  double margin_top_pt = 22;
  double margin_bottom_pt = 34;
  double font_pt = 8;
  double png_dpi = 300;             // PNG pixels per inch (SVG/PDF are vector, in points)
  double max_plot_height_pt = 900;  // refuse absurd aspect ratios
};

class Canvas {
 public:
  // plot::format_for (page.hpp).
  static Format format_for(const std::filesystem::path& target, const std::string& field) {
    return plot::format_for(target, field);
  }

  // Draws `world` (grown by nothing: pick the box you want shown) to `file` in `format`.
  // Throws std::invalid_argument for an empty or non-finite box.
  Canvas(std::filesystem::path file, Format format, const Box& world, const Layout& layout = {});

  // Data (clipped to the plot area). Points are columns of a 2 x N matrix, world units.
  void polyline(const Eigen::Matrix2Xd& points, const Stroke& stroke);
  void polygon(const Eigen::Matrix2Xd& points, const Color& fill, const Stroke* outline = nullptr);
  // Many discs in one path per colour: colour_index[i] picks palette[colour_index[i]]; discs with
  // a non-finite centre are left out.
  // radius in world units (one per disc, or a single value for all).
  void circles(const Eigen::Matrix2Xd& centres, const std::vector<double>& radius,
               const std::vector<int>& colour_index, const std::vector<Color>& palette);
  // Markers are clipped to the plot area unless `clip` is false (a point on the area's edge, e.g.
  // a fit on its bound, is then drawn whole).
  void markers(const Eigen::Matrix2Xd& centres, double radius_pt, const Color& fill,
               bool clip = true);
  // Open circles of `colour` (1.3 pt, on a white halo), so a marker under them stays visible.
  void rings(const Eigen::Matrix2Xd& centres, double radius_pt, const Color& colour,
             bool clip = true);
  // Arrow from `from` to `to` (world); head length in points.
  void arrow(const Eigen::Vector2d& from, const Eigen::Vector2d& to, const Stroke& stroke,
             double head_pt = 4);
  // Text at a world point, placed by its ink box (TextAnchor); the layout's font when none.
  void text(const Eigen::Vector2d& at, const std::string& label,
            const TextAnchor& anchor = anchors::bottom_left,
            const std::optional<Font>& font = std::nullopt, const Color& color = colors::black);

  // Furniture (not clipped).
  void axes(const std::string& x_label, const std::string& y_label,  // frame, ticks, labels
            const AxisScale& x_scale = {}, const AxisScale& y_scale = {});
  void title(const std::string& label);
  void scale_bar(double length_world, const std::string& label);  // bottom right, inside
  // Needs Layout::margin_right_pt >= color_bar_margin_pt(layout) (room for bar, ticks, label).
  void color_bar(const ColorBar& bar);
  [[nodiscard]] static double color_bar_margin_pt(const Layout& layout = {});
  struct LegendEntry {
    std::string label;
    Stroke line;          // drawn as a short line ...
    bool filled = false;  // ... or as a filled swatch of `fill`
    Color fill = colors::black;
    // Beds drawn in two alternating colours: the line's second half in this one.
    std::optional<Color> alternate = std::nullopt;
    // A point marker as the figure draws it, instead of a line or swatch: a disc of this
    // radius [points] filled with `fill` on a white rim, or (ring) an open circle of `fill`.
    double marker_pt = 0;
    bool ring = false;
  };
  enum class Place { top_left, top_right, bottom_left, bottom_right, below };
  // Boxed, inside the plot area at a corner, or `below` the x-axis label in rows that wrap at
  // the page width (reserve room with Layout::margin_bottom_pt; legend_height_below() says how
  // much a list of entries needs).
  void legend(const std::vector<LegendEntry>& entries, Place place = Place::top_left);
  [[nodiscard]] static double legend_height_below(std::size_t entries, double plot_width_pt,
                                                  const Layout& layout = {});
  // The same for entries of these labels, which may be wider than a column (a legend below wraps
  // into fewer, wider columns then).
  [[nodiscard]] static double legend_height_below(const std::vector<LegendEntry>& entries,
                                                  double plot_width_pt, const Layout& layout = {});

  // World -> figure points (for tests and custom drawing on page()).
  [[nodiscard]] Eigen::Vector2d to_page(const Eigen::Vector2d& world) const;
  [[nodiscard]] double page_width_pt() const { return page_.width_pt(); }
  [[nodiscard]] double page_height_pt() const { return page_.height_pt(); }
  // The plot area on the page [points].
  [[nodiscard]] Rect plot_area() const;
  [[nodiscard]] Page& page() { return page_; }

  // Writes the file; throws std::runtime_error naming the file on failure.
  void finish() { page_.finish(); }

 private:
  // The page's size and the scale, from the world box and the layout.
  struct Fit {
    double scale = 1;  // points per world unit
    double plot_h = 0, page_w = 0, page_h = 0;
  };
  static Fit fit(const Box& world, const Layout& layout);
  [[nodiscard]] Path path(const Eigen::Matrix2Xd& points, bool close) const;
  [[nodiscard]] Font font() const { return Font{layout_.font_pt}; }

  Box world_;
  Layout layout_;
  Fit fit_;
  Page page_;
};

}  // namespace tridem::app::plot
