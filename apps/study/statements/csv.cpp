// statements.csv: the result model one row per point of each check and of each column reported
// beside (docs/sweep.md "Outputs").
#include <cmath>
#include <sstream>

#include "common/format.hpp"
#include "study/statements.hpp"
#include "study/statements/text.hpp"

namespace tridem::app::study {

namespace {

// The rows of one check (or column reported beside): one per point, or one of n/a without.
void rows(std::ostringstream& out, const verdicts::StatementResult& r, const std::string& prefix,
          const std::string& check, const std::string& column, const std::string& cases,
          const std::string& rule, const std::string& verdict,
          const std::vector<verdicts::Point>& points, double p = NAN, double p_holm = NAN) {
  const std::string head = r.id + "," + verdicts::verdict_text(r.verdict) + "," + check + "," +
                           column + "," + csv_field(prefix + cases) + "," + csv_field(rule) + "," +
                           verdict + ",";
  // The check's p and Holm p on each of its rows; empty for the columns reported beside.
  const std::string tail =
      verdict.empty() ? ",," : "," + fmt::general(p, 6) + "," + fmt::general(p_holm, 6);
  if (points.empty()) out << head << "n/a,n/a,n/a,0" << tail << '\n';
  for (const verdicts::Point& q : points)
    out << head << csv_field(q.label) << ',' << fmt::general(q.stats.mean, 6) << ','
        << fmt::general(q.stats.sd, 6) << ',' << q.stats.n << tail << '\n';
}

void statement_rows(std::ostringstream& out, const verdicts::StatementResult& r,
                    const std::string& prefix) {
  if (r.verdict == verdicts::Verdict::not_applicable)
    rows(out, r, prefix, "", "", statement_text::cases(r), "", "", {});
  for (std::size_t k = 0; k < r.checks.size(); ++k) {
    const verdicts::CheckResult& c = r.checks[k];
    rows(out, r, prefix, std::to_string(k + 1), c.column, c.cases, c.rule_text,
         verdicts::verdict_text(c.verdict), c.points, c.p, c.p_holm);
  }
  for (const verdicts::AlsoResult& a : r.also)
    rows(out, r, prefix, "also", a.column, a.cases, "", "", a.points);
}

}  // namespace

std::string statements_csv(const verdicts::StatementsModel& model) {
  std::ostringstream out;
  out << "id,verdict,check,column,cases,rule,check_verdict,point,mean,sd,n,p,p_holm\n";
  for (const verdicts::StatementsSection& s : model.sections)
    for (const verdicts::StatementResult& r : s.statements)
      statement_rows(out, r, s.normal_faults ? "normal faults: " : "");
  for (const verdicts::LayeringResult& l : model.layering) statement_rows(out, l.result, "");
  return out.str();
}

std::string statements_csv(const std::vector<CaseEnsemble>& cases) {
  return statements_csv(evaluate_statements(cases));
}

}  // namespace tridem::app::study
