#pragma once
// What the study tables report for one finished case, measured from its run file (tracked fault
// tip, final surface, bonds) and read from its fit outputs. Every quantity that cannot be
// measured is NaN ("n/a" in the tables), never a guess. Definitions in docs/sweep.md.
#include <cmath>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "io/fit_record.hpp"
#include "io/run_file.hpp"

namespace tridem::app::study {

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
  // Fault front (CaseMeasures::front_ps): two broken-bond midpoints belong to one zone when they
  // lie within front_link_factor mean bond rest lengths of each other (the mean rest length is
  // the mean radii-sum of bonded neighbours, 1.63 in the paper's assembly, so the link is 4.1).
  // Neighbouring broken bonds along a localised slip surface sit 0.5-1 rest length apart; 2.5
  // bridges one intact disc in the zone (strong cover breaks sparsely) but not two.
  double front_link_factor = 2.5;
};

// The fault front of one frame: the broken-bond midpoint farthest up-dip in the single-linkage
// cluster rooted at the moved hanging-wall basement corner; the corner itself (bonds = 0) when no
// midpoint lies within the link distance of it.
struct FaultFront {
  Eigen::Vector2d point = Eigen::Vector2d::Constant(NAN);
  int bonds = 0;  // broken bonds in the cluster
};
// Pure geometry: `midpoints` (2 x n), linked when |a - b| <= link; the cluster is seeded by the
// midpoints within `link` of `corner`; "farthest up-dip" maximises (p - corner) . up_dip
// (up_dip a unit vector). O(n^2) in the cluster search: n is the number of broken bonds
// (hundreds in the paper's runs). Throws std::invalid_argument if link <= 0.
FaultFront fault_front(const Eigen::Matrix2Xd& midpoints, const Eigen::Vector2d& corner, const Eigen::Vector2d& up_dip,
                       double link);

// Midpoints, in the frame's positions, of the bonds broken by the frame's step
// (0 <= break_step <= frame.step). Throws std::invalid_argument on a bond index outside the frame.
Eigen::Matrix2Xd broken_bond_midpoints(const RunData& run, const RunFrame& frame);

// The front at one stored frame (CaseMeasures::fronts).
struct FrontSample {
  long step = 0;
  double slip = NAN, x = NAN, y = NAN;
  double up_dip_distance = NAN;   // (front - initial basement tip) . (cos d, sin d)
  int bonds = 0;                  // broken bonds in the cluster
  bool in_cover = false;          // below that frame's surface by breach_margin
};

struct VelocityWindowFit {
  std::string window;            // "a_b"
  FitRecord fit;
  // Hanging-wall boundary of the trishear zone, the line at fault + apex/2 from the +x axis
  // through the tip (DESIGN section 3: the hanging wall lies on the left, above the fault).
  // Above 90 deg it dips away from the fault's dip direction: antithetic.
  double hw_boundary_dip_deg = NAN;
  bool hw_boundary_antithetic = false;
  // The same boundary measured on the DEM field itself (needs a frame at the window start):
  // in each 2-unit row of the cover above the basement corner, the first cell (from the hanging
  // wall, left) whose mean fault-parallel displacement drops below transition_fraction of the
  // slip increment, with footwall-like cells (< 1 - transition_fraction) further right; a least
  // squares line x(y) through those points gives the dip and its sense.
  double dem_hw_boundary_dip_deg = NAN;
  bool dem_hw_boundary_antithetic = false;
  int dem_boundary_rows = 0;
};

struct CaseMeasures {
  std::string name;
  double breaking_strain = NAN, dip_deg = NAN;
  long particles = 0, steps = 0;
  double final_slip = NAN;
  // Tip propagation: slope of the tracked tip's distance from the initial basement tip, along the
  // fault (up-dip unit vector (cos d, sin d)), against slip, least squares over the samples with
  // the tip inside the cover (below the surface by breach_margin). NaN with < 3 such samples.
  double measured_ps = NAN;
  int ps_samples = 0;
  // Final tracked tip relative to the moved basement tip (the hanging-wall corner).
  double fault_angle_in_cover_deg = NAN;  // angle of the corner->tip line; NaN if < 1 unit long
  double tip_height_fraction = NAN;       // (tip y - corner y) / (surface y above the tip - corner y)
  bool tip_breached = false;              // the tip reached the surface (within breach_margin)
  double final_tip_x = NAN, final_tip_y = NAN;
  // Post-hoc fault front from the stored frames (docs/sweep.md): at each frame the broken bonds
  // at their midpoints in that frame, single-linkage clustered from the moved basement corner
  // (link MeasureOptions::front_link_factor x mean rest length, front_link); the front is the
  // cluster's farthest point up-dip. front_ps: least-squares slope of the front's up-dip
  // distance from the initial tip against slip over the frames whose cluster is not empty and
  // whose front lies in the cover (below that frame's surface by breach_margin); NaN with < 3.
  std::vector<FrontSample> fronts;
  double front_link = NAN;
  double front_ps = NAN;
  int front_ps_samples = 0;
  double front_height_fraction = NAN;     // last frame, as tip_height_fraction
  bool front_breached = false;            // last frame's front within breach_margin of the surface
  double front_depth = NAN;               // last frame: surface y above the front - front y [length]
  double final_front_x = NAN, final_front_y = NAN;
  int final_front_bonds = 0;
  // Forelimb mean dip between the hinges (dem::forelimb_mean_dip_deg on the final surface with
  // the undeformed levels below); NaN when the relief is below zone_threshold.
  double forelimb_dip_deg = NAN;
  double forelimb_max_dip_deg = NAN;      // steepest smoothed slope: /surface/<last> attribute (dem::forelimb_dip_deg)
  double forelimb_limb_width = NAN;       // [length] first to last bin centre of the limb the mean dip rests on
  double zone_width = NAN;                // [length] between the hinges (zone_relief_fraction); NaN without relief
  double zone_width_threshold = NAN;      // [length] departure by more than zone_threshold (the first definition)
  double footwall_level = NAN, hanging_wall_level = NAN;  // undeformed surface heights [length]
  long bonds = 0, broken_bonds = 0;
  FitRecord fit;                           // run-file mode, last frame
  FitRecord history;                       // run-file mode, every frame fitted together
  std::vector<VelocityWindowFit> velocity; // one per stored displacement window, in step order
};

// Fit output file of a case: <dir>/fit.json, <dir>/fit-history.json (`--frame all`),
// <dir>/fit-velocity-<a>_<b>.json.
std::filesystem::path fit_path(const std::filesystem::path& case_dir);
std::filesystem::path history_fit_path(const std::filesystem::path& case_dir);
std::filesystem::path velocity_fit_path(const std::filesystem::path& case_dir, const std::string& window);

// A case's fit file (read_fit_json), or an absent record (present = false, values NaN) when the
// file does not exist.
FitRecord read_case_fit(const std::filesystem::path& path);

// The p/s nodes of a fit's profile whose re-fitted rms lies within `tolerance` (relative) of the
// lowest node's: [lowest, highest] such node, NaN without a profile. How flat the misfit is in
// p/s: an indication, not a confidence interval (DEM residuals are spatially correlated).
constexpr double kPsProfileTolerance = 0.01;
std::pair<double, double> ps_profile_range(const FitRecord& f, double tolerance = kPsProfileTolerance);

// Measures a completed run. Pure: no file access.
CaseMeasures measure_run(const RunData& run, const MeasureOptions& options);

// measure_run on <dir>/run.h5 plus the fit files beside it.
CaseMeasures measure_case(const std::filesystem::path& case_dir, const std::string& name, const MeasureOptions& options);

// Window key "a_b" of a displacement window.
std::string window_key(long a, long b);

}  // namespace tridem::app::study
