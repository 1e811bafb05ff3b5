#pragma once
// Figures of a trishear fit (docs/fit.md "Figures"): the DEM (or any observed) beds with the
// best-fit trishear beds drawn over them as lines, and the (ps, apex) misfit map. Used by
// `tridem plot --figure fit|misfit` and by `tridem fit --plot/--plot-map`. Written atomically;
// format from the extension (.png, .svg, .pdf).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fit/fit.hpp"
#include "io/run_file.hpp"

namespace tridem::app {

// One fit as stored by `tridem fit`: its JSON (--json / -o fit.json) or an /fit/<step> group.
struct FitRecord {
  fit::Vector values{};          // physical values, angles in radians
  double rms = NAN;              // [length]
  std::string mode = "pairs";    // pairs | traces | velocity
  std::optional<long> frame;     // step of the fitted frame (multi-frame fits: the last one)
  std::vector<long> frames;      // every fitted frame step, when the fit says so
  fit::MisfitMap map;            // empty (no rows) when the fit has none; apex in radians
  std::string source;            // where it came from, for messages
};

// The record of a finished fit (for `tridem fit` itself).
FitRecord fit_record(const fit::FitResult& result, const std::string& mode);

// Reads a fit JSON; InputError naming `field` when the file is missing, not JSON, or lacks one of
// ps, apex_deg, tip_x, tip_y, slip, fault_deg (s defaults to 1, rms to NaN).
FitRecord read_fit_json(const std::filesystem::path& path, const std::string& field);
// The run file's /fit/<group> (e.g. "1056000"); nullopt when the run file has no such group.
// Reads attributes frame (int) and frames (comma list) when present.
std::optional<FitRecord> read_fit_group(const std::filesystem::path& run_file, const std::string& group);
// The run file's fit of frame `step`: /fit/<step>, else a multi-frame /fit/frames_<a>_..._<b>
// that includes `step`; nullopt when there is neither.
std::optional<FitRecord> read_frame_fit(const std::filesystem::path& run_file, long step);

// Initial bed interfaces of a layered point set [length]: for consecutive beds k, k+1 (in bed
// order, by the beds present) the height midway between the highest point of bed k and the
// lowest of bed k+1. `cover_top` (if finite) is appended as the last line.
std::vector<double> bed_interfaces(const Eigen::Matrix2Xd& initial, const std::vector<int>& bed, double cover_top);

// Initial cover top [length]: the median over 2-unit columns of the highest disc top (y + r),
// so one disc standing proud does not lift the line.
double cover_top_height(const Eigen::Matrix2Xd& initial, const Eigen::VectorXd& radius);

// Each elevation as a horizontal polyline from x_min to x_max (points `spacing` apart, ends
// included), advected by trishear::forward at `best`: the model's deformed beds.
std::vector<Eigen::Matrix2Xd> model_beds(const fit::Vector& best, const std::vector<double>& elevations,
                                         double x_min, double x_max, double spacing);

// Contour segments of a grid field z(i, j) at (x[j], y[i]) at `level` (marching squares, linear
// interpolation along cell edges). Each segment is a 2 x 2 matrix of (x, y) columns.
std::vector<Eigen::Matrix2d> contour_segments(const std::vector<double>& x, const std::vector<double>& y,
                                              const Eigen::MatrixXd& z, double level);

// Segments joined end to end into polylines (ends closer than `tolerance` count as shared), so a
// dashed contour keeps its dash pattern along the line.
std::vector<Eigen::Matrix2Xd> join_segments(const std::vector<Eigen::Matrix2d>& segments, double tolerance);

struct FitFigureOptions {
  bool full = false;     // overlay: the whole model width (default: zoomed on the fold)
  int width_px = 1500;   // figure width at 300 dpi [pixels] (1500 = 12.7 cm, a journal column)
};

// Overlay of one DEM frame: discs by bed, basement, welded discs (apps/plot/dem_frame), the model
// beds (model_beds of bed_interfaces of the free discs and the cover top, 0.5 apart), the fitted
// fault to the final tip, the zone boundaries at the final tip, the initial and final tip.
void plot_run_fit_overlay(const RunData& run, long step, const FitRecord& fit, const FitFigureOptions& options,
                          const std::filesystem::path& output, const std::string& field = "-o");

// The same figure for a bare point set (`tridem fit --pairs/--traces`, or the run-file mode of
// `tridem fit`): observed points as discs of radius 0.5 by bed. Pairs: the bed interfaces come
// from `initial` and `bed`. Traces (`initial` empty): each bed restored by trishear::backward,
// its mean restored height is its initial elevation. `rms` goes into the title when finite.
void plot_fit_overlay(const Eigen::Matrix2Xd& initial, const Eigen::Matrix2Xd& observed,
                      const std::vector<int>& bed, const fit::Vector& best, bool traces,
                      const std::filesystem::path& output, double rms = NAN);

// rms misfit over (apex [deg] across, p/s up): log colour scale with a colour bar, contours at
// 1.01, 1.05 and 1.2 x the map's minimum, the best fit marked. InputError naming `field` for a
// map smaller than 2 x 2.
void plot_misfit_map(const fit::MisfitMap& map, const fit::Vector& best, const std::filesystem::path& output,
                     const FitFigureOptions& options = {}, const std::string& field = "--plot-map");

}  // namespace tridem::app
