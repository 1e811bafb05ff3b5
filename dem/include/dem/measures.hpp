#pragma once
// Measures of DEM runs: plain arrays in, numbers out, no I/O (definitions in docs/sweep.md and
// docs/dem.md). They read what a run stores (positions, bonds, surface profiles, the tracked
// tip), so they apply to a live Simulation and to a run file alike. Angles in: radians
// (Geometry::fault_dip_rad); angles out: degrees, as the names say. Every quantity that cannot
// be measured is NaN, never a guess. Sources: dem/src/measures/.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "dem/simulation.hpp"

namespace tridem::dem {

// ---- profile helpers (profile.cpp) -------------------------------------------------------------

// Moving average of y over 2 half_window + 1 entries, truncated at the ends (half_window >= 0).
std::vector<double> moving_average(const std::vector<double>& y, int half_window);
// Linear interpolation of the profile (x ascending) at `at`; the end values outside; NaN if empty.
double profile_at(const std::vector<double>& x, const std::vector<double>& y, double at);
// Median (the upper one of an even count); NaN if empty.
double median(std::vector<double> v);
// Ordinary least-squares slope of y against x; NaN if x has no spread.
double least_squares_slope(std::span<const double> x, std::span<const double> y);

// ---- surface, forelimb and deformed zone (surface.cpp) -----------------------------------------

// Top of the cover: at each bin centre x_c (bins of width dx from x = 0), the highest point of
// the discs spanning x_c, y + sqrt(r^2 - (x_c - x)^2); bins no disc spans are left out.
struct SurfaceProfile {
  std::vector<double> x, y;
};
SurfaceProfile surface_profile(const Eigen::Matrix2Xd& pos, const Eigen::VectorXd& radius,
                               double width, double dx = 1.0);
// The undeformed cover level [length]: the median height of surface_profile (1-unit bins) of
// these discs. Growth strata's depositional level starts here (docs/dem.md "Growth strata").
double cover_level(const Eigen::Matrix2Xd& pos, const Eigen::VectorXd& radius, double width);
// Steepest dip [deg] of the profile after a 9-bin moving average (slopes over +-2 bins). A
// maximum over a rough profile: it catches disc-scale scarps, so it reads high as a limb dip.
double forelimb_dip_deg(const SurfaceProfile&);

// Mean dip [deg] of the forelimb between its hinges, as a geologist measures a limb: the
// least-squares line y = a + b x through the profile bins of the limb, dip = atan|b|. The limb
// is the contiguous run of bins, around the steepest point of the 9-bin-smoothed profile inside
// the band, whose smoothed elevation lies between 25 % and 75 % of the structural relief
// R = hanging_wall_level - footwall_level above the footwall level: the middle half of the
// relief, which leaves out the hinge zones (the curvature at the top and foot of the limb).
// The line is fitted to the unsmoothed heights (smoothing only selects the bins). NaN if fewer
// than 3 bins qualify. Throws std::invalid_argument unless both levels are finite and R != 0.
double forelimb_mean_dip_deg(const SurfaceProfile&, double footwall_level,
                             double hanging_wall_level);
// The same fit with the limb it rests on: the first and last bin centres of the run and the
// number of bins (a run of a few bins is a scarp, not a limb). dip_deg NaN, bins 0 if unmeasured.
struct LimbDip {
  double dip_deg = NAN, x_first = NAN, x_last = NAN;
  int bins = 0;
};
LimbDip forelimb_limb(const SurfaceProfile&, double footwall_level, double hanging_wall_level);

// Settings of the measures of a finished run (the study's defaults; docs/sweep.md).
struct MeasureOptions {
  // Deformed-zone width: the surface departs from both undeformed levels by more than this
  // [length units; 1 = 250 m]. One disc diameter is ~1.5, so 1.0 is above the bed roughness
  // after smoothing but well below the uplift (slip * sin(dip), 18.7 in the standard run).
  double zone_threshold = 1.0;
  // Deformed-zone width between the fold's hinges: the surface departs from its side's level by
  // more than this fraction of the structural relief |hanging_wall_level - footwall_level| (the
  // edges of the 10-90 % relief band). Relative to the relief, so it stays well above the gentle
  // sag and roughness of the hanging-wall flat (~0.7 length units) that the 1-unit threshold sits
  // on; docs/sweep.md.
  double zone_relief_fraction = 0.10;
  // Fraction of the model width at each end whose median surface height is the undeformed level.
  double reference_fraction = 0.15;
  // The tip counts as "in the cover" while it lies this far below the surface [length].
  double breach_margin = 1.5;
  // Velocity transition: a cell belongs to the rigid hanging wall while its mean displacement
  // along the fault is at least this fraction of the window's slip increment.
  double transition_fraction = 0.85;
  double transition_cell = 2.0;  // [length]
  // Fault front: two broken-bond midpoints belong to one zone when they lie within
  // front_link_factor mean bond rest lengths of each other (the mean rest length is the mean
  // radii-sum of bonded neighbours, 1.63 in the paper's assembly, so the link is 4.1).
  // Neighbouring broken bonds along a localised slip surface sit 0.5-1 rest length apart; 2.5
  // bridges one intact disc in the zone (strong cover breaks sparsely) but not two.
  double front_link_factor = 2.5;
  // Hinge windows (bed thickness, broken bonds): +- this many length units of x about a hinge.
  double hinge_window = 5.0;
  // Curvature beside the fault: a quadratic fitted over this many length units of a bed top on
  // each side of the fault's crossing, leaving out fault_side_gap next to it (the fault zone).
  double fault_side_window = 6.0;
  double fault_side_gap = 1.0;
  // Localisation index: broken bonds within this many mean rest lengths of the main fault.
  double localisation_factor = 2.0;
  // Velocity transition: a row's smoothed hanging-wall -> footwall decrease counts as monotonic
  // while no step rises by more than this fraction of the slip increment (the cell-mean noise of
  // 2 x 2 cells holding ~2 discs each).
  double monotonic_tolerance = 0.1;
  // Cavities, overhangs and scarps (surface_voids): vertical lines every void_column_fraction x
  // the smallest radius (much finer than any grain); a void counts as a cavity where an empty disc
  // of overhang_clearance x the largest radius fits in it, centred on the line; lines within
  // void_wall_margin x the largest radius of a side wall are left out; the scarp is the steepest
  // chord over scarp_window length units (6 units = 1.5 km). Grain-relative settings, so the
  // measures follow the discs when they are refined; the scarp window is geometry.
  double void_column_fraction = 0.1;
  double overhang_clearance = 1.0;
  double void_wall_margin = 2.0;
  double scarp_window = 6.0;  // [length]
};

// The final surface's undeformed levels (median of the 5-bin-smoothed heights over the
// reference_fraction of the width at each end, each band reaching at least half that fraction
// past the profile's first or last bin, so that a side wall that moved in leaves it bins; the
// hanging wall on the left, docs/trishear.md),
// the deformed-zone widths and the forelimb mean dip between the hinges. Zone width: scanning
// inward from the inner edge of each reference band, the first bin of the smoothed surface that
// departs from its side's level by more than the threshold, 0 if the surface never departs on
// both sides; `zone_width` with the threshold zone_relief_fraction * relief, NaN (as `limb`)
// unless the relief exceeds zone_threshold; `zone_width_threshold` with zone_threshold. All NaN
// with fewer than 10 bins.
// The hinges are the edges of zone_width: hinge_left the anticlinal hinge (hanging-wall side,
// where the profile leaves the hanging-wall level by the threshold), hinge_right the synclinal
// one; NaN unless both exist. chord_dip_deg: dip of the chord between the two hinge points of the
// 5-bin-smoothed profile, atan(|dy| / dx) (the hinges lie at 90 % and 10 % of the relief above
// the footwall level, so the chord spans the middle 80 %).
struct SurfaceMeasures {
  double footwall_level = NAN, hanging_wall_level = NAN;  // [length]
  double zone_width = NAN, zone_width_threshold = NAN;    // [length]
  double hinge_left = NAN, hinge_right = NAN;             // [length] x of the hinges
  double chord_dip_deg = NAN;
  LimbDip limb;
};
SurfaceMeasures measure_surface(const SurfaceProfile& final_surface, double width,
                                const MeasureOptions&);

// Asymmetry of the fold about the fault (Finch et al. 2003, section 3.1: "more of the fold in the
// future hanging wall"): the fraction of the zone [hinge_left, hinge_right] lying left of the
// basement fault line continued up from `corner` (the moved hanging-wall corner) at `dip_rad`,
// taken at `height` (the mid-relief level): x_f = corner x + (height - corner y) / tan(dip),
// fraction = clamp((x_f - hinge_left) / (hinge_right - hinge_left), 0, 1). NaN unless
// hinge_right > hinge_left and every input is finite.
double hanging_wall_fraction(double hinge_left, double hinge_right, const Eigen::Vector2d& corner,
                             double dip_rad, double height);

// ---- cavities, overhangs and scarps (voids.cpp) ------------------------------------------------

// The basement's top at x after a signed slip s (> 0 reverse, < 0 normal): the highest point of
// the rigid blocks in that vertical line (dem/src/basement.cpp): the hanging-wall top,
// basement_top_y + s sin(dip), left of the moved tip; the footwall's exposed fault face between the
// moved tip and the tip of a normal run; the footwall top right of both. In a reverse run the
// hanging wall's fault face overhangs a wedge of the footwall; that wedge lies below this top.
double basement_top_at(const Geometry&, double slip, double x);

// Voids of the cover seen along vertical lines (docs/sweep.md "Overhangs and scarps"). Lines at x
// = x_0 + (j + 1/2) h, h = void_column_fraction r_min (r_min, r_max: the smallest and largest
// radius of the discs with finite positions), from the left side wall (which moves with the
// hanging wall: x_0 = min(0, slip cos dip)) to `width`; lines within void_wall_margin r_max of a
// side wall are left out (there a line grazes the sides of the grains stacked against the wall).
// On each line, the union of the discs' chords [y - sqrt(r^2 - u^2), y + sqrt(...)] that reach
// above the basement top (basement_top_at): the cover's top is its highest point, a void is a gap
// between two of its consecutive chords (so the basement and its hanging-wall block, and the space
// between them and the lowest disc, are never voids of the cover).
// - max_void_height: the tallest such gap [length] (0 without one; the pores of a packing give up
//   to ~3 r_max, where a line passes next to the contact of two grains).
// - a line is an overhang line where a gap holds a point whose clearance (distance to the nearest
//   disc, side wall or basement surface) is >= overhang_clearance r_max: a disc of the largest
//   radius fits there under the cover, so the void is not a pore of the packing (a pore is
//   bounded by grains in contact and holds no grain as large as its neighbours); the line then
//   crosses the top surface of the cover more than once. overhang_width = the lines' count x h.
// - max_void_clearance: the largest clearance of a gap point [length], capped at 2 r_max (the
//   neighbour search's reach).
// - scarp: the top heights of the lines, each averaged over the lines within r_max of it (one
//   grain diameter: the grain roughness; a step's chord is unchanged by it as long as the window is
//   narrower than the chord), and the steepest chord between two lines scarp_window apart, both
//   covered and inside the wall margins: scarp_dip_deg = atan(|rise| / scarp_window), scarp_x
//   the chord's middle, scarp_rise its rise (signed: > 0 rising to the right).
// NaN (lines 0) without discs or with no line inside the margins; scarp NaN where no chord fits.
struct SurfaceVoids {
  double spacing = NAN, grain_radius = NAN;  // h and r_max [length]
  int lines = 0;                             // lines inside the margins with cover
  int overhang_lines = 0;
  double overhang_width = NAN;                           // [length]
  double max_void_height = NAN;                          // [length]
  double max_void_x = NAN, max_void_y = NAN;             // the tallest gap's line and middle
  double max_void_clearance = NAN;                       // [length]
  double overhang_x_first = NAN, overhang_x_last = NAN;  // the outermost overhang lines
  double scarp_dip_deg = NAN, scarp_x = NAN, scarp_rise = NAN;
  [[nodiscard]] bool overhang() const { return overhang_lines > 0; }
};
SurfaceVoids surface_voids(const Eigen::Matrix2Xd& pos, const Eigen::VectorXd& radius,
                           const Geometry&, double slip, const MeasureOptions&);

// ---- marker beds (bed_tops: surface.cpp; the rest: beds.cpp) -----------------------------------

// Top interface of each marker bed (`bed` per disc, 0 ... beds - 1 by initial height): the
// surface_profile envelope restricted to that bed's discs. Where a fault doubles a bed the
// envelope is its upper (hanging-wall) copy, as for the top surface. Throws
// std::invalid_argument when `bed` and the positions differ in length or beds < 1; discs whose
// bed lies outside [0, beds) are ignored.
std::vector<SurfaceProfile> bed_tops(const Eigen::Matrix2Xd& pos, const Eigen::VectorXd& radius,
                                     std::span<const std::int32_t> bed, int beds, double width,
                                     double dx = 1.0);

// Orthogonal thickness of the layer between two interfaces (`base` below `top`), relative to
// `reference` [length]: at each entry of `top`, its distance to the nearest point of the base
// polyline (segments between neighbouring base entries, not across gaps; searched within 3
// reference thicknesses in x), negative where the top lies below the base; / reference. For
// parallel interfaces this is the thickness normal to the bedding at any dip, where a vertical
// thickness x cos(dip) fails on the short, steep limbs of the DEM folds (the smoothed dip lags the
// step). Both interfaces are bed-top envelopes carrying the same disc-radius offset, so their
// distance is the bed's thickness, unbiased. Throws std::invalid_argument unless reference > 0.
struct LayerThickness {
  std::vector<double> x, ratio;
};
LayerThickness layer_thickness_ratio(const SurfaceProfile& base, const SurfaceProfile& top,
                                     double reference);

// Mean of `ratio` over the entries with lo <= x <= hi; NaN without one (or a NaN bound).
double window_mean(const LayerThickness&, double lo, double hi);

// Least-squares parabola y = a + b u + c u^2 (u = x - x0) through the profile entries with
// lo <= x <= hi: y'' = 2c [1/length]; NaN with fewer than 5 entries.
double profile_curvature(const SurfaceProfile&, double lo, double hi);

// A straight fault segment from a (its lower end) to b (its upper end), e.g. the main fault of
// the front cluster; NaN ends: no fault.
struct FaultSegment {
  Eigen::Vector2d a = Eigen::Vector2d::Constant(NAN), b = Eigen::Vector2d::Constant(NAN);
  [[nodiscard]] bool valid() const { return a.allFinite() && b.allFinite() && (b - a).norm() > 0; }
};

// Where the fault segment's line crosses a bed top and the top's curvature on each side (paper
// section 3.1: "a hanging wall anticline and footwall syncline on either side of the fault
// plane"). The crossing: the median x of the sign changes of (5-bin-smoothed top - line) between
// bins whose line height lies within the segment's height range, i.e. a bed the fault cuts below
// its upper end; NaN (not cut) without one. Curvature (profile_curvature of the unsmoothed top)
// over [x_c - gap - window, x_c - gap] on the hanging-wall side (left) and [x_c + gap, x_c + gap +
// window] on the footwall side: an anticline is convex up (< 0), a syncline concave up (> 0).
struct FaultSideCurvature {
  double crossing_x = NAN, hanging_wall = NAN, footwall = NAN;
};
FaultSideCurvature fault_side_curvature(const SurfaceProfile& bed_top, const FaultSegment&,
                                        double window, double gap);

// What the study reads from the marker beds of one frame (docs/sweep.md): each bed top's
// measure_surface (levels, zone width between its hinges, limb dip, chord dip) against its
// initial height; the widening and dip trends with height; orthogonal thickness of each bed
// (between the tops of beds k-1 and k, k >= 1, against its initial median thickness) at the
// anticlinal and synclinal hinges of its top (window_mean over +-hinge_window about the hinge,
// each window cut at the middle of the zone so that a narrow zone's two windows stay apart) and
// along the limb between them; broken bonds per unit area inside the beds within the hinge
// windows; and the curvature pair beside the fault.
struct BedMeasures {
  std::vector<double> height;        // initial median height of each bed top [length]
  std::vector<SurfaceMeasures> top;  // each bed top at the frame
  // Least squares over the tops with a zone width: d(width)/d(height) [-], the line's width at
  // the cover base (height = cover_base) [length]; d(limb dip)/d(height) [deg/length] over the
  // tops with a limb dip.
  double width_height_slope = NAN, width_at_base = NAN, dip_height_slope = NAN;
  // Beds with both hinges of their top: the mean over those beds of the hinge-window thickness
  // ratio; broken bonds (midpoints) inside the bed and the window, per unit area of bed there.
  int hinge_beds = 0;
  double anticline_thickness_ratio = NAN, syncline_thickness_ratio = NAN;
  double anticline_broken_density = NAN, syncline_broken_density = NAN;  // [1/length^2]
  // Along the limb (between the bed top's hinges): the mean ratio and its coefficient of
  // variation along each bed, averaged over the beds; the rms of log(ratio) over every limb bin
  // of every bed (ratios <= 0, where the envelopes cross, are left out).
  double limb_thickness_ratio = NAN, limb_thickness_cv = NAN, zone_thickness_log_rms = NAN;
  // fault_side_curvature of every bed top the fault cuts: how many, the fraction with the pair
  // (hanging-wall side < 0 and footwall side > 0), the mean of (footwall - hanging wall) / 2.
  int fault_cut_beds = 0;
  double fault_fold_pair_fraction = NAN, fault_fold_curvature = NAN;
};
BedMeasures measure_beds(const std::vector<SurfaceProfile>& initial_tops,
                         const std::vector<SurfaceProfile>& tops,
                         const Eigen::Matrix2Xd& broken_midpoints, const FaultSegment& fault,
                         double width, double cover_base, const MeasureOptions&);

// ---- fault tip and fault front (fault.cpp) -----------------------------------------------------

// A run's tracked fault tip (FaultTipTracker samples), as parallel arrays, not owned.
struct TipTrackView {
  std::span<const double> slip, x, y;
};

// Tip propagation. ps: least-squares slope, against slip, of the tracked tip's distance from the
// initial basement tip along the fault (up-dip unit vector (cos d, sin d)), over the samples with
// slip != 0 (against |slip|: the tip climbs up-dip in both senses) and the tip inside the cover
// (below both the initial and the final surface by breach_margin); NaN with < 3 such samples. The
// final tip is taken relative to the basement corner Geometry::fault_corner (reverse: the moved
// hanging-wall corner; normal: the footwall corner at the initial tip): height_fraction = (tip y -
// corner y) / (surface y above the tip - corner y); breached: the tip reached the surface (within
// breach_margin). fault_angle_deg: the angle of the localised fault in the cover, the principal
// direction (through the corner) of the final positions of broken-bond midpoints within the tip's
// reach of the corner and within 40 deg of the basement dip (the tracker follows the basement dip
// by construction, so this is the independent measure of the paper's "approximately 45 deg"); NaN
// if the reach is < 1 unit, without final positions (nullptr) or with fewer than 5 midpoints.
struct TipPropagation {
  double ps = NAN;
  int samples = 0;
  double final_x = NAN, final_y = NAN;
  double height_fraction = NAN;
  bool breached = false;
  double fault_angle_deg = NAN;
};
TipPropagation tip_propagation(const TipTrackView&, const Geometry&,
                               const SurfaceProfile& initial_surface,
                               const SurfaceProfile& final_surface,
                               const Eigen::Matrix2Xd* final_position, const Bonds&,
                               const MeasureOptions&);

// The fault front of one frame: the broken-bond midpoint farthest up-dip in the single-linkage
// cluster rooted at the basement corner (Geometry::fault_corner); the corner itself (bonds = 0)
// when no midpoint lies within the link distance of it.
struct FaultFront {
  Eigen::Vector2d point = Eigen::Vector2d::Constant(NAN);
  int bonds = 0;                      // broken bonds in the cluster
  std::vector<Eigen::Index> members;  // the cluster's columns of `midpoints`
};
// Pure geometry: `midpoints` (2 x n), linked when |a - b| <= link; the cluster is seeded by the
// midpoints within `link` of `corner`; "farthest up-dip" maximises (p - corner) . up_dip
// (up_dip a unit vector). O(n^2) in the cluster search: n is the number of broken bonds
// (hundreds in the paper's runs). Throws std::invalid_argument if link <= 0.
FaultFront fault_front(const Eigen::Matrix2Xd& midpoints, const Eigen::Vector2d& corner,
                       const Eigen::Vector2d& up_dip, double link);

// The main fault of a cluster of broken-bond midpoints: the principal axis through their
// centroid, clipped to their extent along it (a from the lowest projection to b the highest, b
// above a). Invalid with fewer than 3 points or no spread.
FaultSegment principal_segment(const Eigen::Matrix2Xd& points,
                               std::span<const Eigen::Index> members);
// Angle [deg] from +x, in (0, 180), of the segment's upward direction; NaN if invalid.
double segment_angle_deg(const FaultSegment&);
// Localisation index: the fraction of the points within `distance` of the segment (of its
// closest point, ends included); NaN without points or without a valid segment.
double localisation_index(const Eigen::Matrix2Xd& points, const FaultSegment&, double distance);

// Midpoints, in `position` (a frame at `step`, original ids), of the bonds broken by that step
// (0 <= break_step <= step). Throws std::invalid_argument on a bond index outside the frame.
Eigen::Matrix2Xd broken_bond_midpoints(const Eigen::Matrix2Xd& position, long step, const Bonds&);

// One stored frame of a run, not owned: its positions (original ids) and, if stored at the same
// step, its top surface (else nullptr).
struct FrameView {
  long step = 0;
  double slip = 0;
  const Eigen::Matrix2Xd* position = nullptr;
  const SurfaceProfile* surface = nullptr;
};

// The front at one frame.
struct FrontSample {
  long step = 0;
  double slip = NAN, x = NAN, y = NAN;
  double up_dip_distance = NAN;  // (front - initial basement tip) . (cos d, sin d)
  int bonds = 0;                 // broken bonds in the cluster
  bool in_cover = false;         // below that frame's surface by breach_margin
  int broken = 0;                // bonds broken by the frame's step
  FaultSegment main_fault;       // principal_segment of the cluster
  double localisation = NAN;     // localisation_index of every broken bond about main_fault
};

// Post-hoc fault front at every frame with slip != 0 (docs/sweep.md): the bonds broken by the
// frame's step, at their midpoints in that frame, single-linkage clustered from the basement
// corner (Geometry::fault_corner) (link = front_link_factor x mean rest length); the front is the
// cluster's farthest point up-dip. A frame's front is in the cover while below its own surface by
// breach_margin (without one, below both the initial and the final surface, as for the tip). ps:
// least-squares slope of the front's up-dip distance from the initial tip against |slip| over the
// frames whose cluster is not empty and whose front lies in the cover; NaN with < 3. The last
// frame's front gives height_fraction (as TipPropagation's), breached and depth (surface y above
// the front - front y). The tracker (FaultTipTracker) only admits broken bonds within tip_band of
// the straight basement-dip line and chains them one-dimensionally along it, so it stops where the
// zone bends out of the band and jumps when one late break closes a gap to a zone that formed
// higher up; the front instead follows the broken bonds wherever they connect in two dimensions.
// Each frame's main fault is the principal segment of its cluster and its localisation the
// fraction of that frame's broken bonds within localisation_factor mean rest lengths of it.
// Empty (link NaN) without frames or without a positive mean rest length.
struct FrontPropagation {
  std::vector<FrontSample> fronts;
  double link = NAN;
  double ps = NAN;
  int samples = 0;
  double height_fraction = NAN;
  bool breached = false;
  double depth = NAN;  // [length]
};
FrontPropagation front_propagation(const std::vector<FrameView>& frames, const Bonds&,
                                   const Geometry&, const SurfaceProfile& initial_surface,
                                   const SurfaceProfile& final_surface, const MeasureOptions&);

// ---- velocity field (velocity.cpp) -------------------------------------------------------------

struct GriddedField {
  double x0, y0, dx;
  int nx, ny;
  Eigen::MatrixXd ux, uy;
  Eigen::MatrixXi count;
};
// Mean displacement of the particles whose position falls in each dx x dx cell (ny rows, nx
// columns; cell (r, c) spans [x0 + c dx, x0 + (c+1) dx) x [y0 + r dx, ...)); empty cells 0.
GriddedField grid_displacement(const Eigen::Matrix2Xd& pos, const Eigen::Matrix2Xd& disp,
                               double dx);

// The hanging-wall boundary of the deforming zone measured on the DEM's incremental
// displacement field of a window: in each transition_cell row of the cover above the basement
// corner at the window start (Geometry::fault_corner), the first cell (from the hanging wall,
// left) whose mean fault-parallel displacement of free discs drops below transition_fraction of
// the signed slip increment (< 0 for a normal run: the fraction is of the hanging wall's motion),
// with footwall-like cells (< 1 - transition_fraction) further right; a least-squares line x(y)
// through those points gives the dip [deg] and its sense (antithetic: dipping against the fault).
// `start_position` and `start_slip`: the frame at the window start; `kind` per disc (Kind values, 0
// free). NaN dip with fewer than 3 rows, fewer than 10 free discs, a slip increment of 0 or arrays
// of different lengths.
struct HangingWallBoundary {
  double dip_deg = NAN;
  bool antithetic = false;
  int rows = 0;
};
HangingWallBoundary hanging_wall_boundary(const Eigen::Matrix2Xd& start_position, double start_slip,
                                          const Eigen::Matrix2Xd& displacement,
                                          double slip_increment,
                                          const std::vector<std::int8_t>& kind, const Geometry&,
                                          const MeasureOptions&);

// The whole transition zone of the same field and rows (Finch et al. 2003, section 3.2, Fig. 11:
// "an upward-widening, broadly triangular zone attached to the fault tip"; "a smooth decrease in
// both the magnitude and orientation ... vectors sub-parallel to the fault in the hanging wall").
// Per row with both edges: width = left edge of the first footwall-like cell - left edge of the
// first transition cell (the hanging-wall boundary above), centre = their mean.
// width_height_slope: least squares d(width)/dy over those rows (>= 3); the apex is where that
// line reaches width 0, on the least-squares centre line x(y) (NaN unless the slope is > 0).
// monotonic_fraction: the fraction of those rows whose fault-parallel fractions, from the last
// hanging-wall cell to the first footwall-like cell (3-cell moving average), never rise by more
// than monotonic_tolerance. The rigid hanging wall: in every row above the corner, the cells with
// fraction >= transition_fraction at least 5 cells (10 units) and at least the row's transition
// width left of the row's boundary (all of a row without one; nearer cells may hold discs of the
// zone: the 0.85 contour lies inside it, and its edge crosses a row obliquely).
// hanging_wall_angle_deg: direction from +x of the mean displacement of its free discs, in (-180,
// 180] (about dip - 180 in a normal run); NaN without any. hanging_wall_scatter: the rms over those
// discs of |displacement - their mean| over |slip increment|: the field's own noise in a block that
// moves rigidly (the floor any model's misfit sits on).
struct TransitionZone {
  int rows = 0;
  double width_height_slope = NAN;
  double apex_x = NAN, apex_y = NAN;
  double monotonic_fraction = NAN;
  double hanging_wall_angle_deg = NAN;
  double hanging_wall_scatter = NAN;
};
TransitionZone transition_zone(const Eigen::Matrix2Xd& start_position, double start_slip,
                               const Eigen::Matrix2Xd& displacement, double slip_increment,
                               const std::vector<std::int8_t>& kind, const Geometry&,
                               const MeasureOptions&);

// ---- gravitational compaction (compaction.cpp) ------------------------------------------------

// Compaction of a bonded cover under its weight (docs/dem.md, gravity): with R_ij the settled
// distance the bonds carry no load at first, so the cover compacts until they hold its weight.
// Per layer [k layer, (k+1) layer) from y = 0 up to `thickness`: the mean strain (r - R) / R of
// the near-vertical bonds (|dy| >= 0.7 r) whose midpoint (in `position`) lies in it, NaN without
// one. The top settles by the mean drop of the discs initially within `layer` of the top
// (initial y > thickness - layer); column strain = that drop / their mean initial height.
struct CompactionLayer {
  double y_bottom = 0, y_top = 0;  // [length]
  double strain = NAN;             // [-], negative = shortened
  int bonds = 0;
};
struct Compaction {
  std::vector<CompactionLayer> layers;
  double top_settlement = NAN;  // [length]
  double column_strain = NAN;   // [-], positive = shortened
};
Compaction compaction(const Eigen::Matrix2Xd& initial_position, const Eigen::Matrix2Xd& position,
                      const Bonds&, double thickness, double layer = 5.0);

}  // namespace tridem::dem
