#include "study/statements/evaluate.hpp"

#include <algorithm>

#include "common/format.hpp"
#include "study/statements/declarations.hpp"
#include "study/statements/selection.hpp"

namespace tridem::app::study {

namespace {

using verdicts::CheckResult;
using verdicts::RuleKind;
using verdicts::StatementResult;
using verdicts::Verdict;

std::string threshold(double t) {
  return fmt::general(t, 3);
}

// L1's rules read along the pair reference -> layered.
std::string layering_rule_text(const verdicts::Rule& r) {
  return std::string(r.kind == RuleKind::increasing ? "higher" : "lower") +
         " in the layered case (Welch over the pair)";
}

StatementResult judge_statement(const StatementDecl& d, const Study& s) {
  StatementResult r;
  r.id = d.id, r.words = d.words, r.definition = d.definition, r.figure = d.figure;
  for (const CheckDecl& c : d.checks) {
    const std::string t = cases_text(s, c.cases);
    if (std::find(r.cases.begin(), r.cases.end(), t) == r.cases.end()) r.cases.push_back(t);
  }
  if (s.sense == dem::Sense::normal && !d.normal_faults) {
    r.verdict = Verdict::not_applicable;
    return r;
  }
  for (const CheckDecl& c : d.checks) {
    const std::string column(c.column);
    r.checks.push_back(verdicts::judge_check(column, cases_text(s, c.cases), c.rule,
                                             rule_text(c.rule, for_sense(s, c.cases)),
                                             points_of(s, column, c.cases)));
  }
  const Cases first = d.checks.front().cases;
  for (std::string_view a : d.also)
    r.also.push_back({std::string(a), cases_text(s, first), points_of(s, std::string(a), first)});
  return r;
}

verdicts::StatementsSection judge_section(const Study& s, bool opens_file) {
  verdicts::StatementsSection section;
  section.normal_faults = s.sense == dem::Sense::normal;
  section.opens_file = opens_file;
  section.strength_dip = s.strength_dip;
  if (s.weak) section.weakest = s.weak->runs.front().breaking_strain;
  if (s.strong) section.strongest = s.strong->runs.front().breaking_strain;
  for (const CaseEnsemble* e : s.all) {
    section.most_packings = std::max(section.most_packings, e->runs.size());
    section.fewest_packings = section.fewest_packings == 0
                                  ? e->runs.size()
                                  : std::min(section.fewest_packings, e->runs.size());
  }
  for (const StatementDecl& d : statement_table())
    section.statements.push_back(judge_statement(d, s));
  // One family per section: its checks' tests (docs/sweep.md "Rules").
  std::vector<StatementResult*> family;
  for (StatementResult& r : section.statements) family.push_back(&r);
  verdicts::adjust_family(family);
  return section;
}

// L1 on one layered case. Without a reference every check has no point (undetermined).
verdicts::LayeringResult judge_layering(const CaseEnsemble& e,
                                        const std::vector<CaseEnsemble>& cases) {
  const LayeringDecl& d = layering_statement();
  const CaseEnsemble* reference = layering_reference(e, cases);
  verdicts::LayeringResult l;
  l.layered = e.name;
  l.reference = reference ? reference->name : std::string();
  const std::string pair = "layered: " + e.name + " vs " + (reference ? l.reference : "none");
  auto points = [&](const std::string& column) {
    std::vector<verdicts::Point> p;
    if (reference)
      p = {case_point("homogeneous " + reference->name, column, *reference),
           case_point("layered " + e.name, column, e)};
    return p;
  };
  StatementResult& r = l.result;
  r.id = d.id, r.words = d.words, r.cases = {pair};
  for (const CheckDecl& c : d.checks) {
    const std::string column(c.column);
    r.checks.push_back(
        verdicts::judge_check(column, pair, c.rule, layering_rule_text(c.rule), points(column)));
  }
  for (std::string_view a : d.also)
    r.also.push_back({std::string(a), pair, points(std::string(a))});
  return l;
}

}  // namespace

std::string rule_text(const verdicts::Rule& r, Cases c) {
  const std::string along = c == Cases::dips        ? " with dip"
                            : c == Cases::strengths ? " with eps_b"
                            : reads_frames(c)       ? " with slip"
                                                    : "";
  switch (r.kind) {
    case RuleKind::above:
      return "> " + threshold(r.lo) + " (t test)";
    case RuleKind::below:
      return "< " + threshold(r.hi) + " (t test)";
    case RuleKind::within:
      return "within " + threshold(r.lo) + " to " + threshold(r.hi) + " (t tests at both ends)";
    case RuleKind::increasing:
      return "increasing" + along + " (Welch, first vs last)";
    case RuleKind::decreasing:
      return "decreasing" + along + " (Welch, first vs last)";
    case RuleKind::highest_last:
      return "highest at the strongest (Welch, each vs the last)";
    case RuleKind::at_least:
      return ">= " + threshold(r.lo) + " is a bound: consistent unless shown below (t test)";
    case RuleKind::slope_increasing:
    case RuleKind::slope_decreasing:
      return std::string(r.kind == RuleKind::slope_increasing ? "increasing" : "decreasing") +
             (r.log_x && c == Cases::strengths ? " with log10 eps_b" : along) +
             " (OLS slope over every packing, t test; Jonckheere-Terpstra beside)";
  }
  return "";
}

verdicts::StatementsModel evaluate_statements(const std::vector<CaseEnsemble>& all) {
  verdicts::StatementsModel model;
  const std::vector<CaseEnsemble> cases = paper_cases(all);
  const bool normal = has_cases(cases, dem::Sense::normal),
             reverse = !normal || has_cases(cases, dem::Sense::reverse);
  if (reverse) model.sections.push_back(judge_section(Study(cases, dem::Sense::reverse), false));
  if (normal) model.sections.push_back(judge_section(Study(cases, dem::Sense::normal), !reverse));
  for (const CaseEnsemble& e : all) {
    if (paper_model(e)) continue;
    const CaseMeasures& m = e.runs.front();
    model.beyond.push_back({e.name, m.layers, m.mean_breaking_strain, m.growth_rate});
  }
  model.layering_words = layering_statement().words;
  for (const CaseEnsemble& e : all)
    if (!e.runs.empty() && e.runs.front().layers > 0)
      model.layering.push_back(judge_layering(e, all));
  std::vector<StatementResult*> family;  // L1 on every layered case: a family of its own
  for (verdicts::LayeringResult& l : model.layering) family.push_back(&l.result);
  verdicts::adjust_family(family);
  return model;
}

}  // namespace tridem::app::study
