#include "plot_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <numeric>

#include "common/atomic_file.hpp"
#include "plot/canvas.hpp"
#include "trishear/trishear.hpp"

namespace tridem::app {

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

trishear::Params<double> params_of(const fit::Vector& v) {
  return {v[fit::kFaultAngle], v[fit::kApex], v[fit::kPs], v[fit::kConcentration], v[fit::kTipX], v[fit::kTipY]};
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

void plot_fit_overlay(const Eigen::Matrix2Xd& initial, const Eigen::Matrix2Xd& observed, const std::vector<int>& bed,
                      const fit::Vector& best, bool traces, const std::filesystem::path& output) {
  const plot::Format format = plot::Canvas::format_for(output, "--plot");
  const trishear::Params<double> p = params_of(best);
  // Forward model of the initial points, or (traces) the restored beds.
  const Eigen::Matrix2Xd model = traces ? trishear::backward(p, best[fit::kSlip], observed, trishear::Integration{48})
                                        : trishear::forward(p, best[fit::kSlip], initial, trishear::Integration{48});
  Eigen::Matrix2Xd all(2, observed.cols() + model.cols());
  all << observed, model;
  const double pad = 2.0;
  const plot::Box box{all.row(0).minCoeff() - pad, all.row(0).maxCoeff() + pad,
                      std::min(all.row(1).minCoeff(), best[fit::kTipY]) - pad, all.row(1).maxCoeff() + pad};
  AtomicOutput out(output, "--plot");
  {
    plot::Canvas canvas(out.temp_path(), format, box);
    std::vector<int> colour(bed.size());
    for (std::size_t k = 0; k < bed.size(); ++k) colour[k] = bed[k] % 2 == 0 ? 0 : 1;
    if (bed.size() != static_cast<std::size_t>(observed.cols())) colour.assign(static_cast<std::size_t>(observed.cols()), 0);
    canvas.circles(observed, std::vector<double>(static_cast<std::size_t>(observed.cols()), 0.5), colour,
                   {plot::colors::sand, plot::colors::green});
    // Model beds: one line per bed through its points ordered by initial (or restored) x.
    std::map<int, std::vector<Eigen::Index>> by_bed;
    for (Eigen::Index k = 0; k < model.cols(); ++k)
      by_bed[colour.size() == bed.size() && !bed.empty() ? bed[static_cast<std::size_t>(k)] : 0].push_back(k);
    const Eigen::Matrix2Xd& order = traces ? model : initial;
    // A DEM bed is several discs thick, so a line through it would zig-zag: markers instead.
    if (!traces) canvas.markers(model, 0.3, plot::colors::red);
    for (auto& [b, ids] : by_bed) {
      if (!traces) break;
      std::sort(ids.begin(), ids.end(), [&](Eigen::Index a, Eigen::Index c) { return order(0, a) < order(0, c); });
      Eigen::Matrix2Xd line(2, static_cast<Eigen::Index>(ids.size()));
      for (std::size_t k = 0; k < ids.size(); ++k) line.col(static_cast<Eigen::Index>(k)) = model.col(ids[k]);
      canvas.polyline(line, plot::Stroke{plot::colors::red, 0.6});
    }
    // Fault from the initial tip down to the bottom of the box, and up to the final tip.
    const Eigen::Vector2d tip0(best[fit::kTipX], best[fit::kTipY]);
    const Eigen::Vector2d dir(std::cos(best[fit::kFaultAngle]), std::sin(best[fit::kFaultAngle]));
    const Eigen::Vector2d tip1 = trishear::tip_position(p, best[fit::kSlip]);
    const double down = (tip0.y() - box.y_min) / std::max(1e-9, dir.y());
    Eigen::Matrix2Xd fault(2, 2);
    fault << tip0.x() - down * dir.x(), tip1.x(), tip0.y() - down * dir.y(), tip1.y();
    canvas.polyline(fault, plot::Stroke{plot::colors::black, 1.0});
    Eigen::Matrix2Xd tips(2, 2);
    tips << tip0, tip1;
    canvas.markers(tips, 2.0, plot::colors::black);
    canvas.axes("x [length]", "y [length]");
    canvas.title(std::string(traces ? "restored beds (red)" : "best-fit trishear (red)") + ": p/s " + fmt("%.2f", best[fit::kPs]) + ", apex " + fmt("%.1f", best[fit::kApex] * kDegPerRad) +
                 " deg, slip " + fmt("%.2f", best[fit::kSlip]));
    canvas.legend({{"data", {}, true, plot::colors::sand},
                   {traces ? "restored (trishear backward)" : "trishear forward", plot::Stroke{plot::colors::red, 0.6}},
                   {"fault, initial and final tip", plot::Stroke{plot::colors::black, 1.0}}},
                  plot::Canvas::Place::below);
    canvas.finish();
  }
  out.commit();
}

void plot_misfit_map(const fit::MisfitMap& map, const fit::Vector& best, const std::filesystem::path& output) {
  if (map.ps.size() < 2 || map.apex.size() < 2) return;
  const plot::Format format = plot::Canvas::format_for(output, "--plot-map");
  // World box: apex across [0, 1.4], ps up [0, 1] (normalised; ticks are drawn as text).
  const double w = 1.4, a0 = map.apex.front(), a1 = map.apex.back(), p0 = map.ps.front(), p1 = map.ps.back();
  auto to_world = [&](double apex, double ps) { return Eigen::Vector2d(w * (apex - a0) / (a1 - a0), (ps - p0) / (p1 - p0)); };
  const double lo = std::log10(std::max(1e-12, map.rms.minCoeff())), hi = std::log10(std::max(1e-12, map.rms.maxCoeff()));
  AtomicOutput out(output, "--plot-map");
  {
    plot::Canvas canvas(out.temp_path(), format, plot::Box{-0.12, w + 0.02, -0.1, 1.02});
    const Eigen::Index np = map.rms.rows(), na = map.rms.cols();
    const double da = (a1 - a0) / static_cast<double>(na - 1), dp = (p1 - p0) / static_cast<double>(np - 1);
    for (Eigen::Index i = 0; i < np; ++i)
      for (Eigen::Index j = 0; j < na; ++j) {
        const double v = std::log10(std::max(1e-12, map.rms(i, j)));
        const double g = hi > lo ? 0.1 + 0.85 * (v - lo) / (hi - lo) : 0.5;  // dark = low misfit
        const double a = map.apex[static_cast<std::size_t>(j)], ps = map.ps[static_cast<std::size_t>(i)];
        Eigen::Matrix2Xd cell(2, 4);
        const double ax0 = std::max(a0, a - da / 2), ax1 = std::min(a1, a + da / 2);
        const double py0 = std::max(p0, ps - dp / 2), py1 = std::min(p1, ps + dp / 2);
        cell << to_world(ax0, py0), to_world(ax1, py0), to_world(ax1, py1), to_world(ax0, py1);
        canvas.polygon(cell, plot::Color{g, g, g, 1});
      }
    Eigen::Matrix2Xd mark(2, 1);
    mark.col(0) = to_world(best[fit::kApex], best[fit::kPs]);
    canvas.markers(mark, 3.0, plot::colors::red);
    for (int t = 0; t <= 4; ++t) {
      const double f = t / 4.0;
      canvas.text(Eigen::Vector2d(w * f, -0.02), fmt("%.0f", (a0 + f * (a1 - a0)) * kDegPerRad), 0, 0.5, 1);
      canvas.text(Eigen::Vector2d(-0.01, f), fmt("%.2f", p0 + f * (p1 - p0)), 0, 1, 0.5);
    }
    canvas.text(Eigen::Vector2d(w / 2, -0.08), "apex angle [deg]", 0, 0.5, 1);
    canvas.text(Eigen::Vector2d(-0.11, 0.5), "p/s", 0, 0, 0.5);
    canvas.title("rms misfit " + fmt("%.3g", map.rms.minCoeff()) + " (dark) to " + fmt("%.3g", map.rms.maxCoeff()) +
                 ", log scale; best fit red");
    canvas.finish();
  }
  out.commit();
}

}  // namespace tridem::app
