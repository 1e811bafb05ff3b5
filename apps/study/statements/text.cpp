#include "study/statements/text.hpp"

#include "common/format.hpp"

namespace tridem::app::study::statement_text {

namespace {

using verdicts::StatementsSection;

constexpr const char* kRules =
    "Numbers are mean ± sd (n) over the packings of a case (n: the packings that measured it). "
    "Rules (docs/sweep.md): a threshold holds when mean ± 2 standard errors (sd / sqrt(n)) lies "
    "on its side (agrees), the opposite side (differs), else undetermined; a trend holds when "
    "every neighbouring pair differs in the stated direction by more than 2 sqrt(sd_a^2/n_a + "
    "sd_b^2/n_b), else the extremes decide with that margin. Every verdict needs n >= 2 (one "
    "packing has no scatter: undetermined). A statement with several checks agrees when all "
    "agree and differs when one differs. Column names are those of table.csv / frames.csv. A "
    "statement resting on a fit reports `*_converged` beside it: the fraction of packings whose "
    "fit file says the fit converged (n: the packings whose fit file says either; n/a: none "
    "does); a history fit known not to have converged gives no `hist_ps_determined`.";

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

}  // namespace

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
    const std::string note = unseparated(c);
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
  return {"id",     "statement (paper)", "case(s)", "measure", "ensemble: mean ± sd (n)", "rule",
          "verdict"};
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
         "as above (a trend over the pair homogeneous -> layered).";
}

std::vector<std::string> layering_columns() {
  return {"id", "layered case", "reference", "ensemble: mean ± sd (n)", "rule", "verdict"};
}

std::string layering_reference(const verdicts::LayeringResult& l) {
  return l.reference.empty() ? "none (no homogeneous case of the same mean strength, sense and dip)"
                             : l.reference;
}

}  // namespace tridem::app::study::statement_text
