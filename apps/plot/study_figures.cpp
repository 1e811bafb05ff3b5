// Study figures (see study_figures.hpp). Frames and vectors are drawn on plot::Canvas (equal
// scales, no vertical exaggeration); the p/s charts are in plot/sweep_ps.
#include "plot/study_figures.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "common/format.hpp"
#include "dem/observers.hpp"
#include "io/run_file.hpp"
#include "io/run_reader.hpp"
#include "plot/calibration_figure.hpp"
#include "plot/canvas.hpp"
#include "plot/chart.hpp"
#include "plot/dem_frame.hpp"
#include "plot/ps_figure.hpp"
#include "plot/sweep_ps.hpp"
#include "study/cases.hpp"
#include "study/estimators.hpp"
#include "study/folder.hpp"
#include "study/measure.hpp"
#include "trishear/angles.hpp"

namespace tridem::app {

namespace {

namespace fs = std::filesystem;
using plot::Canvas;
using plot::Color;
using plot::Stroke;

constexpr double kDeg = trishear::kDegreesPerRadian;  // x / it: to radians, its form

Eigen::Matrix2Xd shifted(const Eigen::Matrix2Xd& points, double dy) {
  Eigen::Matrix2Xd out = points;
  out.row(1).array() += dy;
  return out;
}

// Height of the tallest frame's cover [length].
double cover_top(const RunData& run) {
  double top = 0;
  for (const auto& [step, f] : run.frames)
    for (Eigen::Index i = 0; i < f.position.cols(); ++i)
      top = std::max(top, f.position(1, i) + run.radius[i]);
  return top;
}

// The frames of paper figs 4-10: those at the paper's steps (330,000, 660,000, 858,000 and
// 1,056,000 of 1,056,000; scaled to the run's length, as tridem sweep stores them) when the run
// has them all, else its last four.
std::vector<const RunFrame*> paper_frames(const RunData& run) {
  const std::vector<long> paper = study::paper_frame_steps(run.steps);
  std::vector<const RunFrame*> frames;
  for (long step : paper) {
    const auto f = run.frames.find(step);
    if (f == run.frames.end()) break;
    frames.push_back(&f->second);
  }
  if (frames.size() == paper.size()) return frames;
  frames.clear();
  for (const auto& [step, f] : run.frames) frames.push_back(&f);
  if (frames.size() > 4) frames.erase(frames.begin(), frames.end() - 4);
  return frames;
}

// The PNG resolution of a figure: png_dpi, or the one that makes it width_px wide.
double png_dpi_for(const StudyPlotOptions& o, const plot::Layout& layout) {
  if (o.width_px == 0) return o.png_dpi;
  plot::check_width_px(o.width_px);
  return o.width_px * 72.0 /
         (layout.plot_width_pt + layout.margin_left_pt + layout.margin_right_pt);
}

// Paper figs 4-10: four frames (paper_frames), stacked top to bottom in step order.
void plot_frames(const RunData& run, const StudyPlotOptions& o, const fs::path& output) {
  if (run.frames.empty()) throw input_error("input", "run file", "has no frames to draw");
  const std::vector<const RunFrame*> frames = paper_frames(run);
  // Basement shown below the cover [length]: 6 units, and below a normal fault's hanging wall,
  // which drops by |slip| sin(dip).
  double drop = 0;
  for (const RunFrame* f : frames)
    drop = std::max(drop, -f->slip * std::sin(dem::radians_from_degrees(run.fault_dip_deg)));
  const double depth = 6.0 + drop;
  const double height = cover_top(run) + 4.0, gap = 4.0, pitch = height + depth + gap;
  const auto n = static_cast<double>(frames.size());
  const plot::Box box{0, run.width, -depth - (n - 1) * pitch, height};
  // The key sits below the axes: inside, a boxed legend would hide part of the top panel's cover.
  // Labels of at most ~20 characters: the legend's columns are 120 pt wide.
  std::vector<Canvas::LegendEntry> legend = {
      {"marker beds", Stroke{}, true, dem_palette::bed_light},
      {"(alternate beds)", Stroke{}, true, dem_palette::bed_dark},
      {"welded to basement", Stroke{}, true, dem_palette::welded},
      {"broken bond", Stroke{dem_palette::crack, 1.0, {}}, false, {}}};
  for (const Canvas::LegendEntry& e : layer_legend(run)) legend.push_back(e);
  AtomicOutput out(output, "-o");
  plot::Layout layout;
  layout.plot_width_pt = 330;
  layout.png_dpi = png_dpi_for(o, layout);
  layout.max_plot_height_pt = 2000;
  layout.margin_bottom_pt +=
      Canvas::legend_height_below(legend.size(), layout.plot_width_pt, layout) + 4;
  Canvas c(out.temp_path(), Canvas::format_for(output, "-o"), box, layout);
  const DiscColors colors = disc_colors(run);
  std::vector<double> radius(run.radius.data(), run.radius.data() + run.radius.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const RunFrame& f = *frames[k];
    const double dy = -static_cast<double>(k) * pitch;
    // Basement blocks, cut at the panel's bottom so panels do not overlap.
    auto clip = [&](const Eigen::Matrix2Xd& outline) {
      Eigen::Matrix2Xd o = outline;
      for (Eigen::Index q = 0; q < o.cols(); ++q) o(1, q) = std::max(o(1, q), -depth);
      return shifted(o, dy);
    };
    if (f.footwall_outline.cols() > 2) c.polygon(clip(f.footwall_outline), dem_palette::footwall);
    if (f.hanging_wall_outline.cols() > 2)
      c.polygon(clip(f.hanging_wall_outline), dem_palette::hanging_wall);
    c.circles(shifted(f.position, dy), radius, colors.index, colors.palette);
    // Broken bonds at this frame, as short dark-red segments between the two discs.
    for (std::size_t b = 0; b < f.bond_intact.size(); ++b) {
      if (f.bond_intact[b] != 0) continue;
      Eigen::Matrix2Xd seg(2, 2);
      seg.col(0) = f.position.col(run.bond_i[b]);
      seg.col(1) = f.position.col(run.bond_j[b]);
      c.polyline(shifted(seg, dy), Stroke{dem_palette::crack, 0.5, {}});
    }
    const std::string label = std::string("(") + static_cast<char>('a' + k) + ") step " +
                              std::to_string(f.step) + ", slip " + fmt::fixed(f.slip, 1) + " (" +
                              fmt::fixed(f.slip * 0.25, 2) + " km), " +
                              std::to_string(f.broken_bonds) + " bonds broken";
    c.text({1.0, dy + height - 0.5}, label, plot::anchors::top_left);
  }
  const std::string strength = run.layers.empty()
                                   ? "breaking strain " + fmt::general(run.breaking_strain, 3)
                                   : std::to_string(run.layers.size()) + " layers";
  c.title("dip " + fmt::fixed(run.fault_dip_deg, 0) + " deg, " + strength + ", " +
          std::to_string(static_cast<long>(run.particles)) + " discs");
  c.axes("x [length units; 1 = 250 m]", "y [length units], panels offset");
  c.scale_bar(4.0, "1 km");
  c.legend(legend, Canvas::Place::below);
  c.finish();
  out.commit();
}

// Paper fig. 11: displacement over a window, averaged on a grid, drawn exaggerated from the
// window-start positions, with the best-fit trishear zone (fault, zone boundaries) over it.
void plot_vectors(const RunData& run, const fs::path& input, const StudyPlotOptions& o,
                  const fs::path& output) {
  if (run.displacement.empty())
    throw input_error("input", input.string(), "has no displacement windows (/displacement)");
  if (!(o.exaggeration > 0)) throw input_error("--exaggeration", o.exaggeration, "must be > 0");
  if (!(o.grid > 0)) throw input_error("--grid", o.grid, "must be > 0");
  auto window = run.displacement.begin();
  if (!o.window.empty()) {
    std::string stored;
    for (auto it = run.displacement.begin(); it != run.displacement.end(); ++it) {
      const std::string key = study::window_key(it->first.first, it->first.second);
      stored += (stored.empty() ? "" : ", ") + key;
      if (key == o.window) window = it;
    }
    if (study::window_key(window->first.first, window->first.second) != o.window)
      throw input_error("--window", o.window,
                        "not a stored displacement window (stored: " + stored + ")");
  }
  const auto [a, b] = window->first;
  const auto start = run.frames.find(a);
  if (start == run.frames.end())
    throw input_error(
        "--window", study::window_key(a, b),
        "the run file has no frame at the window start (tridem sweep stores one; with simulate add "
        "--frames " +
            std::to_string(a) + ",...)");
  const Eigen::Matrix2Xd& pos = start->second.position;
  const dem::GriddedField g = dem::grid_displacement(pos, window->second, o.grid);

  const double top = cover_top(run) + 1.0;
  // The central part, as the paper's Fig. 11: 1.5 cover thicknesses (at least 10 units) each
  // side of the moved basement corner.
  const dem::Geometry geometry = study::run_geometry(run);
  const RunFrame& f = start->second;
  const double corner_x = geometry.fault_corner(f.slip).x();
  const double half = std::max(10.0, 1.5 * (top - run.basement_top_y));
  // Down to 4 units below the basement top, or below a normal fault's dropped hanging wall.
  const double bottom = std::min(0.0, f.slip) * geometry.up_dip().y() - 4.0;
  const plot::Box box{std::max(0.0, corner_x - half), std::min(run.width, corner_x + half), bottom,
                      top};
  // The transition zone shaded: cells of free discs whose mean displacement along the fault lies
  // between 1 - transition_fraction and transition_fraction of the slip increment (neither the
  // rigid hanging wall nor the fixed footwall; the cells dem::transition_zone measures).
  const study::MeasureOptions measure;
  const double increment = slip_between(run, a, b);
  std::vector<Eigen::Index> free;
  for (std::size_t i = 0; i < run.kind.size(); ++i)
    if (run.kind[i] == 0) free.push_back(static_cast<Eigen::Index>(i));
  Eigen::Matrix2Xd free_pos(2, static_cast<Eigen::Index>(free.size())),
      free_disp(2, free_pos.cols());
  for (std::size_t k = 0; k < free.size(); ++k) {
    free_pos.col(static_cast<Eigen::Index>(k)) = pos.col(free[k]);
    free_disp.col(static_cast<Eigen::Index>(k)) = window->second.col(free[k]);
  }
  const dem::GriddedField zone_cells =
      dem::grid_displacement(free_pos, free_disp, measure.transition_cell);
  const Color shade{0.95, 0.60, 0.15, 0.35};
  std::vector<Canvas::LegendEntry> legend = {
      {"displacement x " + fmt::integer(o.exaggeration), Stroke{}, false, {}}};
  if (std::abs(increment) > 0) {
    // Labels of at most ~20 characters: the legend's columns are 120 pt wide.
    legend.push_back({"transition " +
                          fmt::integer(std::lround(100 * (1 - measure.transition_fraction))) + "-" +
                          fmt::integer(std::lround(100 * measure.transition_fraction)) + " %",
                      Stroke{}, true, shade});
  }
  plot::Layout layout;
  layout.plot_width_pt = 330;
  layout.png_dpi = png_dpi_for(o, layout);
  layout.margin_bottom_pt +=
      Canvas::legend_height_below(legend.size() + 1, layout.plot_width_pt, layout) + 4;
  AtomicOutput out(output, "-o");
  Canvas c(out.temp_path(), Canvas::format_for(output, "-o"), box, layout);
  if (f.footwall_outline.cols() > 2) c.polygon(f.footwall_outline, dem_palette::footwall);
  if (f.hanging_wall_outline.cols() > 2)
    c.polygon(f.hanging_wall_outline, dem_palette::hanging_wall);
  if (std::abs(increment) > 0)
    for (int r = 0; r < zone_cells.ny; ++r)
      for (int col = 0; col < zone_cells.nx; ++col) {
        if (zone_cells.count(r, col) == 0) continue;
        const double along = (zone_cells.ux(r, col) * geometry.up_dip().x() +
                              zone_cells.uy(r, col) * geometry.up_dip().y()) /
                             increment;
        if (along >= measure.transition_fraction || along <= 1 - measure.transition_fraction)
          continue;
        const double x0 = zone_cells.x0 + col * zone_cells.dx,
                     y0 = zone_cells.y0 + r * zone_cells.dx;
        Eigen::Matrix2Xd cell(2, 4);
        cell << x0, x0 + zone_cells.dx, x0 + zone_cells.dx, x0, y0, y0, y0 + zone_cells.dx,
            y0 + zone_cells.dx;
        c.polygon(cell, shade);
      }
  for (int r = 0; r < g.ny; ++r)
    for (int col = 0; col < g.nx; ++col) {
      if (g.count(r, col) == 0) continue;
      const Eigen::Vector2d from(g.x0 + (col + 0.5) * g.dx, g.y0 + (r + 0.5) * g.dx);
      const Eigen::Vector2d u(g.ux(r, col), g.uy(r, col));
      if (u.norm() * o.exaggeration < 0.05 * o.grid) continue;
      c.arrow(from, from + o.exaggeration * u, Stroke{plot::colors::black, 0.4, {}}, 2.0);
    }
  // Best-fit zone: tip, fault line and the two boundaries at fault -/+ apex/2
  // (docs/ARCHITECTURE.md, Conventions).
  const fs::path fit_file =
      o.fit_file.empty() ? study::velocity_fit_path(input.parent_path(), study::window_key(a, b))
                         : fs::path(o.fit_file);
  const FitRecord velocity_fit = study::read_case_fit(fit_file);
  const double apex_deg = velocity_fit.value(fit::kApex),
               fault_deg = velocity_fit.value(fit::kFaultAngle);
  if (velocity_fit.present && std::isfinite(velocity_fit.value(fit::kTipX)) &&
      std::isfinite(apex_deg)) {
    const double fault = (std::isfinite(fault_deg) ? fault_deg : run.fault_dip_deg) / kDeg;
    const double half = 0.5 * apex_deg / kDeg, reach = 2.0 * top;
    const Eigen::Vector2d tip(velocity_fit.value(fit::kTipX), velocity_fit.value(fit::kTipY));
    auto ray = [&](double angle, const Stroke& s) {
      Eigen::Matrix2Xd line(2, 2);
      line.col(0) = tip;
      line.col(1) = tip + reach * Eigen::Vector2d(std::cos(angle), std::sin(angle));
      c.polyline(line, s);
    };
    const Stroke zone{plot::colors::red, 1.0, {}};
    ray(fault - half, zone);
    ray(fault + half, zone);
    ray(fault, Stroke{plot::colors::red, 0.75, {3, 2}});
    c.markers(tip.replicate(1, 1), 2.5, plot::colors::red);
    legend.push_back({"trishear, apex " + fmt::integer(std::lround(apex_deg)) + " deg", zone});
  }
  // The shaded cells: displacement along the fault between 15 and 85 % of the window's slip.
  c.title("steps " + std::to_string(a) + "-" + std::to_string(b) + ", dip " +
          fmt::fixed(run.fault_dip_deg, 0) + " deg, eps_b " + fmt::general(run.breaking_strain, 3) +
          "; shaded: " + fmt::fixed(100 * (1 - measure.transition_fraction), 0) + "-" +
          fmt::fixed(100 * measure.transition_fraction, 0) + " % of slip");
  c.axes("x [length units; 1 = 250 m]", "y [length units]");
  c.scale_bar(4.0, "1 km");
  c.legend(legend, Canvas::Place::below);
  c.finish();
  out.commit();
}

// p/s against breaking strain and dip (plot/sweep_ps.hpp), for a sweep folder.
void plot_sweep_folder(const fs::path& dir, const fs::path& output) {
  write_sweep_ps_figure(
      sweep_ps(study::measure_ensembles(dir, study::group_seeds(dir, study::folder_case_runs(dir)),
                                        study::MeasureOptions{}),
               dir.string()),
      output);
}

}  // namespace

void add_study_plot_options(CLI::App& cmd, StudyPlotOptions& o) {
  cmd.add_option("--figure", o.figure,
                 "run file: frames (four frames stacked) or vectors (a displacement window); "
                 "a sweep folder: p/s charts, calibration (measures against --x), or ps (the study "
                 "estimator's p/s against --x, one series per --series)")
      ->check(CLI::IsMember({"auto", "frames", "vectors", "calibration", "ps"}))
      ->capture_default_str();
  cmd.add_option("--x", o.x_key,
                 "calibration: the simulate key on the x axis (e.g. gravity); the cases may differ "
                 "in one more key, drawn as one series per value");
  cmd.add_option("--series", o.series_keys,
                 "ps: simulate keys naming the series, comma list (default: every key that differs "
                 "besides --x)")
      ->delimiter(',');
  cmd.add_option("--window", o.window,
                 "vectors: displacement window a_b (default: the first stored)");
  cmd.add_option("--exaggeration", o.exaggeration,
                 "vectors: displacement drawn this many times its length")
      ->capture_default_str();
  cmd.add_option("--grid", o.grid, "vectors: averaging cell [length]")->capture_default_str();
  cmd.add_option("--fit", o.fit_file,
                 "vectors: velocity fit JSON (default: fit-velocity-<a_b>.json beside the run)");
}

namespace {

// A figure of a sweep folder (--figure calibration or ps): the folder and an output figure file.
void check_folder_figure(const std::string& figure, const fs::path& input, const fs::path& output) {
  std::error_code ec;
  if (!fs::is_directory(input, ec))
    throw input_error("input", input.string(), "--figure " + figure + " needs a sweep folder");
  if (output.empty())
    throw input_error("-o", "\"\"", "an output figure (.png, .svg or .pdf) is required");
  (void)Canvas::format_for(output, "-o");
}

}  // namespace

bool plot_study(const StudyPlotOptions& o, const fs::path& input, const fs::path& output) {
  std::error_code ec;
  if (o.figure == "ps") {
    check_folder_figure(o.figure, input, output);
    plot_ps_figure(input, o.x_key, o.series_keys, output);
    return true;
  }
  if (!o.series_keys.empty())
    throw input_error("--series", o.series_keys.front(), "only with --figure ps");
  if (o.figure == "calibration") {
    check_folder_figure(o.figure, input, output);
    Calibration calibration = calibration_cases(input, o.x_key);
    measure_calibration(input, calibration);
    plot_calibration(calibration, input.string(), output);
    return true;
  }
  if (!o.x_key.empty()) throw input_error("--x", o.x_key, "only with --figure calibration or ps");
  if (fs::is_directory(input, ec)) {
    if (output.empty())
      throw input_error("-o", "\"\"", "an output figure (.png, .svg or .pdf) is required");
    plot_sweep_folder(input, output);
    return true;
  }
  if (o.figure == "auto") return false;
  if (output.empty())
    throw input_error("-o", "\"\"", "an output figure (.png, .svg or .pdf) is required");
  if (!is_run_file(input))
    throw input_error("input", input.string(), "--figure " + o.figure + " needs a DEM run file");
  // Both figures span every frame (paper_frames, cover_top) and read no velocity; the vectors
  // read the windows and no bond.
  const RunReader reader(input, "input");
  if (o.figure == "frames")
    plot_frames(reader.load(reader.frame_steps(), kDrawnFrameParts), o, output);
  else
    plot_vectors(
        reader.load(reader.frame_steps(), FrameParts{true, false, false, true}, reader.windows()),
        input, o, output);
  return true;
}

}  // namespace tridem::app
