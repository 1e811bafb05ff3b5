#pragma once
// What the study tables report for one finished case, measured from its run file (tracked fault
// tip, final surface, bonds) by the DEM measures (dem/measures.hpp) and read from its fit
// outputs. Every quantity that cannot be measured is NaN ("n/a" in the tables), never a guess.
// Definitions in docs/sweep.md.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dem/measures.hpp"
#include "io/fit_record.hpp"
#include "io/run_file.hpp"

namespace tridem::app::study {

// Settings and per-frame fault-front samples of the measures, which live in dem/measures.hpp.
using MeasureOptions = dem::MeasureOptions;
using FrontSample = dem::FrontSample;

struct VelocityWindowFit {
  std::string window;  // "a_b"
  FitRecord fit;
  double fit_converged = NAN;  // fit_converged() of its file: 1, 0, NaN unknown
  // Hanging-wall boundary of the trishear zone, the line at fault + apex/2 from the +x axis
  // through the tip (docs/ARCHITECTURE.md, Conventions: the hanging wall lies on the left, above
  // the fault). Above 90 deg it dips away from the fault's dip direction: antithetic.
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
  // The DEM field's transition zone (dem::transition_zone) and its apex's distance to the nearer
  // of the moved basement corner and the fault front at the window start [length].
  dem::TransitionZone zone;
  double apex_distance = NAN;
  double slip_increment = NAN;              // (b - a) x slip_per_step, signed (< 0 normal) [length]
  double hw_vector_misalignment_deg = NAN;  // |zone.hanging_wall_angle_deg - fault dip|
  // The boundary's dip counted against the fault: an antithetic dip d as d, a synthetic one as
  // 180 - d (continuous through the vertical; the paper's Fig. 11b boundary: 25).
  [[nodiscard]] double dem_hw_boundary_antithetic_deg() const {
    return dem_hw_boundary_antithetic ? dem_hw_boundary_dip_deg : 180.0 - dem_hw_boundary_dip_deg;
  }
  // Velocity-fit rms over the slip increment's magnitude (the field's scale).
  [[nodiscard]] double rms_norm() const { return fit.rms / std::abs(slip_increment); }
};

// Measures of one stored frame (slip > 0): its own top surface (/surface/<step>, measure_surface)
// and its fault front (front_propagation).
struct FrameMeasures {
  long step = 0;
  double slip = NAN;
  double limb_dip_deg = NAN, zone_width = NAN, chord_dip_deg = NAN;
  double front_up_dip_distance = NAN;
  int front_bonds = 0, broken_bonds = 0;
  double localisation_index = NAN;
  dem::SurfaceVoids voids;  // cavities, overhangs and the scarp of the frame's positions
};

// One estimator's fit of a run (study/estimators.hpp): its record (present = false when its file
// is missing) and fit_converged() of its file.
struct EstimatorFit {
  std::string estimator;
  FitRecord fit;
  double converged = NAN;
};

struct CaseMeasures {
  std::string name;
  int packing = 1;         // packing k of the case (assembly seed = the case's seed + k - 1)
  std::uint64_t seed = 0;  // the run's assembly seed
  double breaking_strain = NAN, dip_deg = NAN;
  dem::Sense sense = dem::Sense::reverse;  // the run file's sense (slips < 0 when normal)
  // Beyond the paper's homogeneous, pre-kinematic cover: the run's [[layer]] count (0:
  // homogeneous), their thickness-weighted mean breaking strain (breaking_strain when homogeneous),
  // and the growth-strata rate (0: none).
  int layers = 0;
  double mean_breaking_strain = NAN;
  double growth_rate = 0;
  long particles = 0, steps = 0;
  double final_slip = NAN;
  // The run's gravity number G = (M g / W) / (K eps_b) (docs/calibration.md; NaN: a run file
  // written before it was stored).
  double gravity_number = NAN;
  // Tip propagation: slope of the tracked tip's distance from the initial basement tip, along the
  // fault (up-dip unit vector (cos d, sin d)), against slip, least squares over the samples with
  // the tip inside the cover (below the surface by breach_margin). NaN with < 3 such samples.
  double measured_ps = NAN;
  int ps_samples = 0;
  // Final tracked tip relative to the moved basement tip (the hanging-wall corner).
  double fault_angle_in_cover_deg = NAN;  // angle of the corner->tip line; NaN if < 1 unit long
  double tip_height_fraction = NAN;  // (tip y - corner y) / (surface y above the tip - corner y)
  bool tip_breached = false;         // the tip reached the surface (within breach_margin)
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
  double front_height_fraction = NAN;  // last frame, as tip_height_fraction
  bool front_breached = false;         // last frame's front within breach_margin of the surface
  double front_depth = NAN;            // last frame: surface y above the front - front y [length]
  double final_front_x = NAN, final_front_y = NAN;
  int final_front_bonds = 0;
  // Forelimb mean dip between the hinges (dem::forelimb_mean_dip_deg on the final surface with
  // the undeformed levels below); NaN when the relief is below zone_threshold.
  double forelimb_dip_deg = NAN;
  double forelimb_max_dip_deg =
      NAN;  // steepest smoothed slope: /surface/<last> attribute (dem::forelimb_dip_deg)
  double forelimb_limb_width =
      NAN;  // [length] first to last bin centre of the limb the mean dip rests on
  double zone_width =
      NAN;  // [length] between the hinges (zone_relief_fraction); NaN without relief
  double zone_width_threshold =
      NAN;  // [length] departure by more than zone_threshold (the first definition)
  double footwall_level = NAN, hanging_wall_level = NAN;  // undeformed surface heights [length]
  long bonds = 0, broken_bonds = 0;
  // Final surface: the hinges of zone_width, the chord dip between them, the fraction of the zone
  // on the hanging-wall side of the basement fault line at mid-relief (dem::hanging_wall_fraction).
  double zone_hinge_left = NAN, zone_hinge_right = NAN, surface_chord_dip_deg = NAN,
         zone_hw_fraction = NAN;
  // The marker beds at the last frame (dem::measure_beds, the main fault of the last front
  // cluster): every bed top, and three of them: the upper bed (top of bed B-2, the highest
  // complete one: bed B-1's top is the surface), the mid-cover bed (the top nearest half the
  // surface's initial height) and the deepest bed top with a measured zone width. -1: none.
  dem::BedMeasures beds;
  int upper_bed = -1, mid_bed = -1, deep_bed = -1;
  double mid_bed_hw_fraction = NAN;
  double zone_widening = NAN;             // surface zone_width - the deepest bed top's [length]
  double zone_width_base_fraction = NAN;  // beds.width_at_base / zone_width
  // The last frame's front cluster: its main fault (principal segment) angle, the corner->front
  // line's angle [deg from +x], the localisation index about the main fault, the fraction of all
  // broken bonds in the cluster.
  double front_cluster_angle_deg = NAN, front_line_angle_deg = NAN;
  double localisation_index = NAN, front_cluster_fraction = NAN;
  // Cavities, overhangs and the scarp of the last stored frame (dem::surface_voids; lines 0, values
  // NaN without a frame).
  dem::SurfaceVoids voids;
  std::vector<FrameMeasures> frame_measures;  // every stored frame with slip > 0, in step order
  // Between the first and the last displacement window: the velocity-fit tip's advance along the
  // fault, the front's advance between the windows' start frames, and their ratio.
  double vel_tip_advance = NAN, front_window_advance = NAN;
  // History fit per bed (last frame, free discs): rms of |trishear forward(initial) - position|
  // per bed, the model run to the last frame's slip (hist_model_slip: the fitted slip scaled by
  // the DEM's slip ratio of the last frame to the last fitted frame), and its least-squares
  // slope against the bed's mean initial height.
  double hist_model_slip = NAN;
  std::vector<double> hist_bed_rms;
  double hist_bed_rms_slope = NAN;
  FitRecord fit;                                     // run-file mode, last frame
  FitRecord history;                                 // run-file mode, every frame fitted together
  double fit_converged = NAN, hist_converged = NAN;  // fit_converged() of each
  FitRecord growth_fit;  // growth runs: the last frame with its growth-bed tops (fit-growth.json)
  double growth_fit_converged = NAN;
  // The p/s estimators' fits (study/estimators.hpp), in the estimators' order: each present when
  // its file exists (`ls` is `history` again).
  std::vector<EstimatorFit> estimates;
  [[nodiscard]] const EstimatorFit* estimate(const std::string& estimator) const {
    for (const EstimatorFit& e : estimates)
      if (e.estimator == estimator) return &e;
    return nullptr;
  }
  std::vector<VelocityWindowFit> velocity;  // one per stored displacement window, in step order
};

// Fit output file of a case: <dir>/fit.json, <dir>/fit-history.json (`--frame all`),
// <dir>/fit-velocity-<a>_<b>.json.
std::filesystem::path fit_path(const std::filesystem::path& case_dir);
std::filesystem::path history_fit_path(const std::filesystem::path& case_dir);
std::filesystem::path velocity_fit_path(const std::filesystem::path& case_dir,
                                        const std::string& window);

// A case's fit file (read_fit_json), or an absent record (present = false, values NaN) when the
// file does not exist.
FitRecord read_case_fit(const std::filesystem::path& path);

// Whether a case's fit file says its fit converged: its top-level JSON `converged` key, 1 (true)
// or 0 (false); NaN (unknown) when the file or the key is absent (fits written before
// `tridem fit` recorded convergence) or unreadable.
double fit_converged(const std::filesystem::path& path);

// The p/s nodes of a fit's profile whose re-fitted rms lies within `tolerance` (relative) of the
// lowest node's: [lowest, highest] such node, NaN without a profile. How flat the misfit is in
// p/s: an indication, not a confidence interval (DEM residuals are spatially correlated).
constexpr double kPsProfileTolerance = 0.01;
std::pair<double, double> ps_profile_range(const FitRecord& f,
                                           double tolerance = kPsProfileTolerance);

// The run's geometry as the dem measures take it.
dem::Geometry run_geometry(const RunData& run);

// What measure_run (and, with `windows`, measure_case) reads of a run file: the header, every
// frame's positions and (with `windows`) every displacement window. InputError naming `field`.
RunData read_measured_run(const std::filesystem::path& run_file, const std::string& field,
                          bool windows);

// The frames of the history fit (docs/sweep.md "Fits"): where the broken-bond front breaches
// the cover (a front frame with broken bonds not below its surface by breach_margin), the
// frames with slip > 0 before the first such frame, ascending; nullopt where it never breaches
// (every frame is fitted). Trishear models a blind tip; a breached fault is not one.
std::optional<std::vector<long>> frames_before_breach(const CaseMeasures& m);

// Measures a completed run (the dem measures on the run's arrays). Pure: no file access.
CaseMeasures measure_run(const RunData& run, const MeasureOptions& options);

// The fit measures of a run given its fits (m.fit, m.history, m.velocity's fits and DEM
// transition measures): per-bed rms of the history fit, the velocity-fit tip's advance. Pure.
void measure_fits(const RunData& run, CaseMeasures& m);

// rms of `residual` (distance per disc) per bed id (0 ... beds - 1, NaN for an empty bed).
std::vector<double> rms_per_bed(const std::vector<double>& residual,
                                const std::vector<std::int32_t>& bed, int beds);

// measure_run on <dir>/run.h5 plus the fit files beside it.
CaseMeasures measure_case(const std::filesystem::path& case_dir, const std::string& name,
                          const MeasureOptions& options);

// The history p/s when the history fit has no parameter on a bound and is not known to have
// stopped short of convergence (else NaN: the data, or the fit, do not determine it).
double determined_history_ps(const CaseMeasures& m);

// Window key "a_b" of a displacement window.
std::string window_key(long a, long b);

}  // namespace tridem::app::study
