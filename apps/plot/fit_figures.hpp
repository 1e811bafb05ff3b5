#pragma once
// Figures of a trishear fit (docs/fit.md "Figures"): the DEM (or any observed) beds with the
// best-fit trishear beds drawn over them as lines, and the (ps, apex) misfit map. Used by
// `tridem plot --figure fit|misfit` and by `tridem fit --plot/--plot-map`. Written atomically;
// format from the extension (.png, .svg, .pdf).
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fit/fit.hpp"
#include "io/run_file.hpp"

namespace tridem::app {

// Initial cover top [length]: the median over 2-unit columns of the highest disc top (y + r),
// so one disc standing proud does not lift the line.
double cover_top_height(const Eigen::Matrix2Xd& initial, const Eigen::VectorXd& radius);

// Contour segments of a grid field z(i, j) at (x[j], y[i]) at `level` (marching squares, linear
// interpolation along cell edges). Each segment is a 2 x 2 matrix of (x, y) columns.
std::vector<Eigen::Matrix2d> contour_segments(const std::vector<double>& x,
                                              const std::vector<double>& y,
                                              const Eigen::MatrixXd& z, double level);

// Segments joined end to end into polylines (ends closer than `tolerance` count as shared), so a
// dashed contour keeps its dash pattern along the line.
std::vector<Eigen::Matrix2Xd> join_segments(const std::vector<Eigen::Matrix2d>& segments,
                                            double tolerance);

struct FitFigureOptions {
  bool full = false;     // overlay: the whole model width (default: zoomed on the fold)
  int width_px = 1500;   // figure width at 300 dpi [pixels] (1500 = 12.7 cm, a journal column)
  std::string rms_on;    // overlay: the observations the fit's rms is over (fitted_observations),
                         // stated in the legend
  double png_dpi = 300;  // pixels per inch of a PNG (the page keeps width_px / 300 inches)
};

// "all N observations", or "N obs., frames a-b" when several frames were fitted together (the
// overlay draws one of them), for FitFigureOptions::rms_on.
std::string fitted_observations(int n_obs, const std::vector<long>& frames);

// Overlay of one DEM frame: discs by bed, basement, welded discs (apps/plot/dem_frame), the model
// beds (trishear::model_beds of the bed interfaces of the free discs and the cover top, 0.5
// apart) at `best` (library units: angles in radians), the fitted fault to the final tip, the
// zone boundaries at the final tip, the initial and final tip. `rms` goes into the title when
// finite.
void plot_run_fit_overlay(const RunData& run, long step, const fit::Vector& best, double rms,
                          const FitFigureOptions& options, const std::filesystem::path& output,
                          const std::string& field = "-o");

// The same figure for a bare point set (`tridem fit --pairs/--traces`): observed points as discs
// of radius 0.5 by bed. Pairs: the bed interfaces come from `initial` and `bed`. Traces
// (`initial` empty): each bed restored by trishear::backward, its mean restored height is its
// initial elevation. `rms` goes into the title when finite.
void plot_fit_overlay(const Eigen::Matrix2Xd& initial, const Eigen::Matrix2Xd& observed,
                      const std::vector<int>& bed, const fit::Vector& best, bool traces,
                      const std::filesystem::path& output, double rms = NAN);

// Which observations a misfit map's nodes use, for a title: " (all N observations of the fit)"
// or " (N points: every k-th observation of the fit)"; empty when unknown.
std::string misfit_map_observations(const fit::MisfitMap& map);

// rms misfit over (apex [deg] across, p/s up): log colour scale with a colour bar, contours at
// 1.01, 1.05 and 1.2 x the map's minimum; the map's own minimum (re-fitted on the map's
// observations, inside the lowest contour) and the full-data best fit marked and labelled apart.
// InputError naming `field` for a map smaller than 2 x 2.
void plot_misfit_map(const fit::MisfitMap& map, const fit::Vector& best,
                     const std::filesystem::path& output, const FitFigureOptions& options = {},
                     const std::string& field = "--plot-map");

}  // namespace tridem::app
