#include "study/verdicts/model.hpp"

namespace tridem::verdicts {

CheckResult judge_check(std::string column, std::string cases, const Rule& rule,
                        std::string rule_text, std::vector<Point> points) {
  CheckResult c{std::move(column),    std::move(cases),  rule,
                std::move(rule_text), std::move(points), {},
                Verdict::undetermined};
  std::vector<Stats> stats;
  for (const Point& p : c.points) stats.push_back(p.stats);
  const Judgement j = judge(rule, stats);
  c.verdict = j.verdict;
  if (c.points.size() > 2)  // with two points the verdict says it all
    for (int i : j.unseparated)
      c.unseparated.emplace_back(c.points[static_cast<std::size_t>(i)].label,
                                 c.points[static_cast<std::size_t>(i) + 1].label);
  return c;
}

Verdict statement_verdict(const std::vector<CheckResult>& checks) {
  std::vector<Verdict> vs;
  for (const CheckResult& c : checks) vs.push_back(c.verdict);
  return combine(vs);
}

Tally tally(const std::vector<StatementResult>& statements) {
  Tally t;
  for (const StatementResult& s : statements) {
    t.agree += s.verdict == Verdict::agrees;
    t.differ += s.verdict == Verdict::differs;
    t.undetermined += s.verdict == Verdict::undetermined;
    t.not_applicable += s.verdict == Verdict::not_applicable;
  }
  t.all = static_cast<int>(statements.size());
  return t;
}

std::string verdict_text(Verdict v) {
  if (v == Verdict::not_applicable) return "not applicable (normal fault)";
  return v == Verdict::agrees ? "agrees" : v == Verdict::differs ? "differs" : "undetermined";
}

}  // namespace tridem::verdicts
