#include "study/statements/declarations.hpp"

#include "study/measure.hpp"

namespace tridem::app::study {

namespace {

using verdicts::kDecreasing;
using verdicts::kHighestLast;
using verdicts::kIncreasing;
constexpr verdicts::Rule gt(double t) {
  return verdicts::greater_than(t);
}
constexpr verdicts::Rule lt(double t) {
  return verdicts::less_than(t);
}
constexpr verdicts::Rule in(double lo, double hi) {
  return verdicts::between(lo, hi);
}

// Every statement of sections 3 and 4 (the list and rules of docs/sweep.md). Existing statements
// 1-7 of the earlier table are S4, S7, S9, S15, S20, S24, S29 with their measures. The
// statements with normal_faults = false are about contraction or quote a number of the paper's
// reverse models: S4 (the standard model's 25 deg), S6, S11, S13, S14 and S25 (thickening and
// hinge faulting of a contractional fold), S7 (the 45 deg of the standard model's fault), S8 (a
// hanging-wall anticline and footwall syncline: the drag folds of a reverse fault), S29 (the
// antithetic boundary of Fig. 11b). The others are geometric or kinematic (widening, asymmetry,
// steepening, localisation, p/s, the velocity field) and are judged on normal cases too.
std::vector<StatementDecl> make_statement_table() {
  const double breach = MeasureOptions{}.breach_margin;
  const std::vector<CheckDecl> thinning_thickening_standard = {
      {"anticline_thickness_ratio", Cases::standard, lt(1)},
      {"syncline_thickness_ratio", Cases::standard, gt(1)},
      {"hinge_broken_density_excess", Cases::standard, gt(0)}};
  auto at = [](std::vector<CheckDecl> checks, Cases c) {
    for (CheckDecl& k : checks) k.cases = c;
    return checks;
  };
  return std::vector<StatementDecl>{
      {"S1",
       "an upward-widening monocline forms above the basement fault (standard; abstract: in all "
       "cases)",
       "zone width between the hinges of each bed top against its initial height: least-squares "
       "slope; surface width minus the deepest measured bed top's",
       {{"zone_width_height_slope", Cases::standard, gt(0)},
        {"zone_widening", Cases::standard, gt(0)}},
       {"zone_width", "mid_bed_zone_width", "deep_bed_zone_width", "deep_bed_height"}},
      {"S2",
       "the monocline is slightly asymmetric, more of the fold in the future hanging wall",
       "fraction of the surface zone left of the basement fault line from the moved corner, at "
       "mid-relief",
       {{"zone_hw_fraction", Cases::standard, in(0.5, 0.8)}},
       {"mid_bed_hw_fraction"}},
      {"S3",
       "through time the limb steepens and the fold tightens",
       "forelimb mean dip of each stored frame's surface",
       {{"surface_limb_dip_deg", Cases::frames_standard, kIncreasing}},
       {"surface_chord_dip_deg", "surface_zone_width"}},
      {"S4",
       "the final surface dip reaches approximately 25 deg (Fig. 4d)",
       "forelimb mean dip between the hinges (surface); chord dip between the hinges, and both on "
       "the upper bed top beside it",
       {{"forelimb_dip_deg", Cases::standard, in(20, 30)}},
       {"surface_chord_dip_deg", "forelimb_max_dip_deg", "upper_bed_limb_dip_deg",
        "upper_bed_chord_dip_deg"},
       /*normal_faults=*/false,
       /*figure=*/"4d"},
      {"S5",
       "within the monocline the dip of beds increases with depth and towards the fault tip",
       "forelimb mean dip of each bed top against its initial height: least-squares slope",
       {{"bed_dip_height_slope", Cases::standard, lt(0)}},
       {"forelimb_dip_deg", "mid_bed_limb_dip_deg", "deep_bed_limb_dip_deg"}},
      {"S6",
       "thinning (extensional faulting) in anticlinal regions, thickening (folding) in synclinal "
       "regions",
       "orthogonal bed thickness / initial, +-5 units about each bed top's hinges; broken bonds "
       "per unit bed area there (anticline - syncline)",
       thinning_thickening_standard,
       {"anticline_broken_density", "syncline_broken_density", "hinge_beds"},
       /*normal_faults=*/false},
      {"S7",
       "the fault propagates up-section into the cover at approximately 45 deg",
       "principal direction of the broken bonds within the tracked tip's reach of the corner; "
       "beside it the front cluster's main fault and the corner-front line",
       {{"fault_angle_in_cover_deg", Cases::standard, in(35, 55)}},
       {"front_cluster_angle_deg", "front_line_angle_deg"},
       /*normal_faults=*/false},
      {"S8",
       "the fault cuts the fold: a hanging-wall anticline and a footwall syncline beside the fault "
       "plane",
       "bed tops the front cluster's main fault cuts: fraction with curvature < 0 on the "
       "hanging-wall side and > 0 on the footwall side (6 units each side)",
       {{"fault_fold_pair_fraction", Cases::standard, gt(0.5)}},
       {"fault_cut_beds", "fault_fold_curvature"},
       /*normal_faults=*/false},
      {"S9",
       "the fault does not propagate through the entire thickness of the cover",
       "depth of the last frame's broken-bond front below the surface",
       {{"front_depth", Cases::standard, gt(breach)}},
       {"front_height_fraction", "front_breached", "tip_height_fraction"}},
      {"S10",
       "in all four dip models an upward-widening monocline develops",
       "S1 in every model of the dip series",
       {{"zone_width_height_slope", Cases::dips, gt(0)}, {"zone_widening", Cases::dips, gt(0)}},
       {"zone_width"}},
      {"S11",
       "a shallower basement dip gives more homogeneous thickening of the monocline limb (30 deg)",
       "orthogonal thickness / initial along the limb between each bed top's hinges: mean at dip "
       "30; coefficient of variation along the limb with dip",
       {{"limb_thickness_ratio", Cases::dip30, gt(1)},
        {"limb_thickness_cv", Cases::dips, kIncreasing}},
       {},
       /*normal_faults=*/false},
      {"S12",
       "at 30 deg the zone is still broadly triangular and focused on the basement fault tip",
       "S1 at dip 30; zone width extrapolated to the cover base over the surface width",
       {{"zone_width_height_slope", Cases::dip30, gt(0)},
        {"zone_width_base_fraction", Cases::dip30, lt(0.25)}},
       {"zone_width_at_base", "zone_width"}},
      {"S13",
       "steeper dips increase extensional faulting within the monocline, particularly in the "
       "anticlinal hinge",
       "broken bonds per unit bed area in the anticlinal hinge windows",
       {{"anticline_broken_density", Cases::dips, kIncreasing}},
       {},
       /*normal_faults=*/false},
      {"S14",
       "at 80 deg: contemporaneous extensional faulting in the anticlinal hinge and thickening in "
       "the synclinal hinge",
       "S6 at dip 80",
       at(thinning_thickening_standard, Cases::dip80),
       {"anticline_broken_density", "syncline_broken_density"},
       /*normal_faults=*/false},
      {"S15",
       "weaker cover gives a broader upward-widening zone of deformation",
       "surface zone width between the hinges; the mid-cover bed top's beside it",
       {{"zone_width", Cases::strengths, kDecreasing}},
       {"mid_bed_zone_width", "zone_width_threshold"}},
      {"S16",
       "weaker cover gives shallower surface dips",
       "forelimb mean dip (surface)",
       {{"forelimb_dip_deg", Cases::strengths, kIncreasing}},
       {"surface_chord_dip_deg", "upper_bed_limb_dip_deg"}},
      {"S17",
       "weaker cover gives more thinning and thickening of units within the monocline",
       "rms of log(orthogonal thickness / initial) over the limb bins of every bed",
       {{"zone_thickness_log_rms", Cases::strengths, kDecreasing}},
       {}},
      {"S18",
       "weaker cover gives less discrete faulting or localisation",
       "localisation index: fraction of broken bonds within 2 mean rest lengths of the front "
       "cluster's main fault",
       {{"localisation_index", Cases::strengths, kIncreasing}},
       {"front_cluster_fraction"}},
      {"S19",
       "weaker cover gives limited fault propagation",
       "front height fraction of the cover; front p/s",
       {{"front_height_fraction", Cases::strengths, kIncreasing},
        {"front_ps", Cases::strengths, kIncreasing}},
       {}},
      {"S20",
       "ultra-weak cover: fold like trishear with low p/s (~1)",
       "p/s of the study's estimator, the noise-floor robust pairs fit (n/a for a packing whose "
       "fit sits on a bound); the least-squares history fit beside",
       {{"robust_ps_determined", Cases::weak, in(0.5, 1.5)}},
       {"hist_ps_determined", "fit_ps", "measured_ps", "front_ps", "robust_ambiguous"}},
      {"S21",
       "strong cover: a narrower zone with steeper surface dips",
       "surface zone width; forelimb mean dip",
       {{"zone_width", Cases::standard_strong, kDecreasing},
        {"forelimb_dip_deg", Cases::standard_strong, kIncreasing}},
       {}},
      {"S22",
       "strong cover: less marked thinning or thickening",
       "S17's rms of log thickness ratio",
       {{"zone_thickness_log_rms", Cases::standard_strong, kDecreasing}},
       {}},
      {"S23",
       "strong cover: localisation on a single fault",
       "localisation index highest at the strongest cover; the front cluster holds most broken "
       "bonds",
       {{"localisation_index", Cases::strengths, kHighestLast},
        {"front_cluster_fraction", Cases::strong, gt(0.5)}},
       {}},
      {"S24",
       "strong cover: more rapid fault propagation, p/s ~2-3",
       "p/s of the study's estimator, the noise-floor robust pairs fit (n/a for a packing whose "
       "fit sits on a bound); the least-squares history fit beside",
       {{"robust_ps_determined", Cases::strong, in(1.5, 3.5)}},
       {"hist_ps_determined", "fit_ps", "measured_ps", "front_ps", "robust_ambiguous"}},
      {"S25",
       "strong cover: only minor footwall synclines and hanging-wall anticlines",
       "S8's curvature amplitude (footwall - hanging-wall side) / 2",
       {{"fault_fold_curvature", Cases::standard_strong, kDecreasing}},
       {},
       /*normal_faults=*/false},
      {"S26",
       "strong models: early folding, later localisation onto a single fault",
       "localisation index of each stored frame",
       {{"localisation_index", Cases::frames_strong, kIncreasing}},
       {"front_bonds"}},
      {"S27",
       "ultra-weak and strong: the velocity transition is an upward-widening, broadly triangular "
       "zone attached to the fault tip",
       "first window, DEM field: d(transition width)/dy over cell rows; its apex's distance to the "
       "nearer of the moved corner and the front",
       {{"transition_width_slope", Cases::weak_and_strong, gt(0)},
        {"transition_apex_distance", Cases::weak_and_strong, lt(5)}},
       {"transition_rows"}},
      {"S28",
       "strong: smooth decrease of velocity magnitude and orientation from hanging wall to "
       "footwall; hanging-wall vectors sub-parallel to the fault",
       "first window: fraction of rows with a monotonic decrease (tolerance 0.1); hanging-wall "
       "mean vector's angle from the dip",
       {{"transition_monotonic_fraction", Cases::strong, gt(0.8)},
        {"hw_vector_misalignment_deg", Cases::strong, lt(10)}},
       {}},
      {"S29",
       "strong: the transition zone's hanging-wall boundary dips antithetically at approximately "
       "25 deg (Fig. 11b)",
       "first window, DEM field boundary counted against the fault (antithetic d: d; synthetic d: "
       "180 - d); beside it the angle between the boundary and the fault line (0-90; the paper's "
       "25 deg antithetic dip on its 45 deg fault is 70)",
       {{"dem_hw_boundary_antithetic_deg", Cases::strong, in(15, 35)}},
       {"dem_hw_boundary_fault_angle_deg", "dem_hw_boundary_dip_deg", "vel_hw_boundary_dip_deg"},
       /*normal_faults=*/false,
       /*figure=*/"11b"},
      {"S30",
       "the strong field is very similar to a trishear field with a linear decrease (s = 1)",
       "first window: velocity-fit rms / slip increment over the hanging wall's own scatter (DEM "
       "noise floor)",
       {{"vel_rms_excess", Cases::strong, lt(2)}},
       {"vel_rms_norm", "hw_scatter_norm", "vel_converged"}},
      {"S31",
       "ultra-weak: the velocity field departs significantly from trishear",
       "first window: velocity-fit rms / slip increment",
       {{"vel_rms_norm", Cases::strong_weak, kIncreasing}},
       {"vel_rms_excess", "vel_converged"}},
      {"S32",
       "strong, 660,000-693,000: the zone of active deformation migrates with the fault tip",
       "velocity-fit tip's up-dip advance from the first to the last window, and over the front's "
       "advance between the windows' starts",
       {{"vel_tip_advance", Cases::strong, gt(0)},
        {"vel_tip_advance_ratio", Cases::strong, in(0.5, 2)}},
       {"front_window_advance", "vel_converged"}},
      {"S33",
       "p/s >= 1 by definition for a rigid basement",
       "p/s of the study's estimator (robust); front p/s, in every model: p/s >= 1 is a bound, "
       "judged consistent "
       "unless a case's mean is shown below 1; the 95 % t intervals say whether the data "
       "constrain p/s below 1 at all",
       {{"robust_ps_determined", Cases::every, verdicts::at_least(1)},
        {"front_ps", Cases::every, verdicts::at_least(1)}},
       {"hist_ps_determined", "hist_converged"}},
      {"S34",
       "p/s is a gross reflection of the strength of the cover",
       "p/s of the study's estimator (robust); the least-squares history fit beside",
       {{"robust_ps_determined", Cases::strengths, kIncreasing}},
       {"hist_ps_determined", "front_ps", "robust_ambiguous"}},
      {"S35",
       "the kinematic model reproduces the deeper geometry",
       "history fit, last frame: rms of each bed's discs against the bed's initial height "
       "(least-squares slope)",
       {{"hist_bed_rms_slope", Cases::every, gt(0)}},
       {"hist_bed_rms_bottom", "hist_bed_rms_top", "hist_converged"}},
      // Trend tests (T*): one row per p/s measure, every packing a point against log10 eps_b.
      {"T1",
       "p/s is a gross reflection of the strength of the cover (S34): the trend test",
       "history-fit p/s of every packing against log10 breaking strain: OLS slope, its t test "
       "(n - 2 df) and 95 % interval; Jonckheere-Terpstra test over the cases beside it",
       {{"hist_ps_determined", Cases::strengths, verdicts::slope(true, true)}},
       {"hist_converged"}},
      // The same trend by the other estimators (apps/study/estimators.cpp; docs/sweep.md
      // "Estimators"): the loss, the observations and the frames are part of the answer.
      {"T2",
       "the trend of T1 by the noise-floor robust pairs fit (estimator robust)",
       "robust-fit p/s of every packing against log10 breaking strain, as T1",
       {{"robust_ps_determined", Cases::strengths, verdicts::slope(true, true)}},
       {"robust_ambiguous"}},
      {"T3",
       "the trend of T1 from the bed tops of the last frame alone (estimator horizons)",
       "horizons-fit p/s of every packing against log10 breaking strain, as T1",
       {{"horizons_ps_determined", Cases::strengths, verdicts::slope(true, true)}},
       {"horizons_ambiguous"}},
      {"T4",
       "the trend of T1 with every frame fitted (estimator ls-every)",
       "ls-every p/s of every packing against log10 breaking strain, as T1",
       {{"ls_every_ps_determined", Cases::strengths, verdicts::slope(true, true)}},
       {"ls_every_ambiguous"}},
      {"T5",
       "the trend of T1 on the early frames common to every packing (estimator ls-early)",
       "ls-early p/s of every packing against log10 breaking strain, as T1",
       {{"ls_early_ps_determined", Cases::strengths, verdicts::slope(true, true)}},
       {"ls_early_ambiguous"}},
  };
}

}  // namespace

bool reads_frames(Cases c) {
  return c == Cases::frames_standard || c == Cases::frames_strong;
}

const std::vector<StatementDecl>& statement_table() {
  static const std::vector<StatementDecl> table = make_statement_table();
  return table;
}

const LayeringDecl& layering_statement() {
  static const LayeringDecl l1{
      "L1",
      "mechanically-layered cover stratigraphy would promote more kink-like geometries (section "
      "5)",
      {{"forelimb_max_dip_deg", Cases::every, kIncreasing},
       {"zone_width", Cases::every, kDecreasing}},
      {"forelimb_dip_deg", "forelimb_limb_width", "upper_bed_limb_dip_deg", "mid_bed_limb_dip_deg",
       "hist_ps_determined", "localisation_index", "broken_bonds"}};
  return l1;
}

}  // namespace tridem::app::study
