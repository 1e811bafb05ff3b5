#include "plot/trishear_figure.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "common/format.hpp"
#include "plot/canvas.hpp"
#include "trishear/angles.hpp"

namespace tridem::app {

namespace {

// Polyline per bed, points in input order.
std::map<int, Eigen::Matrix2Xd> by_bed(const Eigen::Matrix2Xd& xy, const std::vector<int>& bed) {
  std::map<int, std::vector<Eigen::Index>> idx;
  for (Eigen::Index i = 0; i < xy.cols(); ++i) idx[bed[static_cast<std::size_t>(i)]].push_back(i);
  std::map<int, Eigen::Matrix2Xd> out;
  for (const auto& [b, cols] : idx) {
    Eigen::Matrix2Xd m(2, static_cast<Eigen::Index>(cols.size()));
    for (std::size_t k = 0; k < cols.size(); ++k)
      m.col(static_cast<Eigen::Index>(k)) = xy.col(cols[k]);
    out.emplace(b, std::move(m));
  }
  return out;
}

}  // namespace

void draw_trishear_figure(const TrishearFigure& fig, const std::filesystem::path& file,
                          const std::filesystem::path& target) {
  using namespace plot;
  const auto& p = fig.params;
  const Eigen::Vector2d tip0(p.tip_x, p.tip_y);
  const Eigen::Vector2d tip1 = trishear::tip_position(p, fig.slip);
  const Eigen::Vector2d dir(std::cos(p.fault_angle), std::sin(p.fault_angle));

  // Box: every point and both tips, padded.
  double x0 = std::min(tip0.x(), tip1.x()), x1 = std::max(tip0.x(), tip1.x());
  double y0 = std::min(tip0.y(), tip1.y()), y1 = std::max(tip0.y(), tip1.y());
  for (const Eigen::Matrix2Xd* m : {&fig.input, &fig.output}) {
    if (m->cols() == 0) continue;
    x0 = std::min(x0, m->row(0).minCoeff());
    x1 = std::max(x1, m->row(0).maxCoeff());
    y0 = std::min(y0, m->row(1).minCoeff());
    y1 = std::max(y1, m->row(1).maxCoeff());
  }
  const double pad = 0.05 * std::max(x1 - x0, y1 - y0) + 1.0;
  const Box box{x0 - pad, x1 + pad, y0 - pad, y1 + pad};
  const double diag = std::hypot(box.x_max - box.x_min, box.y_max - box.y_min);

  Layout layout;
  const bool growth =
      !fig.bed.empty() && *std::max_element(fig.bed.begin(), fig.bed.end()) >= fig.first_growth_bed;
  std::vector<Canvas::LegendEntry> legend = {
      {"deformed beds (alternating)", Stroke{colors::blue, 1.0, {}}, false, {}, colors::red},
      {"undeformed beds", Stroke{colors::grey, 0.5, {1.5, 1.5}}, false, {}},
      {"fault", Stroke{colors::black, 1.5, {}}, false, {}},
      {"final trishear zone", {}, true, Color{0.95, 0.85, 0.55, 0.8}}};
  if (growth)
    legend.insert(legend.begin() + 1, {"growth beds, laid flat (alternating)",
                                       Stroke{colors::green, 1.0, {}},
                                       false,
                                       {},
                                       colors::orange});
  layout.margin_bottom_pt += Canvas::legend_height_below(legend, layout.plot_width_pt, layout) + 4;
  Canvas c(file, Canvas::format_for(target, "--plot"), box, layout);

  // Final trishear zone: the triangle between y = +-m x of the tip frame at the deformed tip.
  const double half = p.apex_angle / 2;
  auto ray = [&](double angle) {
    return Eigen::Vector2d(tip1 + diag * Eigen::Vector2d(std::cos(p.fault_angle + angle),
                                                         std::sin(p.fault_angle + angle)));
  };
  Eigen::Matrix2Xd zone(2, 3);
  zone.col(0) = tip1;
  zone.col(1) = ray(half);
  zone.col(2) = ray(-half);
  c.polygon(zone, Color{0.95, 0.85, 0.55, 0.45});
  const Stroke zone_edge{Color{0.75, 0.55, 0.1, 1}, 0.5, {2, 2}};
  for (int k = 1; k <= 2; ++k) {
    Eigen::Matrix2Xd edge(2, 2);
    edge.col(0) = tip1;
    edge.col(1) = zone.col(k);
    c.polyline(edge, zone_edge);
  }

  // Beds: the undeformed state in grey, the deformed state in alternating colours.
  const Eigen::Matrix2Xd& undeformed = fig.backward ? fig.output : fig.input;
  const Eigen::Matrix2Xd& deformed = fig.backward ? fig.input : fig.output;
  for (const auto& [b, pts] : by_bed(undeformed, fig.bed))
    c.polyline(
        pts,
        Stroke{b >= fig.first_growth_bed ? colors::light_grey : colors::grey, 0.5, {1.5, 1.5}});
  const Color bed_colors[2] = {colors::blue, colors::red};
  const Color growth_colors[2] = {colors::green, colors::orange};
  for (const auto& [b, pts] : by_bed(deformed, fig.bed)) {
    const Color& color =
        b >= fig.first_growth_bed ? growth_colors[std::abs(b) % 2] : bed_colors[std::abs(b) % 2];
    if (pts.cols() == 1) c.markers(pts, 1.2, color);
    c.polyline(pts, Stroke{color, 1.0, {}});
  }

  // Fault: from below the box up to the final tip, and the initial tip marked.
  Eigen::Matrix2Xd fault(2, 2);
  fault.col(0) = tip0 - diag * dir;
  fault.col(1) = tip1;
  c.polyline(fault, Stroke{colors::black, 1.5, {}});
  Eigen::Matrix2Xd tips(2, 2);
  tips.col(0) = tip0;
  tips.col(1) = tip1;
  c.markers(tips, 2.0, colors::black);

  c.axes("x [length]", "y [length]");
  const double deg = trishear::kDegreesPerRadian;
  auto g = [](double v) { return fmt::general(v, 6); };  // printf's %g
  c.title(std::string("trishear ") + (fig.backward ? "restoration" : "forward") + ": dip " +
          g(p.fault_angle * deg) + "\u00b0, apex " + g(p.apex_angle * deg) + "\u00b0, p/s " +
          g(p.ps) + ", s " + g(p.s) + ", slip " + g(fig.slip));
  c.legend(legend, Canvas::Place::below);
  c.finish();
}

}  // namespace tridem::app
