#include "study/statements/text.hpp"

#include <cmath>

#include "common/format.hpp"

namespace tridem::app::study::statement_text {

namespace {

using verdicts::StatementsSection;

constexpr const char* kRules =
    "Numbers are mean ± sd (n) over the packings of a case (n: the packings that measured it). "
    "Rules (docs/sweep.md): every check makes t tests. A threshold: the one-sample t test (n - 1 "
    "df, two-sided) of the mean against it, per case (within a band: against both ends); a trend: "
    "Welch's test of the first against the last point (neighbouring pairs that Welch's test does "
    "not separate at p < 0.05 are listed); highest at the last: Welch's test of each other point "
    "against the last; a bound (>= b): consistent unless a case's mean is shown below b; a slope: "
    "the t test (n - 2 df) of the OLS slope over every packing's value, the Jonckheere-Terpstra "
    "test (normal approximation, tie-corrected variance, one-sided) beside it. Holm's step-down "
    "correction runs over every test of this table; a test decides at a Holm-adjusted p < 0.05. "
    "A check agrees when all its tests decide on the statement's side, differs when one decides "
    "on the other, else undetermined; one packing (n < 2) has no scatter: undetermined. The p "
    "and Holm p columns give each check's deciding test (the one against the statement, else the "
    "weakest). A statement with several checks agrees when all agree and differs when one "
    "differs. Column names are those of table.csv / frames.csv. A statement resting on a fit "
    "reports `*_converged` beside it: the fraction of packings whose fit file says the fit "
    "converged (n: the packings whose fit file says either; n/a: none does); a history fit known "
    "not to have converged gives no `hist_ps_determined`.";

std::string strain(double v) {
  return fmt::general(v, 6);
}

std::string packings(const StatementsSection& s) {
  return s.most_packings == s.fewest_packings
             ? std::to_string(s.most_packings)
             : std::to_string(s.fewest_packings) + " to " + std::to_string(s.most_packings);
}

std::string unseparated(const verdicts::CheckResult& c) {
  std::string pairs;
  for (const auto& [a, b] : c.unseparated) pairs += (pairs.empty() ? "" : ", ") + a + " / " + b;
  return pairs.empty() ? pairs : "pairs not separated: " + pairs;
}

std::string p_value(double p) {
  if (std::isnan(p)) return "n/a";
  return p < 1e-4 ? "< 0.0001" : fmt::general(p, 2);
}

// A bound: each case's 95 % t interval and whether the data put the value below the bound; a
// slope: its 95 % interval, p and the Jonckheere-Terpstra p.
std::string check_note(const verdicts::CheckResult& c) {
  using verdicts::RuleKind;
  if (c.rule.kind == RuleKind::at_least) {
    std::string intervals, below;
    for (std::size_t k = 0; k < c.points.size() && k < c.intervals.size(); ++k) {
      const verdicts::Interval& i = c.intervals[k];
      intervals += (intervals.empty() ? "" : "; ") + c.points[k].label + " " +
                   (std::isnan(i.lo) ? std::string("n/a")
                                     : fmt::general(i.lo, 3) + " to " + fmt::general(i.hi, 3)) +
                   " (" + std::to_string(c.points[k].stats.n) + ")";
      if (i.hi < c.rule.lo) below += (below.empty() ? "" : ", ") + c.points[k].label;
    }
    if (intervals.empty()) return "";
    return "95 % t intervals: " + intervals + "; upper end below " + fmt::general(c.rule.lo, 3) +
           " (the data constrain it below the bound): " + (below.empty() ? "none" : below);
  }
  if (c.rule.kind == RuleKind::slope_increasing || c.rule.kind == RuleKind::slope_decreasing) {
    const verdicts::SlopeTest& s = c.trend.slope;
    if (std::isnan(s.slope)) return "";
    return "slope " + fmt::general(s.slope, 3) + " (95 % " + fmt::general(s.lo, 3) + " to " +
           fmt::general(s.hi, 3) + ", n " + std::to_string(s.n) + "), p " + p_value(s.p) +
           "; Jonckheere-Terpstra p " + p_value(c.trend.jt_p) + " (one-sided)";
  }
  return "";
}

}  // namespace

std::vector<std::string> p_lines(const verdicts::StatementResult& r) {
  std::vector<std::string> lines;
  for (const verdicts::CheckResult& c : r.checks) lines.push_back(p_value(c.p));
  return lines;
}

std::vector<std::string> holm_lines(const verdicts::StatementResult& r) {
  std::vector<std::string> lines;
  for (const verdicts::CheckResult& c : r.checks) lines.push_back(p_value(c.p_holm));
  return lines;
}

std::string stats(const verdicts::Stats& s) {
  if (s.n == 0) return "n/a";
  if (s.n == 1) return fmt::general(s.mean, 3) + " (1)";
  return fmt::general(s.mean, 3) + " ± " + fmt::general(s.sd, 3) + " (" + std::to_string(s.n) + ")";
}

std::string points(const std::vector<verdicts::Point>& points) {
  if (points.empty()) return "case(s) not in this study";
  std::string t;
  for (const verdicts::Point& p : points)
    t += (t.empty() ? "" : "; ") + p.label + ": " + stats(p.stats);
  return t;
}

std::vector<std::string> number_lines(const verdicts::StatementResult& r) {
  std::vector<std::string> lines;
  for (const verdicts::CheckResult& c : r.checks) {
    std::string note = unseparated(c);
    const std::string more = check_note(c);
    if (!more.empty()) note += (note.empty() ? "" : "; ") + more;
    lines.push_back("`" + c.column + "`: " + points(c.points) +
                    (note.empty() ? "" : " (" + note + ")") +
                    (r.checks.size() > 1 ? " [" + verdicts::verdict_text(c.verdict) + "]" : ""));
  }
  for (const verdicts::AlsoResult& a : r.also)
    lines.push_back("also `" + a.column + "`: " + points(a.points));
  return lines;
}

std::vector<std::string> rule_lines(const verdicts::StatementResult& r) {
  std::vector<std::string> lines;
  for (const verdicts::CheckResult& c : r.checks)
    lines.push_back("`" + c.column + "` " + c.rule_text);
  return lines;
}

std::string cases(const verdicts::StatementResult& r) {
  std::string t;
  for (const std::string& c : r.cases) t += (t.empty() ? "" : "; ") + c;
  return t;
}

Heading section_heading(const StatementsSection& s) {
  if (!s.normal_faults) return {1, "The paper's statements against this study"};
  if (s.opens_file) return {1, "The paper's statements against this study: normal faults"};
  return {2, "Normal-fault cases"};
}

std::vector<std::string> section_intro(const StatementsSection& s) {
  const std::string ends = strain(s.weakest) + " and " + strain(s.strongest);
  if (s.normal_faults)
    return {
        "The same statements on the cases with `sense = normal` alone (beyond the paper, "
        "which models reverse faults): strength series at dip " +
        fmt::general(s.strength_dip, 6) + " (weakest and strongest cover: " + ends +
        "); there is no standard model, so its checks read every normal case (each must "
        "agree), its stored frames the strongest cover's, and \"standard vs strongest\" the "
        "weakest against the strongest. Statements about contraction or quoting a number of "
        "the paper's reverse models are not applicable (docs/sweep.md). Packings per case: " +
        packings(s) + ". " + (s.opens_file ? kRules : "Rules as above.")};
  return {
      "Finch, Hardy & Gawthorpe (2003), sections 3 and 4. Standard model: dip 45 deg, "
      "breaking strain 0.05; strength series at dip 45 (weakest and strongest cover in this "
      "study: " +
          ends + "); dip series at breaking strain 0.05. Packings per case: " + packings(s) + ".",
      kRules};
}

std::vector<std::string> statement_columns() {
  return {"id",   "statement (paper)", "case(s)", "measure", "ensemble: mean ± sd (n)",
          "rule", "verdict",           "p",       "Holm p"};
}

std::string tally_line(const StatementsSection& s) {
  const verdicts::Tally t = verdicts::tally(s.statements);
  return std::to_string(t.agree) + " agree, " + std::to_string(t.differ) + " differ, " +
         std::to_string(t.undetermined) + " undetermined" +
         (s.normal_faults ? ", " + std::to_string(t.not_applicable) + " not applicable" : "") +
         " of " + std::to_string(t.all) + " statements.";
}

std::vector<std::string> section_closing(const StatementsSection& s) {
  if (s.normal_faults) return {};
  return {
      "Measures and their definitions: docs/sweep.md (\"Measures\", \"Statement measures\"). "
      "A symmetric trishear zone around a fault at angle f has its hanging-wall boundary at f "
      "+ apex/2 from the horizontal, so with f = 45 deg an antithetic dip below 45 deg needs "
      "apex > 180 deg: S29 is judged on the DEM field."};
}

Heading beyond_heading() {
  return {2, "Beyond the paper: layered covers and growth strata"};
}

std::string beyond_intro(const verdicts::StatementsModel& m) {
  std::string names;
  for (const verdicts::BeyondCase& b : m.beyond) {
    std::string what;
    if (b.layers > 0)
      what = std::to_string(b.layers) + " layers, mean breaking strain " +
             strain(b.mean_breaking_strain);
    if (b.growth_rate != 0)
      what += std::string(what.empty() ? "" : "; ") + "growth strata at rate " +
              fmt::general(b.growth_rate, 6);
    names += (names.empty() ? "" : ", ") + b.name + " (" + what + ")";
  }
  return "Not read by the statements above (the paper's models are homogeneous covers without "
         "growth strata): " +
         names + ".";
}

std::string layering_intro(const verdicts::StatementsModel& m) {
  return "L1, \"" + m.layering_words +
         "\": each layered case against the homogeneous case of the same fault sense and dip "
         "whose breaking strain is the layered cover's thickness-weighted mean breaking strain "
         "(within 1 %). Kink-like: a steeper steepest forelimb dip on a narrower fold zone. Rules "
         "as above (Welch's test over the pair homogeneous -> layered; Holm over L1's tests).";
}

std::vector<std::string> layering_columns() {
  return {"id",   "layered case", "reference", "ensemble: mean ± sd (n)",
          "rule", "verdict",      "p",         "Holm p"};
}

std::string layering_reference(const verdicts::LayeringResult& l) {
  return l.reference.empty() ? "none (no homogeneous case of the same mean strength, sense and dip)"
                             : l.reference;
}

}  // namespace tridem::app::study::statement_text
