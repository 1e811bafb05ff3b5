// Fit figures (fit_figures.hpp, docs/fit.md "Figures"). Both are drawn on plot::Canvas: the overlay
// in world (length) units with equal scales, the misfit map in a world box whose x is the apex
// angle [deg] and whose y is p/s stretched to a 4:3 plot, with tick labels through AxisScale.
#include "plot/fit_figures.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "common/format.hpp"
#include "dem/measures.hpp"
#include "io/fit_input.hpp"
#include "plot/canvas.hpp"
#include "plot/colormap.hpp"
#include "plot/dem_frame.hpp"
#include "trishear/angles.hpp"
#include "trishear/trishear.hpp"

namespace tridem::app {

namespace {

namespace fs = std::filesystem;
using plot::Canvas;
using plot::Color;
using plot::Stroke;
using plot::viridis;

constexpr double kDegPerRad = trishear::kDegreesPerRadian;  // x * it: degrees_from_radians(x)
constexpr double kMetresPerUnit = 250.0;                    // Finch et al. (2003)
constexpr double kPngDpi = 300.0;
constexpr double kBedSpacing = 0.5;           // model-bed polyline point spacing [length]
constexpr double kBedGap = 10 * kBedSpacing;  // wider jumps along a model bed are fault cutoffs
constexpr double kZoomCovers = 2.5;  // zoomed overlay: tips -/+ this many cover thicknesses

constexpr Color kModelBed{0.05, 0.05, 0.05, 1};
constexpr Color kModelGrowthBed{0.10, 0.45, 0.15,
                                1};  // a dark green: the DEM's growth beds are greens
constexpr Color kHalo{1, 1, 1, 0.9};
constexpr Color kFault{0.80, 0.08, 0.08, 1};
constexpr Color kWhite{1, 1, 1, 1};

// Text sizes and margins scaled from the figure width (as apps/plot/dem_frame does).
plot::Layout layout_for(int width_px, double right_margin_fonts = 1.5) {
  plot::check_width_px(width_px);
  plot::Layout layout;
  layout.png_dpi = kPngDpi;
  const double page_pt = width_px * 72.0 / kPngDpi;
  layout.font_pt = std::clamp(page_pt / 45.0, 6.0, 14.0);
  layout.margin_left_pt = 4.6 * layout.font_pt;
  layout.margin_right_pt = right_margin_fonts * layout.font_pt;
  layout.margin_top_pt = 2.4 * layout.font_pt;
  layout.margin_bottom_pt = 4.4 * layout.font_pt;
  layout.plot_width_pt = page_pt - layout.margin_left_pt - layout.margin_right_pt;
  return layout;
}

// A line drawn dark over a pale halo, so it reads over both bed colours.
void haloed(Canvas& c, const Eigen::Matrix2Xd& line, const Stroke& stroke) {
  Stroke halo = stroke;
  halo.color = kHalo;
  halo.width_pt = stroke.width_pt + 1.1;
  c.polyline(line, halo);
  c.polyline(line, stroke);
}

void ringed_marker(Canvas& c, const Eigen::Vector2d& at, double radius_pt, const Color& fill,
                   bool clip = true) {
  const Eigen::Matrix2Xd p = at;
  c.markers(p, radius_pt + 0.8, kWhite, clip);
  c.markers(p, radius_pt, fill, clip);
}

// What the overlay draws under the model: a DEM frame or a bare point set.
struct OverlayData {
  const RunData* run = nullptr;  // DEM: discs, basement, welded discs from the run file
  const RunFrame* frame = nullptr;
  Eigen::Matrix2Xd points;  // otherwise: observed points drawn as discs of radius 0.5
  std::vector<int> bed;
  double x_min = 0, x_max = 0;     // initial extent of the beds [length]
  double base = 0;                 // initial base of the cover (basement top) [length]
  double top = 0;                  // highest observed point [length]
  std::vector<double> elevations;  // initial bed interfaces and cover top [length]
  std::vector<trishear::GrowthBed>
      growth;        // growth beds deposited by the frame: flat at their level
  std::string note;  // drawn in the top-left corner (frame, DEM slip)
  std::string data_label = "DEM beds (discs)";
};

void draw_overlay(const OverlayData& d, const fit::Vector& best, double rms,
                  const FitFigureOptions& o, const fs::path& output, const std::string& field) {
  const plot::Format format = Canvas::format_for(output, field);
  const trishear::Params<double> p = fit::trishear_params(best);
  trishear::validate(p);
  const double slip = best[fit::kSlip];
  const Eigen::Vector2d tip0(best[fit::kTipX], best[fit::kTipY]);
  const Eigen::Vector2d tip1 = trishear::tip_position(p, slip);
  const Eigen::Vector2d up_dip(std::cos(p.fault_angle), std::sin(p.fault_angle));
  const double cover = std::max(1.0, (d.elevations.empty() ? d.top : d.elevations.back()) - d.base);

  const std::vector<Eigen::Matrix2Xd> beds =
      trishear::model_beds(p, slip, d.elevations, d.x_min, d.x_max, kBedSpacing);
  // Growth beds: laid flat at their level at their deposition slip and deformed by the slip since
  // (trishear::growth_strata, with onlap onto the pre-growth model beds), one polyline per bed.
  // A bed the DEM laid at a slip beyond the fitted slip is not in the model yet: not drawn.
  std::vector<trishear::GrowthBed> laid;
  for (const trishear::GrowthBed& b : d.growth)
    if (b.deposition_slip * slip >= 0 && std::abs(b.deposition_slip) <= std::abs(slip))
      laid.push_back(b);
  std::vector<Eigen::Matrix2Xd> growth_beds;
  if (!laid.empty()) {
    const trishear::PointSet pre = trishear::flat_beds(d.elevations, d.x_min, d.x_max, kBedSpacing);
    const trishear::GrowthStrata g = trishear::growth_strata(
        p, slip, pre, laid, d.x_min, d.x_max, kBedSpacing, trishear::Integration{}, 0);
    for (std::size_t k = 0; k < g.bed.size();) {
      std::size_t e = k;
      while (e < g.bed.size() && g.bed[e] == g.bed[k]) ++e;
      growth_beds.push_back(
          g.deformed.middleCols(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(e - k)));
      k = e;
    }
  }

  // Window: zoomed on the fold (tips -/+ kZoomCovers cover thicknesses, the hanging wall's shift
  // included) within the initial extent (the footwall does not move), or the whole model; from a
  // little below the cover base to above the highest line.
  double x0 = d.x_min, x1 = d.x_max;
  if (!o.full) {
    const double shift = std::max(0.0, slip * up_dip.x());
    x0 = std::max(d.x_min, std::min(tip0.x(), tip1.x()) - kZoomCovers * cover);
    x1 = std::min(d.x_max, std::max({tip0.x(), tip1.x(), tip0.x() + shift}) + kZoomCovers * cover);
    if (!(x1 - x0 > 1.0)) x0 = d.x_min, x1 = d.x_max;
  }
  double top = d.top;
  const std::vector<Eigen::Matrix2Xd>* const line_sets[] = {&beds, &growth_beds};
  for (const auto* set : line_sets)
    for (const Eigen::Matrix2Xd& b : *set)
      for (Eigen::Index k = 0; k < b.cols(); ++k)
        if (b(0, k) >= x0 && b(0, k) <= x1 && std::isfinite(b(1, k))) top = std::max(top, b(1, k));
  plot::Layout layout = layout_for(o.width_px);
  layout.png_dpi = o.png_dpi;
  const double depth = std::max(3.0, 0.1 * cover);
  // Headroom for the note line above the highest bed (text height in world units).
  const double headroom =
      d.note.empty() ? 1.5 : 1.0 + 1.6 * layout.font_pt * (x1 - x0) / layout.plot_width_pt;
  const plot::Box box{x0, x1, std::min(d.base, tip0.y()) - depth, top + headroom};

  const Stroke bed_stroke{kModelBed, 0.9, {}};
  const Stroke growth_stroke{kModelGrowthBed, 0.9, {}};
  const Stroke fault_stroke{kFault, 1.1, {}};
  const Stroke zone_stroke{kFault, 0.9, {3.0, 2.0}};
  std::vector<Canvas::LegendEntry> legend;
  Canvas::LegendEntry data_entry;
  data_entry.label = d.data_label + (o.rms_on.empty() ? "" : "; rms over " + o.rms_on);
  data_entry.filled = true;
  data_entry.fill = bed_color(1);
  legend.push_back(data_entry);
  legend.push_back({"best-fit trishear beds", bed_stroke});
  if (!growth_beds.empty())
    legend.push_back({"best-fit growth beds (laid flat at deposition)", growth_stroke});
  legend.push_back({"fitted fault", fault_stroke});
  legend.push_back({"trishear zone at final tip", zone_stroke});
  legend.push_back({"initial tip", {}, true, plot::colors::black, std::nullopt, 3.4, true});
  legend.push_back({"final tip", {}, true, kFault, std::nullopt, 2.2, false});
  layout.margin_bottom_pt += Canvas::legend_height_below(legend, layout.plot_width_pt, layout);
  layout.max_plot_height_pt = 3 * layout.plot_width_pt;

  AtomicOutput out(output, field);
  {
    Canvas c(out.temp_path(), format, box, layout);
    if (d.run != nullptr) {
      draw_dem_discs(c, *d.run, *d.frame);
    } else {
      std::vector<int> colour(static_cast<std::size_t>(d.points.cols()), 0);
      for (std::size_t k = 0; k < colour.size() && k < d.bed.size(); ++k)
        colour[k] = d.bed[k] % 2 == 0 ? 0 : 1;
      c.circles(d.points, {0.5}, colour, {bed_color(0), bed_color(1)});
    }
    // Model beds, then the fault (from below the window to the final tip) and the zone.
    // A bed cut by the fault below the tip has its two cutoffs `slip` apart along the fault:
    // break the line there rather than draw a segment along the fault.
    const Stroke strokes[] = {bed_stroke, growth_stroke};
    for (int s = 0; s < 2; ++s)
      for (const Eigen::Matrix2Xd& b : *line_sets[s]) {
        const Stroke& stroke = strokes[s];
        Eigen::Index start = 0;
        // (a growth bed's gaps are also its onlap: no bed where the fold stood above the level)
        for (Eigen::Index k = 1; k <= b.cols(); ++k)
          if (k == b.cols() || (b.col(k) - b.col(k - 1)).norm() > kBedGap) {
            haloed(c, b.middleCols(start, k - start), stroke);
            start = k;
          }
      }
    const double below = (tip0.y() - box.y_min) / std::max(1e-6, up_dip.y());
    Eigen::Matrix2Xd fault(2, 2);
    fault.col(0) = tip0 - below * up_dip;
    fault.col(1) = tip1;
    haloed(c, fault, fault_stroke);
    const double reach = 2.0 * (box.y_max - box.y_min) + (box.x_max - box.x_min);
    for (double side : {-1.0, 1.0}) {
      const double a = p.fault_angle + side * 0.5 * p.apex_angle;
      Eigen::Matrix2Xd ray(2, 2);
      ray.col(0) = tip1;
      ray.col(1) = tip1 + reach * Eigen::Vector2d(std::cos(a), std::sin(a));
      haloed(c, ray, zone_stroke);
    }
    // The initial tip as a ring over the final one: both stay visible when the tip has not moved.
    ringed_marker(c, tip1, 2.2, kFault);
    c.rings(tip0.replicate(1, 1), 3.4, plot::colors::black);
    if (!d.note.empty()) {
      const double pad =
          3.0 / ((layout.plot_width_pt) / (box.x_max - box.x_min));  // 3 pt in world units
      c.text({box.x_min + pad, box.y_max - pad}, d.note, plot::anchors::top_left,
             plot::Font{layout.font_pt * 0.9});
    }

    c.axes("x [length units; 1 unit = 250 m]", "y [length units]");
    c.scale_bar(1000.0 / kMetresPerUnit, "1 km");
    std::string title = "best fit: p/s " + fmt::fixed(best[fit::kPs], 2) + ", apex " +
                        fmt::fixed(best[fit::kApex] * kDegPerRad, 1) + "\u00b0, slip " +
                        fmt::fixed(slip, 1) + " (" + fmt::fixed(slip * kMetresPerUnit / 1000, 2) +
                        " km)";
    if (std::isfinite(rms)) title += ", rms " + fmt::fixed(rms, 3);
    c.title(title);
    c.legend(legend, Canvas::Place::below);
    c.finish();
  }
  out.commit();
}

}  // namespace

// ---- geometry ------------------------------------------------------------------------------

double cover_top_height(const Eigen::Matrix2Xd& initial, const Eigen::VectorXd& radius) {
  if (initial.cols() == 0) return NAN;
  constexpr double kColumn = 2.0;  // [length], about one disc diameter
  const double x_min = initial.row(0).minCoeff();
  std::map<long, double> highest;
  for (Eigen::Index k = 0; k < initial.cols(); ++k) {
    const long col = std::lround(std::floor((initial(0, k) - x_min) / kColumn));
    const double t = initial(1, k) + (k < radius.size() ? radius(k) : 0.0);
    auto [it, fresh] = highest.try_emplace(col, t);
    if (!fresh) it->second = std::max(it->second, t);
  }
  std::vector<double> tops;
  for (const auto& [col, t] : highest) tops.push_back(t);
  std::nth_element(tops.begin(), tops.begin() + static_cast<long>(tops.size() / 2), tops.end());
  return tops[tops.size() / 2];
}

std::vector<Eigen::Matrix2d> contour_segments(const std::vector<double>& x,
                                              const std::vector<double>& y,
                                              const Eigen::MatrixXd& z, double level) {
  std::vector<Eigen::Matrix2d> out;
  const auto ny = static_cast<Eigen::Index>(y.size()), nx = static_cast<Eigen::Index>(x.size());
  if (z.rows() != ny || z.cols() != nx || nx < 2 || ny < 2) return out;
  for (Eigen::Index i = 0; i + 1 < ny; ++i)
    for (Eigen::Index j = 0; j + 1 < nx; ++j) {
      // Corners counter-clockwise from (j, i); edge e joins corner e and e + 1.
      const std::array<Eigen::Vector2d, 4> p = {
          Eigen::Vector2d(x[j], y[i]), Eigen::Vector2d(x[j + 1], y[i]),
          Eigen::Vector2d(x[j + 1], y[i + 1]), Eigen::Vector2d(x[j], y[i + 1])};
      const std::array<double, 4> v = {z(i, j), z(i, j + 1), z(i + 1, j + 1), z(i + 1, j)};
      if (!std::all_of(v.begin(), v.end(), [](double q) { return std::isfinite(q); })) continue;
      std::array<Eigen::Vector2d, 4> cross;
      std::array<bool, 4> cut{};
      int cuts = 0;
      for (int e = 0; e < 4; ++e) {
        const double a = v[e] - level, b = v[(e + 1) % 4] - level;
        if ((a < 0) != (b < 0)) {
          cut[e] = true;
          ++cuts;
          cross[e] = p[e] + (a / (a - b)) * (p[(e + 1) % 4] - p[e]);
        }
      }
      // A corner exactly at the level cuts both of its edges there: no zero-length segments.
      const double tiny = 1e-12 * (p[2] - p[0]).norm();
      auto segment = [&](int e, int f) {
        if ((cross[e] - cross[f]).norm() <= tiny) return;
        Eigen::Matrix2d s;
        s << cross[e], cross[f];
        out.push_back(s);
      };
      if (cuts == 2) {
        int e = 0;
        while (!cut[e]) ++e;
        int f = e + 1;
        while (!cut[f]) ++f;
        segment(e, f);
      } else if (cuts == 4) {  // saddle: decide by the cell-centre mean
        const bool centre_low = (v[0] + v[1] + v[2] + v[3]) / 4 < level;
        const bool corner0_low = v[0] < level;
        if (centre_low == corner0_low) {
          segment(0, 1);
          segment(2, 3);
        } else {
          segment(3, 0);
          segment(1, 2);
        }
      }
    }
  return out;
}

std::vector<Eigen::Matrix2Xd> join_segments(const std::vector<Eigen::Matrix2d>& segments,
                                            double tolerance) {
  std::vector<bool> used(segments.size(), false);
  auto near = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - b).norm() <= tolerance;
  };
  std::vector<Eigen::Matrix2Xd> out;
  for (std::size_t first = 0; first < segments.size(); ++first) {
    if (used[first]) continue;
    used[first] = true;
    std::vector<Eigen::Vector2d> line = {segments[first].col(0), segments[first].col(1)};
    // Grow at the tail, then at the head, until no unused segment touches either end.
    for (bool at_tail : {true, false}) {
      for (bool grown = true; grown;) {
        grown = false;
        const Eigen::Vector2d end = at_tail ? line.back() : line.front();
        for (std::size_t k = 0; k < segments.size() && !grown; ++k) {
          if (used[k]) continue;
          for (int c = 0; c < 2 && !grown; ++c)
            if (near(segments[k].col(c), end)) {
              const Eigen::Vector2d other = segments[k].col(1 - c);
              if (at_tail)
                line.push_back(other);
              else
                line.insert(line.begin(), other);
              used[k] = grown = true;
            }
        }
      }
    }
    Eigen::Matrix2Xd m(2, static_cast<Eigen::Index>(line.size()));
    for (std::size_t k = 0; k < line.size(); ++k) m.col(static_cast<Eigen::Index>(k)) = line[k];
    out.push_back(std::move(m));
  }
  return out;
}

// ---- figures ---------------------------------------------------------------------------------

void plot_run_fit_overlay(const RunData& run, long step, const fit::Vector& best, double rms,
                          const FitFigureOptions& options, const fs::path& output,
                          const std::string& field) {
  const auto frame = run.frames.find(step);
  if (frame == run.frames.end())
    throw input_error("--frame", step, "not a stored frame of the run file");
  OverlayData d;
  d.run = &run;
  d.frame = &frame->second;
  const Eigen::Matrix2Xd& initial = run.initial_position;
  d.x_min = initial.cols() > 0 ? initial.row(0).minCoeff() : 0.0;
  d.x_max = initial.cols() > 0 ? initial.row(0).maxCoeff() : run.width;
  d.x_min = std::min(d.x_min, 0.0);
  d.x_max = std::max(d.x_max, run.width);
  d.base = run.basement_top_y;
  d.top = d.base;
  const Eigen::Matrix2Xd& pos = frame->second.position;
  for (Eigen::Index i = 0; i < pos.cols(); ++i) d.top = std::max(d.top, pos(1, i) + run.radius(i));
  // Interfaces from the free discs only: welded discs hug the basement and the side walls.
  const std::vector<Eigen::Index> ids = free_discs(run);
  Eigen::Matrix2Xd free_initial(2, static_cast<Eigen::Index>(ids.size()));
  std::vector<int> bed;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    free_initial.col(static_cast<Eigen::Index>(k)) = initial.col(ids[k]);
    bed.push_back(run.bed[static_cast<std::size_t>(ids[k])]);
  }
  d.elevations = trishear::bed_interfaces(free_initial, bed, cover_top_height(initial, run.radius));
  if (has_growth(run)) {
    // The DEM's depositional level (dem/src/growth.cpp): dem::cover_level of the pre-growth
    // cover at set-up, risen by growth_rate per unit |slip| (event k at k growth_layer,
    // reached when |slip| = k growth_layer / growth_rate: the same level to within one step's
    // slip).
    std::vector<Eigen::Index> all_pre;
    for (Eigen::Index i = 0; i < initial.cols(); ++i)
      if (run.deposited_step[static_cast<std::size_t>(i)] < 0) all_pre.push_back(i);
    Eigen::Matrix2Xd pre(2, static_cast<Eigen::Index>(all_pre.size()));
    Eigen::VectorXd pre_radius(static_cast<Eigen::Index>(all_pre.size()));
    for (std::size_t k = 0; k < all_pre.size(); ++k) {
      pre.col(static_cast<Eigen::Index>(k)) = initial.col(all_pre[k]);
      pre_radius[static_cast<Eigen::Index>(k)] = run.radius[all_pre[k]];
    }
    const double level0 = dem::cover_level(pre, pre_radius, run.width);
    for (std::size_t b = 0; b < run.bed_deposited_step.size(); ++b) {
      const long deposited = static_cast<long>(run.bed_deposited_step[b]);
      if (deposited < 0 || deposited > step) continue;
      const double s_d = run.bed_deposited_slip[b];
      d.growth.push_back({s_d, level0 + run.growth_rate * std::abs(s_d)});
    }
  }
  d.note = "DEM step " + std::to_string(step) + ", slip " + fmt::fixed(frame->second.slip, 1) +
           "; fault dip " + fmt::fixed(run.fault_dip_deg, 0) + "\u00b0, breaking strain " +
           fmt::general(run.breaking_strain, 3);
  draw_overlay(d, best, rms, options, output, field);
}

void plot_fit_overlay(const Eigen::Matrix2Xd& initial, const Eigen::Matrix2Xd& observed,
                      const std::vector<int>& bed, const fit::Vector& best, bool traces,
                      const fs::path& output, double rms) {
  if (observed.cols() == 0)
    throw input_error("--plot", output.string(), "no observed points to draw");
  OverlayData d;
  d.points = observed;
  d.bed = bed.size() == static_cast<std::size_t>(observed.cols())
              ? bed
              : std::vector<int>(observed.cols(), 0);
  Eigen::Matrix2Xd start = initial;
  if (traces) {
    // The restored beds: each bed's mean restored height is its initial elevation.
    start = trishear::backward(fit::trishear_params(best), best[fit::kSlip], observed);
    std::map<int, std::pair<double, int>> sum;
    for (std::size_t k = 0; k < d.bed.size(); ++k) {
      auto& [s, c] = sum[d.bed[k]];
      s += start(1, static_cast<Eigen::Index>(k));
      ++c;
    }
    for (const auto& [b, sc] : sum) d.elevations.push_back(sc.first / sc.second);
  } else {
    if (start.cols() != observed.cols())
      throw input_error("--plot", output.string(), "initial and observed points differ in number");
    d.elevations = trishear::bed_interfaces(start, d.bed, start.row(1).maxCoeff());
  }
  d.x_min = start.row(0).minCoeff();
  d.x_max = start.row(0).maxCoeff();
  if (!(d.x_max > d.x_min)) d.x_max = d.x_min + 1;
  d.base = std::min(start.row(1).minCoeff(), observed.row(1).minCoeff());
  d.top = observed.row(1).maxCoeff() + 0.5;
  d.note = traces ? "lines: the traces' restored beds (mean restored height) forward-modelled" : "";
  d.data_label = traces ? "observed traces, by bed" : "observed points, by bed";
  draw_overlay(d, best, rms, FitFigureOptions{}, output, "--plot");
}

std::string fitted_observations(int n_obs, const std::vector<long>& frames) {
  if (frames.size() > 1)
    return std::to_string(n_obs) + " obs., frames " + std::to_string(frames.front()) + "-" +
           std::to_string(frames.back());
  return "all " + std::to_string(n_obs) + " observations";
}

std::string misfit_map_observations(const fit::MisfitMap& map) {
  if (map.points <= 0) return {};
  if (map.stride <= 1) return " on all " + std::to_string(map.points) + " observations of the fit";
  return " on " + std::to_string(map.points) + " points (every " + std::to_string(map.stride) +
         "th observation)";
}

void plot_misfit_map(const fit::MisfitMap& map, const fit::Vector& best, const fs::path& output,
                     const FitFigureOptions& options, const std::string& field) {
  const plot::Format format = Canvas::format_for(output, field);
  const auto np = static_cast<Eigen::Index>(map.ps.size()),
             na = static_cast<Eigen::Index>(map.apex.size());
  if (np < 2 || na < 2 || map.rms.rows() != np || map.rms.cols() != na)
    throw input_error(field, output.string(),
                      "the misfit map must be at least 2 x 2 (ps x apex), got " +
                          std::to_string(np) + " x " + std::to_string(na));
  std::vector<double> apex_deg;
  for (double a : map.apex) apex_deg.push_back(a * kDegPerRad);
  const double a0 = apex_deg.front(), a1 = apex_deg.back(), p0 = map.ps.front(), p1 = map.ps.back();
  if (!(a1 > a0) || !(p1 > p0))
    throw input_error(field, output.string(), "misfit map axes must increase");
  // World: x = apex [deg]; y = (ps - p0) * stretch, so the plot is 4 wide by 3 high.
  const double stretch = 0.75 * (a1 - a0) / (p1 - p0);
  auto world = [&](double apex, double ps) { return Eigen::Vector2d(apex, (ps - p0) * stretch); };
  double lo = INFINITY, hi = -INFINITY;
  for (Eigen::Index i = 0; i < np; ++i)
    for (Eigen::Index j = 0; j < na; ++j)
      if (std::isfinite(map.rms(i, j)) && map.rms(i, j) > 0) {
        lo = std::min(lo, std::log10(map.rms(i, j)));
        hi = std::max(hi, std::log10(map.rms(i, j)));
      }
  if (!std::isfinite(lo))
    throw input_error(field, output.string(), "the misfit map holds no finite positive rms");
  if (!(hi > lo)) hi = lo + 1e-3;
  auto shade = [&](double rms) { return viridis((std::log10(rms) - lo) / (hi - lo)); };

  plot::Layout layout = layout_for(options.width_px);
  layout.png_dpi = options.png_dpi;
  layout.margin_right_pt = Canvas::color_bar_margin_pt(layout);
  layout.plot_width_pt =
      options.width_px * 72.0 / kPngDpi - layout.margin_left_pt - layout.margin_right_pt;
  // A map on a strided subset: its own minimum (re-fitted on the map's observations), the marker
  // inside the lowest contour, and the full-data best fit, which minimises another misfit (all
  // the fit's observations) and may sit outside it, drawn apart. On all of them they coincide.
  const bool has_minimum =
      map.stride > 1 && std::isfinite(map.minimum_ps) && std::isfinite(map.minimum_apex);
  // Contours at fixed multiples of the map's own minimum: the re-fitted one when recorded (at
  // or below every node), else the lowest node.
  const double best_rms =
      map.minimum_rms > 0 ? std::min(std::pow(10.0, lo), map.minimum_rms) : std::pow(10.0, lo);
  const std::array<std::pair<double, Stroke>, 3> levels = {
      {{1.01, Stroke{plot::colors::black, 0.8, {}}},
       {1.05, Stroke{plot::colors::black, 0.8, {4.0, 2.0}}},
       {1.2, Stroke{plot::colors::black, 0.8, {0.8, 1.8}}}}};
  const Color best_fit_colour = has_minimum ? plot::colors::orange : kFault;
  std::vector<Canvas::LegendEntry> legend;
  // The legend draws the markers as the map does: the map's minimum a red disc, the full-data
  // fit an orange ring drawn over it (both stay visible where they coincide).
  if (has_minimum)
    legend.push_back({std::string(map.minimum_converged ? "map minimum" : "map min., unconverged") +
                          " (p/s " + fmt::fixed(map.minimum_ps, 2) + ", " +
                          fmt::fixed(map.minimum_apex * kDegPerRad, 1) + "\u00b0)",
                      {},
                      true,
                      kFault,
                      std::nullopt,
                      2.4,
                      false});
  legend.push_back({std::string(has_minimum ? "fit, all data" : "best fit") + " (p/s " +
                        fmt::fixed(best[fit::kPs], 2) + (has_minimum ? ", " : ", apex ") +
                        fmt::fixed(best[fit::kApex] * kDegPerRad, 1) + "\u00b0)",
                    {},
                    true,
                    best_fit_colour,
                    std::nullopt,
                    has_minimum ? 3.6 : 2.4,
                    has_minimum});
  legend.push_back({"rms = 1.01 x minimum (" + fmt::general(best_rms, 4) + ")", levels[0].second});
  legend.push_back({"rms = 1.05 x minimum", levels[1].second});
  legend.push_back({"rms = 1.2 x minimum", levels[2].second});
  layout.margin_bottom_pt += Canvas::legend_height_below(legend, layout.plot_width_pt, layout);
  AtomicOutput out(output, field);
  {
    Canvas c(out.temp_path(), format, plot::Box{a0, a1, 0, (p1 - p0) * stretch}, layout);
    // Cells centred on the nodes (half cells at the edges).
    for (Eigen::Index i = 0; i < np; ++i)
      for (Eigen::Index j = 0; j < na; ++j) {
        const double v = map.rms(i, j);
        const Color fill = std::isfinite(v) && v > 0 ? shade(v) : plot::colors::light_grey;
        const double ax0 = j == 0 ? a0 : 0.5 * (apex_deg[j - 1] + apex_deg[j]);
        const double ax1 = j + 1 == na ? a1 : 0.5 * (apex_deg[j] + apex_deg[j + 1]);
        const double py0 = i == 0 ? p0 : 0.5 * (map.ps[i - 1] + map.ps[i]);
        const double py1 = i + 1 == np ? p1 : 0.5 * (map.ps[i] + map.ps[i + 1]);
        Eigen::Matrix2Xd cell(2, 4);
        cell << world(ax0, py0), world(ax1, py0), world(ax1, py1), world(ax0, py1);
        const Stroke seam{fill, 0.3, {}};  // hides hairline seams between cells in PNG
        c.polygon(cell, fill, &seam);
      }
    std::vector<double> stretched_ps;
    for (double ps : map.ps) stretched_ps.push_back((ps - p0) * stretch);
    const double tolerance = 1e-9 * (a1 - a0);
    std::vector<std::pair<Eigen::Matrix2Xd, Stroke>> contours;
    for (const auto& [factor, stroke] : levels)
      for (Eigen::Matrix2Xd& line : join_segments(
               contour_segments(apex_deg, stretched_ps, map.rms, factor * best_rms), tolerance))
        contours.emplace_back(std::move(line), stroke);
    for (const auto& [line, stroke] : contours)
      c.polyline(line, Stroke{Color{1, 1, 1, 0.8}, stroke.width_pt + 0.8, {}});
    for (const auto& [line, stroke] : contours) c.polyline(line, stroke);
    c.axes("apex angle [deg]", "p/s", plot::AxisScale{}, plot::AxisScale{p0, 1.0 / stretch});
    // After the axes and unclipped: a fit on a bound of the map (p/s = 0) is drawn whole.
    const Eigen::Vector2d fit_at = world(best[fit::kApex] * kDegPerRad, best[fit::kPs]);
    if (has_minimum) {
      ringed_marker(c, world(map.minimum_apex * kDegPerRad, map.minimum_ps), 2.4, kFault, false);
      c.rings(fit_at, 3.6, best_fit_colour, false);
    } else {
      ringed_marker(c, fit_at, 2.4, best_fit_colour, false);
    }

    plot::ColorBar bar;
    for (int k = 0; k < 48; ++k) bar.ramp.push_back(viridis((k + 0.5) / 48.0));
    // Ticks at 1, 2, 5 x 10^n inside the range; the ends when fewer than two fall inside.
    for (int e = static_cast<int>(std::floor(lo)) - 1; e <= static_cast<int>(std::ceil(hi)); ++e)
      for (double m : {1.0, 2.0, 5.0}) {
        const double t = std::log10(m) + e;
        if (t >= lo - 1e-9 && t <= hi + 1e-9)
          bar.ticks.emplace_back((t - lo) / (hi - lo), fmt::general(m * std::pow(10.0, e), 6));
      }
    if (bar.ticks.size() < 2)
      bar.ticks = {{0.0, fmt::general(std::pow(10.0, lo), 3)},
                   {1.0, fmt::general(std::pow(10.0, hi), 3)}};
    bar.label = "rms misfit [length units], log scale";
    c.color_bar(bar);
    c.title("rms misfit" + misfit_map_observations(map) + ", others at the best fit");
    c.legend(legend, Canvas::Place::below);
    c.finish();
  }
  out.commit();
}

}  // namespace tridem::app
