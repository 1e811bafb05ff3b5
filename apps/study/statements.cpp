#include "study/statements.hpp"

#include <algorithm>
#include <cstdio>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "study/cases.hpp"

namespace tridem::app::study {

namespace {

// ---- which cases a check reads -----------------------------------------------------------------

enum class Cases {
  standard,  // dip 45, breaking strain 0.05
  weak,
  strong,  // lowest / highest breaking strain at dip 45 (of at least two)
  dip30,
  dip80,            // breaking strain 0.05
  dips,             // breaking strain 0.05, by dip
  strengths,        // dip 45, by breaking strain
  standard_strong,  // [standard, strong]
  strong_weak,      // [strong, weak]
  weak_and_strong,  // [weak, strong], each on its own
  every,            // every case, in table order
  frames_standard,  // the standard case's stored frames, by slip
  frames_strong,    // the strongest case's stored frames, by slip
};

bool near(double a, double b) {
  return std::abs(a - b) < 1e-9 * std::max(1.0, std::abs(b));
}

std::string g3(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string stats_text(const Stats& s) {
  if (s.n == 0) return "n/a";
  if (s.n == 1) return g3(s.mean) + " (1)";
  return g3(s.mean) + " ± " + g3(s.sd) + " (" + std::to_string(s.n) + ")";
}

// The cases of one fault sense. Reverse: the paper's selections. Normal (extension, beyond the
// paper): the strength series is the normal cases at their most frequent dip, the dip series
// those at breaking strain 0.05, and the standard model's checks read every normal case, each
// on its own (the paper's standard is a reverse model; see select()).
struct Study {
  dem::Sense sense = dem::Sense::reverse;
  std::vector<const CaseEnsemble*> all, strengths, dips;
  const CaseEnsemble* standard = nullptr;
  const CaseEnsemble* weak = nullptr;
  const CaseEnsemble* strong = nullptr;
  double strength_dip = 45;

  Study(const std::vector<CaseEnsemble>& cases, dem::Sense of_sense) : sense(of_sense) {
    std::map<double, int> at_dip;
    for (const CaseEnsemble& e : cases)
      if (!e.runs.empty() && e.runs.front().sense == sense) ++at_dip[e.runs.front().dip_deg];
    if (sense == dem::Sense::normal && !at_dip.empty())
      strength_dip = std::max_element(at_dip.begin(), at_dip.end(), [](auto& a, auto& b) {
                       return a.second < b.second;
                     })->first;
    for (const CaseEnsemble& e : cases) {
      if (e.runs.empty() || e.runs.front().sense != sense) continue;
      const CaseMeasures& m = e.runs.front();
      all.push_back(&e);
      if (near(m.dip_deg, strength_dip)) strengths.push_back(&e);
      if (near(m.breaking_strain, 0.05)) dips.push_back(&e);
      if (sense == dem::Sense::reverse && near(m.dip_deg, 45) && near(m.breaking_strain, 0.05))
        standard = &e;
    }
    std::stable_sort(strengths.begin(), strengths.end(), [](auto* a, auto* b) {
      return a->runs.front().breaking_strain < b->runs.front().breaking_strain;
    });
    std::stable_sort(dips.begin(), dips.end(), [](auto* a, auto* b) {
      return a->runs.front().dip_deg < b->runs.front().dip_deg;
    });
    if (strengths.size() >= 2) weak = strengths.front(), strong = strengths.back();
  }
  const CaseEnsemble* at_dip(double dip) const {
    for (const CaseEnsemble* e : dips)
      if (near(e->runs.front().dip_deg, dip)) return e;
    return nullptr;
  }
};

bool has_cases(const std::vector<CaseEnsemble>& cases, dem::Sense sense) {
  return std::any_of(cases.begin(), cases.end(), [&](const CaseEnsemble& e) {
    return !e.runs.empty() && e.runs.front().sense == sense;
  });
}

// The selection a check reads in this study. No standard model among normal faults: its checks
// read every case (each must agree), its frames the strongest cover's, and "standard vs
// strongest" the weakest against the strongest.
Cases for_sense(const Study& s, Cases c) {
  if (s.sense == dem::Sense::reverse) return c;
  if (c == Cases::standard) return Cases::every;
  if (c == Cases::frames_standard) return Cases::frames_strong;
  if (c == Cases::standard_strong) return Cases::weak_and_strong;
  return c;
}

std::string eps_label(const CaseEnsemble* e) {
  return "eps_b " + num(e->runs.front().breaking_strain);
}
std::string dip_label(const CaseEnsemble* e) {
  return "dip " + num(e->runs.front().dip_deg);
}

// The cases of a selection with their labels; empty when a case is missing.
std::vector<std::pair<std::string, const CaseEnsemble*>> select(const Study& s, Cases c) {
  using P = std::vector<std::pair<std::string, const CaseEnsemble*>>;
  auto one = [](const std::string& label, const CaseEnsemble* e) {
    return e ? P{{label, e}} : P{};
  };
  auto two = [](const std::string& la, const CaseEnsemble* a, const std::string& lb,
                const CaseEnsemble* b) {
    return a && b ? P{{la, a}, {lb, b}} : P{};
  };
  c = for_sense(s, c);
  switch (c) {
    case Cases::standard:
    case Cases::frames_standard:
      return one("standard", s.standard);
    case Cases::weak:
      return s.weak ? one(eps_label(s.weak), s.weak) : P{};
    case Cases::strong:
    case Cases::frames_strong:
      return s.strong ? one(eps_label(s.strong), s.strong) : P{};
    case Cases::dip30:
      return one("dip 30", s.at_dip(30));
    case Cases::dip80:
      return one("dip 80", s.at_dip(80));
    case Cases::dips: {
      P p;
      for (auto* e : s.dips) p.emplace_back(dip_label(e), e);
      return p.size() >= 2 ? p : P{};
    }
    case Cases::strengths: {
      P p;
      for (auto* e : s.strengths) p.emplace_back(eps_label(e), e);
      return p.size() >= 2 ? p : P{};
    }
    case Cases::standard_strong:
      return s.strong && s.strong != s.standard
                 ? two("standard", s.standard, "strong " + eps_label(s.strong), s.strong)
                 : P{};
    case Cases::strong_weak:
      return s.weak ? two("strong " + eps_label(s.strong), s.strong, "weak " + eps_label(s.weak),
                          s.weak)
                    : P{};
    case Cases::weak_and_strong:
      return s.weak ? two("weak " + eps_label(s.weak), s.weak, "strong " + eps_label(s.strong),
                          s.strong)
                    : P{};
    case Cases::every: {
      P p;
      for (auto* e : s.all) p.emplace_back(e->name, e);
      return p;
    }
  }
  return {};
}

std::string cases_text(Cases c) {
  switch (c) {
    case Cases::standard:
      return "standard";
    case Cases::weak:
      return "weakest at dip 45";
    case Cases::strong:
      return "strongest at dip 45";
    case Cases::dip30:
      return "dip 30";
    case Cases::dip80:
      return "dip 80";
    case Cases::dips:
      return "dip series (eps_b 0.05)";
    case Cases::strengths:
      return "strength series (dip 45)";
    case Cases::standard_strong:
      return "standard vs strongest";
    case Cases::strong_weak:
      return "strongest vs weakest";
    case Cases::weak_and_strong:
      return "weakest and strongest";
    case Cases::every:
      return "every case";
    case Cases::frames_standard:
      return "standard, stored frames";
    case Cases::frames_strong:
      return "strongest, stored frames";
  }
  return "";
}

bool per_frame(Cases c) {
  return c == Cases::frames_standard || c == Cases::frames_strong;
}

// ---- rules
// ---------------------------------------------------------------------------------------

enum class RuleKind { above, below, within, increasing, decreasing, highest_last };
struct Rule {
  RuleKind kind;
  double lo = NAN, hi = NAN;
};
Rule gt(double t) {
  return {RuleKind::above, t, NAN};
}
Rule lt(double t) {
  return {RuleKind::below, NAN, t};
}
Rule in(double lo, double hi) {
  return {RuleKind::within, lo, hi};
}
const Rule kIncreasing{RuleKind::increasing};
const Rule kDecreasing{RuleKind::decreasing};
const Rule kHighestLast{RuleKind::highest_last};

std::string rule_text(const Rule& r, Cases c) {
  const std::string along = c == Cases::dips        ? " with dip"
                            : c == Cases::strengths ? " with eps_b"
                            : per_frame(c)          ? " with slip"
                                                    : "";
  switch (r.kind) {
    case RuleKind::above:
      return "> " + g3(r.lo) + " (2 SE)";
    case RuleKind::below:
      return "< " + g3(r.hi) + " (2 SE)";
    case RuleKind::within:
      return "within " + g3(r.lo) + " to " + g3(r.hi) + " (2 SE)";
    case RuleKind::increasing:
      return "increasing" + along + " (trend rule)";
    case RuleKind::decreasing:
      return "decreasing" + along + " (trend rule)";
    case RuleKind::highest_last:
      return "highest at the strongest (2 SE of each pair)";
  }
  return "";
}

Verdict combine(const std::vector<Verdict>& vs) {
  if (vs.empty()) return Verdict::undetermined;
  if (std::any_of(vs.begin(), vs.end(), [](Verdict v) { return v == Verdict::differs; }))
    return Verdict::differs;
  if (std::all_of(vs.begin(), vs.end(), [](Verdict v) { return v == Verdict::agrees; }))
    return Verdict::agrees;
  return Verdict::undetermined;
}

// 2 x the standard error of the difference of two means; NaN without scatter.
double pair_margin(const Stats& a, const Stats& b) {
  if (a.n < 2 || b.n < 2) return NAN;
  return 2 * std::sqrt(a.sd * a.sd / a.n + b.sd * b.sd / b.n);
}
// +1: b exceeds a by the margin, -1: a exceeds b, 0: not separated.
int separated(const Stats& a, const Stats& b) {
  const double m = pair_margin(a, b);
  if (!std::isfinite(m) || !std::isfinite(a.mean) || !std::isfinite(b.mean)) return 0;
  return b.mean - a.mean > m ? 1 : a.mean - b.mean > m ? -1 : 0;
}

// ---- the statements --------------------------------------------------------------------------

// A check: a table column (frames.csv's for frame selections) on some cases, by a rule.
struct Check {
  std::string column;
  Cases cases;
  Rule rule;
};

struct Statement {
  std::string id, words, definition;
  std::vector<Check> checks;
  std::vector<std::string> also;  // columns reported beside, on the first check's cases
};

// The statements that are about contraction or quote a number of the paper's reverse models,
// not applicable to normal faults: S4 (the standard model's 25 deg), S6, S11, S13, S14 and S25
// (thickening and hinge faulting of a contractional fold), S7 (the 45 deg of the standard
// model's fault), S8 (a hanging-wall anticline and footwall syncline: the drag folds of a
// reverse fault), S29 (the antithetic boundary of Fig. 11b). The others are geometric or
// kinematic (widening, asymmetry, steepening, localisation, p/s, the velocity field) and are
// evaluated on the normal cases as on the reverse ones.
bool applies_to_normal_faults(const std::string& id) {
  static const std::set<std::string> contraction = {"S4",  "S6",  "S7",  "S8", "S11",
                                                    "S13", "S14", "S25", "S29"};
  return contraction.count(id) == 0;
}

// Every statement of sections 3 and 4 (the list and rules of docs/sweep.md). Existing statements
// 1-7 of the earlier table are S4, S7, S9, S15, S20, S24, S29 with their measures.
std::vector<Statement> statements() {
  const double breach = MeasureOptions{}.breach_margin;
  const std::vector<Check> thinning_thickening_standard = {
      {"anticline_thickness_ratio", Cases::standard, lt(1)},
      {"syncline_thickness_ratio", Cases::standard, gt(1)},
      {"hinge_broken_density_excess", Cases::standard, gt(0)}};
  auto at = [](std::vector<Check> checks, Cases c) {
    for (Check& k : checks) k.cases = c;
    return checks;
  };
  return {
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
        "upper_bed_chord_dip_deg"}},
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
       {"anticline_broken_density", "syncline_broken_density", "hinge_beds"}},
      {"S7",
       "the fault propagates up-section into the cover at approximately 45 deg",
       "principal direction of the broken bonds within the tracked tip's reach of the corner; "
       "beside it the front cluster's main fault and the corner-front line",
       {{"fault_angle_in_cover_deg", Cases::standard, in(35, 55)}},
       {"front_cluster_angle_deg", "front_line_angle_deg"}},
      {"S8",
       "the fault cuts the fold: a hanging-wall anticline and a footwall syncline beside the fault "
       "plane",
       "bed tops the front cluster's main fault cuts: fraction with curvature < 0 on the "
       "hanging-wall side and > 0 on the footwall side (6 units each side)",
       {{"fault_fold_pair_fraction", Cases::standard, gt(0.5)}},
       {"fault_cut_beds", "fault_fold_curvature"}},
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
       {}},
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
       {}},
      {"S14",
       "at 80 deg: contemporaneous extensional faulting in the anticlinal hinge and thickening in "
       "the synclinal hinge",
       "S6 at dip 80",
       at(thinning_thickening_standard, Cases::dip80),
       {"anticline_broken_density", "syncline_broken_density"}},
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
       "history-fit p/s (n/a for a packing whose history fit sits on a bound)",
       {{"hist_ps_determined", Cases::weak, in(0.5, 1.5)}},
       {"fit_ps", "measured_ps", "front_ps", "hist_converged"}},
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
       "history-fit p/s (n/a for a packing whose history fit sits on a bound)",
       {{"hist_ps_determined", Cases::strong, in(1.5, 3.5)}},
       {"fit_ps", "measured_ps", "front_ps", "hist_converged"}},
      {"S25",
       "strong cover: only minor footwall synclines and hanging-wall anticlines",
       "S8's curvature amplitude (footwall - hanging-wall side) / 2",
       {{"fault_fold_curvature", Cases::standard_strong, kDecreasing}},
       {}},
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
       "180 - d)",
       {{"dem_hw_boundary_antithetic_deg", Cases::strong, in(15, 35)}},
       {"dem_hw_boundary_dip_deg", "vel_hw_boundary_dip_deg"}},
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
       "history-fit p/s; front p/s, in every model",
       {{"hist_ps_determined", Cases::every, gt(1)}, {"front_ps", Cases::every, gt(1)}},
       {"hist_converged"}},
      {"S34",
       "p/s is a gross reflection of the strength of the cover",
       "history-fit p/s",
       {{"hist_ps_determined", Cases::strengths, kIncreasing}},
       {"front_ps", "hist_converged"}},
      {"S35",
       "the kinematic model reproduces the deeper geometry",
       "history fit, last frame: rms of each bed's discs against the bed's initial height "
       "(least-squares slope)",
       {{"hist_bed_rms_slope", Cases::every, gt(0)}},
       {"hist_bed_rms_bottom", "hist_bed_rms_top", "hist_converged"}},
  };
}

// The ensemble of a column over one case's runs, or of a frames.csv column at one frame step.
Stats case_stats(const std::string& column, const CaseEnsemble& e) {
  for (const auto& c : table_columns())
    if (c.name == column) {
      std::vector<double> v;
      for (const CaseMeasures& m : e.runs) v.push_back(c.number(m));
      return stats_of(v);
    }
  throw std::logic_error("statement column " + column + " is not a table column");
}

std::vector<std::pair<std::string, Stats>> frame_points(const std::string& column,
                                                        const CaseEnsemble& e) {
  const Column<FrameRow>* col = nullptr;
  for (const auto& c : frame_columns())
    if (c.name == column) col = &c;
  if (col == nullptr)
    throw std::logic_error("statement column " + column + " is not a frames column");
  // The paper's frames (figs 4-10) when the runs stored them, not the extra frames at the
  // displacement windows' starts.
  const std::vector<long> paper = paper_frame_steps(e.runs.front().steps);
  const bool have_paper = std::any_of(e.runs.begin(), e.runs.end(), [&](const CaseMeasures& m) {
    return std::any_of(m.frame_measures.begin(), m.frame_measures.end(),
                       [&](const FrameMeasures& f) {
                         return std::find(paper.begin(), paper.end(), f.step) != paper.end();
                       });
  });
  std::map<long, std::vector<double>> by_step;
  std::map<long, std::vector<double>> slips;
  for (const CaseMeasures& m : e.runs)
    for (const FrameMeasures& f : m.frame_measures) {
      if (have_paper && std::find(paper.begin(), paper.end(), f.step) == paper.end()) continue;
      by_step[f.step].push_back(col->number(FrameRow{&m, &f}));
      slips[f.step].push_back(f.slip);
    }
  std::vector<std::pair<std::string, Stats>> points;
  for (const auto& [step, values] : by_step)
    points.emplace_back("slip " + g3(stats_of(slips[step]).mean), stats_of(values));
  return points;
}

std::vector<std::pair<std::string, Stats>> points_of(const Study& s, const std::string& column,
                                                     Cases c) {
  std::vector<std::pair<std::string, Stats>> points;
  const auto selected = select(s, c);
  if (per_frame(c))
    return selected.empty() ? points : frame_points(column, *selected.front().second);
  for (const auto& [label, e] : selected) points.emplace_back(label, case_stats(column, *e));
  return points;
}

std::string points_text(const std::vector<std::pair<std::string, Stats>>& points) {
  if (points.empty()) return "case(s) not in this study";
  std::string t;
  for (const auto& [label, st] : points)
    t += (t.empty() ? "" : "; ") + label + ": " + stats_text(st);
  return t;
}

Verdict evaluate(const Rule& r, const std::vector<std::pair<std::string, Stats>>& points,
                 std::string& note) {
  if (points.empty()) return Verdict::undetermined;
  std::vector<Stats> st;
  for (const auto& p : points) st.push_back(p.second);
  switch (r.kind) {
    case RuleKind::above:
    case RuleKind::below:
    case RuleKind::within: {
      std::vector<Verdict> vs;
      for (const Stats& x : st)
        vs.push_back(r.kind == RuleKind::above   ? above(x, r.lo)
                     : r.kind == RuleKind::below ? below(x, r.hi)
                                                 : within(x, r.lo, r.hi));
      return combine(vs);
    }
    case RuleKind::increasing:
    case RuleKind::decreasing: {
      std::vector<int> open;
      const Verdict v = trend(st, r.kind == RuleKind::increasing, &open);
      std::string pairs;
      for (int i : open)
        pairs += (pairs.empty() ? "" : ", ") + points[i].first + " / " + points[i + 1].first;
      if (!pairs.empty() && points.size() > 2) note = "pairs not separated: " + pairs;
      return v;
    }
    case RuleKind::highest_last: {
      std::vector<Verdict> vs;
      for (std::size_t k = 0; k + 1 < st.size(); ++k) {
        const int d = separated(st[k], st.back());
        vs.push_back(d > 0 ? Verdict::agrees : d < 0 ? Verdict::differs : Verdict::undetermined);
      }
      return combine(vs);
    }
  }
  return Verdict::undetermined;
}

}  // namespace

Verdict above(const Stats& s, double t) {
  if (s.n < 2 || !std::isfinite(s.sd)) return Verdict::undetermined;
  const double m = 2 * s.sd / std::sqrt(static_cast<double>(s.n));
  return s.mean - m > t   ? Verdict::agrees
         : s.mean + m < t ? Verdict::differs
                          : Verdict::undetermined;
}

Verdict below(const Stats& s, double t) {
  if (s.n < 2 || !std::isfinite(s.sd)) return Verdict::undetermined;
  const double m = 2 * s.sd / std::sqrt(static_cast<double>(s.n));
  return s.mean + m < t   ? Verdict::agrees
         : s.mean - m > t ? Verdict::differs
                          : Verdict::undetermined;
}

Verdict within(const Stats& s, double lo, double hi) {
  if (s.n < 2 || !std::isfinite(s.sd)) return Verdict::undetermined;
  const double m = 2 * s.sd / std::sqrt(static_cast<double>(s.n));
  if (s.mean - m > lo && s.mean + m < hi) return Verdict::agrees;
  if (s.mean + m < lo || s.mean - m > hi) return Verdict::differs;
  return Verdict::undetermined;
}

Verdict trend(const std::vector<Stats>& points, bool increasing, std::vector<int>* unseparated) {
  if (points.size() < 2) return Verdict::undetermined;
  const int sign = increasing ? 1 : -1;
  bool all_stated = true, all_opposite = true;
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    const int d = sign * separated(points[k], points[k + 1]);
    all_stated = all_stated && d > 0;
    all_opposite = all_opposite && d < 0;
    if (d <= 0 && unseparated) unseparated->push_back(static_cast<int>(k));
  }
  if (all_stated) return Verdict::agrees;
  if (all_opposite) return Verdict::differs;
  const int extremes = sign * separated(points.front(), points.back());
  return extremes > 0 ? Verdict::agrees : extremes < 0 ? Verdict::differs : Verdict::undetermined;
}

std::string verdict_text(Verdict v) {
  if (v == Verdict::not_applicable) return "not applicable (normal fault)";
  return v == Verdict::agrees ? "agrees" : v == Verdict::differs ? "differs" : "undetermined";
}

namespace {

// One check evaluated: its points (label, ensemble) and verdict.
struct CheckResult {
  Check check;
  std::vector<std::pair<std::string, Stats>> points;
  std::string note;  // pairs of a trend not separated
  Verdict verdict;
};
struct StatementResult {
  Statement statement;
  std::vector<CheckResult> checks;
  std::vector<std::pair<std::string, std::vector<std::pair<std::string, Stats>>>> also;
  Verdict verdict;
};

std::vector<StatementResult> evaluate_all(const Study& s) {
  std::vector<StatementResult> out;
  for (Statement& st : statements()) {
    StatementResult r{std::move(st), {}, {}, Verdict::undetermined};
    if (s.sense == dem::Sense::normal && !applies_to_normal_faults(r.statement.id)) {
      r.verdict = Verdict::not_applicable;
      out.push_back(std::move(r));
      continue;
    }
    std::vector<Verdict> verdicts;
    for (const Check& c : r.statement.checks) {
      CheckResult k{c, points_of(s, c.column, c.cases), {}, Verdict::undetermined};
      k.verdict = evaluate(c.rule, k.points, k.note);
      verdicts.push_back(k.verdict);
      r.checks.push_back(std::move(k));
    }
    for (const std::string& a : r.statement.also)
      r.also.emplace_back(a, points_of(s, a, r.statement.checks.front().cases));
    r.verdict = combine(verdicts);
    out.push_back(std::move(r));
  }
  return out;
}

// Every check's cases, each once, in order.
// A selection as this study reads it: the normal strength series at its own dip.
std::string cases_text(const Study& s, Cases c) {
  std::string t = cases_text(for_sense(s, c));
  if (s.sense == dem::Sense::normal)
    if (const auto at = t.find("dip 45"); at != std::string::npos && c != Cases::standard)
      t.replace(at, 6, "dip " + num(s.strength_dip));
  return t;
}

std::string cases_of(const Statement& st, const Study& s) {
  std::string t;
  for (const Check& c : st.checks)
    if (t.find(cases_text(s, c.cases)) == std::string::npos)
      t += (t.empty() ? "" : "; ") + cases_text(s, c.cases);
  return t;
}

}  // namespace

namespace {

// The statements table of one sense's cases (reverse: the paper's header, as before normal
// faults existed).
constexpr const char* kRules =
    "Numbers are mean ± sd (n) over the packings of a case (n: the packings that measured it). "
    "Rules "
    "(docs/sweep.md): a threshold holds when mean ± 2 standard errors (sd / sqrt(n)) lies on its "
    "side (agrees), "
    "the opposite side (differs), else undetermined; a trend holds when every neighbouring pair "
    "differs in the "
    "stated direction by more than 2 sqrt(sd_a^2/n_a + sd_b^2/n_b), else the extremes decide with "
    "that margin. "
    "Every verdict needs n >= 2 (one packing has no scatter: undetermined). A statement with "
    "several checks "
    "agrees when all agree and differs when one differs. Column names are those of table.csv / "
    "frames.csv. "
    "A statement resting on a fit reports `*_converged` beside it: the fraction of packings whose "
    "fit file "
    "says the fit converged (n: the packings whose fit file says either; n/a: none does); a "
    "history fit known "
    "not to have converged gives no `hist_ps_determined`.";

// `alone`: the study has no reverse cases, so the normal section opens the file.
void statements_section(std::ostringstream& out, const Study& s, bool alone = false) {
  std::size_t most = 0, fewest = 0;
  for (const CaseEnsemble* e : s.all) {
    most = std::max(most, e->runs.size());
    fewest = fewest == 0 ? e->runs.size() : std::min(fewest, e->runs.size());
  }
  const std::string packings = most == fewest
                                   ? std::to_string(most)
                                   : std::to_string(fewest) + " to " + std::to_string(most);
  if (s.sense == dem::Sense::normal) {
    out << (alone ? "# The paper's statements against this study: normal faults\n\n"
                  : "\n## Normal-fault cases\n\n")
        << "The same statements on the cases with `sense = normal` alone (beyond the paper, which "
           "models reverse "
           "faults): strength series at dip "
        << num(s.strength_dip) << " (weakest and strongest cover: "
        << (s.weak ? num(s.weak->runs.front().breaking_strain) : "n/a") << " and "
        << (s.strong ? num(s.strong->runs.front().breaking_strain) : "n/a")
        << "); there is no standard model, so its checks read every normal case (each must agree), "
           "its stored "
           "frames the strongest cover's, and \"standard vs strongest\" the weakest against the "
           "strongest. "
           "Statements about contraction or quoting a number of the paper's reverse models are not "
           "applicable "
           "(docs/sweep.md). Packings per case: "
        << packings << ". " << (alone ? kRules : "Rules as above.") << "\n\n";
  } else {
    out << "# The paper's statements against this study\n\n"
           "Finch, Hardy & Gawthorpe (2003), sections 3 and 4. Standard model: dip 45 deg, "
           "breaking strain 0.05; "
           "strength series at dip 45 (weakest and strongest cover in this study: "
        << (s.weak ? num(s.weak->runs.front().breaking_strain) : "n/a") << " and "
        << (s.strong ? num(s.strong->runs.front().breaking_strain) : "n/a")
        << "); dip series at breaking strain 0.05. "
        << "Packings per case: " << packings << ".\n\n"
        << kRules << "\n\n";
  }
  out << "| id | statement (paper) | case(s) | measure | ensemble: mean ± sd (n) | rule | verdict "
         "|\n"
         "|---|---|---|---|---|---|---|\n";
  int agree = 0, differ = 0, not_applicable = 0;
  for (const StatementResult& r : evaluate_all(s)) {
    std::string numbers, rules;
    for (const CheckResult& k : r.checks) {
      const Check& c = k.check;
      numbers += (numbers.empty() ? "" : "<br>") + std::string("`") + c.column +
                 "`: " + points_text(k.points) + (k.note.empty() ? "" : " (" + k.note + ")") +
                 (r.checks.size() > 1 ? " [" + verdict_text(k.verdict) + "]" : "");
      rules += (rules.empty() ? "" : "<br>") + std::string("`") + c.column + "` " +
               rule_text(c.rule, for_sense(s, c.cases));
    }
    for (const auto& [column, points] : r.also)
      numbers += "<br>also `" + column + "`: " + points_text(points);
    out << "| " << r.statement.id << " | " << r.statement.words << " | " << cases_of(r.statement, s)
        << " | " << r.statement.definition << " | " << numbers << " | " << rules << " | "
        << verdict_text(r.verdict) << " |\n";
    agree += r.verdict == Verdict::agrees;
    differ += r.verdict == Verdict::differs;
    not_applicable += r.verdict == Verdict::not_applicable;
  }
  const int all = static_cast<int>(statements().size());
  out << "\n"
      << agree << " agree, " << differ << " differ, " << all - agree - differ - not_applicable
      << " undetermined";
  if (s.sense == dem::Sense::normal) out << ", " << not_applicable << " not applicable";
  out << " of " << all << " statements.\n";
  if (s.sense == dem::Sense::normal) return;
  out << "\nMeasures and their definitions: docs/sweep.md (\"Measures\", \"Statement measures\"). "
         "A symmetric trishear "
         "zone around a fault at angle f has its hanging-wall boundary at f + apex/2 from the "
         "horizontal, so with "
         "f = 45 deg an antithetic dip below 45 deg needs apex > 180 deg: S29 is judged on the DEM "
         "field.\n";
}

void statements_rows(std::ostringstream& out, const Study& study) {
  const std::string prefix = study.sense == dem::Sense::normal ? "normal faults: " : "";
  for (const StatementResult& r : evaluate_all(study)) {
    auto rows = [&](const std::string& check, const std::string& column, const std::string& rule,
                    const std::string& verdict,
                    const std::vector<std::pair<std::string, Stats>>& points,
                    const std::string& cases) {
      const std::string head = r.statement.id + "," + verdict_text(r.verdict) + "," + check + "," +
                               column + "," + csv_field(prefix + cases) + "," + csv_field(rule) +
                               "," + verdict + ",";
      if (points.empty()) out << head << "n/a,n/a,n/a,0\n";
      for (const auto& [label, st] : points)
        out << head << csv_field(label) << ',' << num(st.mean) << ',' << num(st.sd) << ',' << st.n
            << '\n';
    };
    if (r.verdict == Verdict::not_applicable)
      rows("", "", "", "", {}, cases_of(r.statement, study));
    for (std::size_t k = 0; k < r.checks.size(); ++k) {
      const Check& c = r.checks[k].check;
      rows(std::to_string(k + 1), c.column, rule_text(c.rule, for_sense(study, c.cases)),
           verdict_text(r.checks[k].verdict), r.checks[k].points, cases_text(study, c.cases));
    }
    for (const auto& [column, points] : r.also)
      rows("also", column, "", "", points, cases_text(study, r.statement.checks.front().cases));
  }
}

// ---- beyond the paper: layered covers and growth strata
// ------------------------------------------

// The paper's models: a homogeneous cover without growth strata. Layered and growth cases are
// not points of its strength or dip series (a layered cover of mean breaking strain 0.055 is not
// a cover of strength 0.055), so the paper's statements read the others only.
bool paper_model(const CaseEnsemble& e) {
  return e.runs.empty() || (e.runs.front().layers == 0 && e.runs.front().growth_rate == 0);
}

// The paper's closing expectation (section 5): "mechanically-layered cover stratigraphy would
// promote ... more kink-like geometries". Each layered case against its reference: the
// homogeneous case without growth of the same sense and dip whose breaking strain is the layered
// cover's thickness-weighted mean (within kSameMeanStrength, relative). Kink-like: a steeper
// steepest forelimb dip on a narrower fold zone, each by the trend rule over the pair
// (reference -> layered).
constexpr double kSameMeanStrength = 0.01;
constexpr const char* kLayeringWords =
    "mechanically-layered cover stratigraphy would promote more kink-like geometries (section 5)";
struct LayeringCheck {
  const char* column;
  Rule rule;
};
const std::vector<LayeringCheck> kLayeringChecks = {{"forelimb_max_dip_deg", kIncreasing},
                                                    {"zone_width", kDecreasing}};
const std::vector<const char*> kLayeringAlso = {
    "forelimb_dip_deg",     "forelimb_limb_width", "upper_bed_limb_dip_deg",
    "mid_bed_limb_dip_deg", "hist_ps_determined",  "localisation_index",
    "broken_bonds"};

struct LayeringResult {
  const CaseEnsemble* layered = nullptr;
  const CaseEnsemble* reference = nullptr;  // none in this study: every check undetermined
  std::vector<CheckResult> checks;
  std::vector<std::pair<std::string, std::vector<std::pair<std::string, Stats>>>> also;
  Verdict verdict = Verdict::undetermined;
};

std::vector<LayeringResult> evaluate_layering(const std::vector<CaseEnsemble>& cases) {
  std::vector<LayeringResult> out;
  for (const CaseEnsemble& e : cases) {
    if (e.runs.empty() || e.runs.front().layers == 0) continue;
    const CaseMeasures& l = e.runs.front();
    LayeringResult r;
    r.layered = &e;
    for (const CaseEnsemble& h : cases) {
      if (h.runs.empty() || !paper_model(h)) continue;
      const CaseMeasures& m = h.runs.front();
      if (m.sense == l.sense && near(m.dip_deg, l.dip_deg) &&
          std::abs(m.breaking_strain - l.mean_breaking_strain) <=
              kSameMeanStrength * l.mean_breaking_strain) {
        r.reference = &h;
        break;
      }
    }
    auto points = [&](const std::string& column) {
      std::vector<std::pair<std::string, Stats>> p;
      if (r.reference)
        p = {{"homogeneous " + r.reference->name, case_stats(column, *r.reference)},
             {"layered " + e.name, case_stats(column, e)}};
      return p;
    };
    std::vector<Verdict> verdicts;
    for (const LayeringCheck& c : kLayeringChecks) {
      CheckResult k{
          Check{c.column, Cases::every, c.rule}, points(c.column), {}, Verdict::undetermined};
      k.verdict = evaluate(c.rule, k.points, k.note);
      verdicts.push_back(k.verdict);
      r.checks.push_back(std::move(k));
    }
    for (const char* a : kLayeringAlso) r.also.emplace_back(a, points(a));
    r.verdict = combine(verdicts);
    out.push_back(std::move(r));
  }
  return out;
}

std::string layering_rule_text(const Rule& r) {
  return std::string(r.kind == RuleKind::increasing ? "higher" : "lower") +
         " in the layered case (trend rule over the pair)";
}

std::string beyond_names(const std::vector<CaseEnsemble>& cases) {
  std::string t;
  for (const CaseEnsemble& e : cases) {
    if (paper_model(e)) continue;
    const CaseMeasures& m = e.runs.front();
    std::string what;
    if (m.layers > 0)
      what =
          std::to_string(m.layers) + " layers, mean breaking strain " + num(m.mean_breaking_strain);
    if (m.growth_rate != 0)
      what += std::string(what.empty() ? "" : "; ") + "growth strata at rate " + num(m.growth_rate);
    t += (t.empty() ? "" : ", ") + e.name + " (" + what + ")";
  }
  return t;
}

void beyond_section(std::ostringstream& out, const std::vector<CaseEnsemble>& cases) {
  const std::string names = beyond_names(cases);
  if (names.empty()) return;
  out << "\n## Beyond the paper: layered covers and growth strata\n\n"
         "Not read by the statements above (the paper's models are homogeneous covers without "
         "growth strata): "
      << names << ".\n";
  const std::vector<LayeringResult> layering = evaluate_layering(cases);
  if (layering.empty()) return;
  out << "\nL1, \"" << kLayeringWords
      << "\": each layered case against the homogeneous case of the same fault "
         "sense and dip whose breaking strain is the layered cover's thickness-weighted mean "
         "breaking strain (within 1 %). "
         "Kink-like: a steeper steepest forelimb dip on a narrower fold zone. Rules as above (a "
         "trend over the pair "
         "homogeneous -> layered).\n\n"
         "| id | layered case | reference | ensemble: mean ± sd (n) | rule | verdict "
         "|\n|---|---|---|---|---|---|\n";
  for (const LayeringResult& r : layering) {
    std::string numbers, rules;
    for (const CheckResult& k : r.checks) {
      numbers += (numbers.empty() ? "" : "<br>") + std::string("`") + k.check.column +
                 "`: " + points_text(k.points) + " [" + verdict_text(k.verdict) + "]";
      rules += (rules.empty() ? "" : "<br>") + std::string("`") + k.check.column + "` " +
               layering_rule_text(k.check.rule);
    }
    for (const auto& [column, points] : r.also)
      numbers += "<br>also `" + column + "`: " + points_text(points);
    out << "| L1 | " << r.layered->name << " | "
        << (r.reference ? r.reference->name
                        : "none (no homogeneous case of the same mean strength, sense and dip)")
        << " | " << numbers << " | " << rules << " | " << verdict_text(r.verdict) << " |\n";
  }
}

void beyond_rows(std::ostringstream& out, const std::vector<CaseEnsemble>& cases) {
  for (const LayeringResult& r : evaluate_layering(cases)) {
    const std::string pair = "layered: " + r.layered->name + " vs " +
                             (r.reference ? r.reference->name : std::string("none"));
    auto rows = [&](const std::string& check, const std::string& column, const std::string& rule,
                    const std::string& verdict,
                    const std::vector<std::pair<std::string, Stats>>& points) {
      const std::string head = std::string("L1,") + verdict_text(r.verdict) + "," + check + "," +
                               column + "," + csv_field(pair) + "," + csv_field(rule) + "," +
                               verdict + ",";
      if (points.empty()) out << head << "n/a,n/a,n/a,0\n";
      for (const auto& [label, st] : points)
        out << head << csv_field(label) << ',' << num(st.mean) << ',' << num(st.sd) << ',' << st.n
            << '\n';
    };
    for (std::size_t k = 0; k < r.checks.size(); ++k)
      rows(std::to_string(k + 1), r.checks[k].check.column,
           layering_rule_text(r.checks[k].check.rule), verdict_text(r.checks[k].verdict),
           r.checks[k].points);
    for (const auto& [column, points] : r.also) rows("also", column, "", "", points);
  }
}

std::vector<CaseEnsemble> paper_cases(const std::vector<CaseEnsemble>& cases) {
  std::vector<CaseEnsemble> out;
  std::copy_if(cases.begin(), cases.end(), std::back_inserter(out), paper_model);
  return out;
}

}  // namespace

std::string statements_markdown(const std::vector<CaseEnsemble>& all) {
  std::ostringstream out;
  const std::vector<CaseEnsemble> cases = paper_cases(all);
  const bool normal = has_cases(cases, dem::Sense::normal),
             reverse = !normal || has_cases(cases, dem::Sense::reverse);
  if (reverse) statements_section(out, Study(cases, dem::Sense::reverse));
  if (normal) statements_section(out, Study(cases, dem::Sense::normal), !reverse);
  beyond_section(out, all);
  return out.str();
}

std::string statements_csv(const std::vector<CaseEnsemble>& all) {
  std::ostringstream out;
  out << "id,verdict,check,column,cases,rule,check_verdict,point,mean,sd,n\n";
  const std::vector<CaseEnsemble> cases = paper_cases(all);
  const bool normal = has_cases(cases, dem::Sense::normal);
  if (!normal || has_cases(cases, dem::Sense::reverse))
    statements_rows(out, Study(cases, dem::Sense::reverse));
  if (normal) statements_rows(out, Study(cases, dem::Sense::normal));
  beyond_rows(out, all);
  return out.str();
}

}  // namespace tridem::app::study
