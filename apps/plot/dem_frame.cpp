#include "plot/dem_frame.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "common/format.hpp"
#include "plot/canvas.hpp"

namespace tridem::app {

namespace {

constexpr double kMetresPerUnit = 250.0;  // Finch et al. (2003)
constexpr double kPngDpi = 300.0;

// Largest 1, 2 or 5 times a power of ten not above `v` (scale-bar lengths).
double nice_floor(double v) {
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= v) return m * p;
  return p;
}

}  // namespace

plot::Color bed_color(int bed) {
  return bed % 2 == 0 ? dem_palette::bed_light : dem_palette::bed_dark;
}

namespace {

// A layer's shade of a bed colour: strength s in [0, 1] (0 the weakest layer's breaking strain, 1
// the strongest's) from half-way to white (weak) to 35 % towards black (strong).
plot::Color layer_shade(plot::Color c, double s) {
  const double to_white = 0.5 * (1.0 - s), to_black = 0.35 * s;
  const auto mix = [&](double v) { return (v + (1.0 - v) * to_white) * (1.0 - to_black); };
  return {mix(c.r), mix(c.g), mix(c.b), c.a};
}

// Each layer's strength in [0, 1] by breaking strain (0.5 for all when they are equal).
std::vector<double> layer_strengths(const RunData& run) {
  double lo = INFINITY, hi = -INFINITY;
  for (const RunLayer& l : run.layers)
    lo = std::min(lo, l.breaking_strain), hi = std::max(hi, l.breaking_strain);
  std::vector<double> s;
  for (const RunLayer& l : run.layers)
    s.push_back(hi > lo ? (l.breaking_strain - lo) / (hi - lo) : 0.5);
  return s;
}

}  // namespace

DiscColors disc_colors(const RunData& run) {
  DiscColors c;
  c.palette = {dem_palette::bed_light, dem_palette::bed_dark, dem_palette::welded,
               dem_palette::growth_light, dem_palette::growth_dark};
  const bool layered = !run.layers.empty() && run.layer.size() == run.bed.size();
  if (layered)
    for (double s : layer_strengths(run)) {
      c.palette.push_back(layer_shade(dem_palette::bed_light, s));
      c.palette.push_back(layer_shade(dem_palette::bed_dark, s));
    }
  c.index.resize(run.bed.size());
  for (std::size_t i = 0; i < run.bed.size(); ++i) {
    const int parity = run.bed[i] % 2 == 0 ? 0 : 1;
    const bool growth = i < run.deposited_step.size() && run.deposited_step[i] >= 0;
    c.index[i] = i < run.kind.size() && run.kind[i] != 0 ? 2
                 : growth                                ? 3 + parity
                 : layered                               ? 5 + 2 * run.layer[i] + parity
                                                         : parity;
  }
  return c;
}

std::vector<plot::Canvas::LegendEntry> layer_legend(const RunData& run) {
  if (run.layers.empty()) return {};
  const std::vector<double> s = layer_strengths(run);
  const auto [weak, strong] = std::minmax_element(s.begin(), s.end());
  const auto eps_b = [&](auto layer) {
    return fmt::general(run.layers[static_cast<std::size_t>(layer - s.begin())].breaking_strain, 3);
  };
  return {{"weak layer, eps_b " + eps_b(weak), plot::Stroke{}, true,
           layer_shade(dem_palette::bed_light, *weak)},
          {"strong layer, eps_b " + eps_b(strong), plot::Stroke{}, true,
           layer_shade(dem_palette::bed_light, *strong)}};
}

void draw_dem_discs(plot::Canvas& canvas, const RunData& run, const RunFrame& f) {
  // Basement blocks, from the outlines stored with the frame.
  const plot::Stroke edge{plot::colors::black, 0.5, {}};
  if (f.footwall_outline.cols() >= 3)
    canvas.polygon(f.footwall_outline, dem_palette::footwall, &edge);
  if (f.hanging_wall_outline.cols() >= 3)
    canvas.polygon(f.hanging_wall_outline, dem_palette::hanging_wall, &edge);

  // Discs by bed in two alternating colours (shaded by layer), growth beds in two greens; welded
  // discs grey. Growth discs not yet deposited at the frame have NaN positions: circles skips them.
  std::vector<double> radius(run.radius.data(), run.radius.data() + run.radius.size());
  DiscColors colors = disc_colors(run);
  colors.index.resize(static_cast<std::size_t>(f.position.cols()), 0);
  canvas.circles(f.position, radius, colors.index, colors.palette);
}

long resolve_frame(const RunData& run, const std::string& frame) {
  if (run.frames.empty()) throw input_error("--frame", frame, "the run file holds no frames");
  if (frame == "last") return run.frames.rbegin()->first;
  long step = -1;
  const auto [end, ec] = std::from_chars(frame.data(), frame.data() + frame.size(), step);
  std::string stored;
  for (const auto& [s, f] : run.frames) stored += (stored.empty() ? "" : ", ") + std::to_string(s);
  if (ec != std::errc{} || end != frame.data() + frame.size() || run.frames.count(step) == 0)
    throw input_error("--frame", frame, "must be a stored frame step or last; stored: " + stored);
  return step;
}

void plot_dem_frame(const RunData& run, const DemFramePlot& options,
                    const std::filesystem::path& output) {
  const plot::Format format = plot::Canvas::format_for(output, "-o");
  plot::check_width_px(options.width_px);
  const long step = resolve_frame(run, options.frame);
  const RunFrame& f = run.frames.at(step);
  const Eigen::Matrix2Xd& pos = f.position;
  const long n = static_cast<long>(pos.cols());

  // World window: the model's width; from a little below the basement top to above the cover.
  double top = run.basement_top_y;
  for (long i = 0; i < n; ++i) top = std::max(top, pos(1, i) + run.radius(i));
  const double depth_shown = std::max(4.0, 0.12 * (top - run.basement_top_y));
  // A normal fault's hanging-wall top has dropped by |slip| sin(dip) below the basement top.
  const double lowest_top =
      run.basement_top_y +
      std::min(0.0, f.slip) * std::sin(dem::radians_from_degrees(run.fault_dip_deg));
  const plot::Box box{0.0, run.width, lowest_top - depth_shown, top + 1.0};

  plot::Layout layout;
  layout.png_dpi = kPngDpi;
  layout.font_pt = std::clamp(options.width_px * 72.0 / kPngDpi / 85.0, 6.0, 14.0);
  layout.margin_left_pt = 5.0 * layout.font_pt;
  layout.margin_right_pt = 1.5 * layout.font_pt;
  layout.margin_top_pt = 2.8 * layout.font_pt;
  layout.margin_bottom_pt = 4.2 * layout.font_pt;
  layout.plot_width_pt =
      options.width_px * 72.0 / kPngDpi - layout.margin_left_pt - layout.margin_right_pt;

  AtomicOutput out(output, "-o");
  plot::Canvas canvas(out.temp_path(), format, box, layout);

  draw_dem_discs(canvas, run, f);

  // Broken bonds as cracks: a short segment across the line of centres at the contact point,
  // so the broken bonds of a fault zone draw as the fault trace.
  const plot::Stroke crack{
      dem_palette::crack, std::max(0.4, 0.15 * layout.plot_width_pt / run.width), {}};
  Eigen::Matrix2Xd segment(2, 2);
  for (std::size_t k = 0; k < run.break_step.size(); ++k) {
    if (run.break_step[k] < 0 || run.break_step[k] > step) continue;
    const int i = run.bond_i[k], j = run.bond_j[k];
    const Eigen::Vector2d a = pos.col(i), d = pos.col(j) - a;
    const double r = d.norm();
    if (r <= 0) continue;
    const Eigen::Vector2d u = d / r, normal(-u.y(), u.x());
    const Eigen::Vector2d contact = a + u * (r * run.radius(i) / (run.radius(i) + run.radius(j)));
    const double half = 0.7 * std::min(run.radius(i), run.radius(j));
    segment.col(0) = contact - half * normal;
    segment.col(1) = contact + half * normal;
    canvas.polyline(segment, crack);
  }

  canvas.axes("x [length units; 1 unit = 250 m]", "y [length units]");
  const double bar_km = nice_floor(run.width * kMetresPerUnit / 1000.0 / 10.0);
  canvas.scale_bar(bar_km * 1000.0 / kMetresPerUnit, fmt::general(bar_km, 4) + " km");
  // Numbers to 4 significant digits.
  canvas.title("step " + std::to_string(step) + "   slip " + fmt::general(f.slip, 4) + " units (" +
               fmt::general(f.slip * kMetresPerUnit / 1000.0, 4) + " km)   fault dip " +
               fmt::general(run.fault_dip_deg, 4) + "\u00b0   " +
               (run.layers.empty() ? "breaking strain " + fmt::general(run.breaking_strain, 4)
                                   : std::to_string(run.layers.size()) + " layers") +
               "   " + std::to_string(f.broken_bonds) + " broken bonds (red)");
  canvas.finish();
  out.commit();
}

}  // namespace tridem::app
