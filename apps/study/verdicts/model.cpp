#include "study/verdicts/model.hpp"

namespace tridem::verdicts {

CheckResult judge_check(std::string column, std::string cases, const Rule& rule,
                        std::string rule_text, std::vector<Point> points) {
  CheckResult c;
  c.column = std::move(column), c.cases = std::move(cases), c.rule = rule;
  c.rule_text = std::move(rule_text), c.points = std::move(points);
  std::vector<Sample> samples;
  for (const Point& p : c.points) {
    samples.push_back({p.stats, p.values, p.x});
    c.intervals.push_back(t_interval(p.stats, 0.95));
  }
  Judgement j = judge(rule, samples);
  c.tests = std::move(j.tests);
  c.trend = j.trend;
  if (c.points.size() > 2)  // with two points the verdict says it all
    for (int i : j.unseparated)
      c.unseparated.emplace_back(c.points[static_cast<std::size_t>(i)].label,
                                 c.points[static_cast<std::size_t>(i) + 1].label);
  return c;
}

void adjust_family(std::vector<StatementResult*> statements) {
  std::vector<double> p;
  for (const StatementResult* s : statements)
    for (const CheckResult& c : s->checks)
      for (const Test& t : c.tests) p.push_back(t.p);
  const std::vector<double> holm = holm_adjusted(p);
  std::size_t k = 0;
  for (StatementResult* s : statements) {
    for (CheckResult& c : s->checks) {
      for (Test& t : c.tests) t.holm = holm[k++];
      c.verdict = verdict_of(c.rule, c.tests);
      if (const Test* d = deciding_test(c.tests)) c.p = d->p, c.p_holm = d->holm;
    }
    if (s->verdict != Verdict::not_applicable) s->verdict = statement_verdict(s->checks);
  }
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
