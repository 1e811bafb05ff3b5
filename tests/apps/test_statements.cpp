// The statements as data (apps/study/statements): every column a declaration names is a column of
// table.csv (frames.csv for a selection of stored frames), the declarations are complete, and one
// result model renders as statements.md, statements.csv and the report's HTML (cells of several
// lines as real <br> elements, never escaped markup).
#include <catch2/catch.hpp>

#include <cmath>

#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "report/statements_html.hpp"
#include "study/statements.hpp"
#include "study/statements/declarations.hpp"
#include "study/statements/selection.hpp"
#include "study/tables.hpp"

using namespace tridem::app::study;
namespace verdicts = tridem::verdicts;

namespace {

std::set<std::string> header_of(const std::string& csv) {
  std::set<std::string> names;
  std::istringstream line(csv.substr(0, csv.find('\n')));
  for (std::string name; std::getline(line, name, ',');) names.insert(name);
  return names;
}

// A case of `runs` packings with a surface dip and zone width (every other measure n/a).
CaseEnsemble ensemble(double eps, double dip, double width, int runs = 3) {
  CaseEnsemble e{"breaking_strain=" + tridem::app::fmt::general(eps, 6) +
                     ",dip=" + tridem::app::fmt::general(dip, 6),
                 runs,
                 {}};
  for (int k = 0; k < runs; ++k) {
    CaseMeasures m;
    m.name = e.name;
    m.packing = k + 1;
    m.breaking_strain = eps;
    m.dip_deg = dip;
    m.forelimb_dip_deg = 24.5 + 0.5 * k;
    m.zone_width = width + k;
    e.runs.push_back(m);
  }
  return e;
}

// The paper's seven models: dips 30-80 at 0.05, strengths 0.01-0.1 at 45 (zone 40 ... 10).
std::vector<CaseEnsemble> paper_models() {
  std::vector<CaseEnsemble> cases;
  for (double dip : {30.0, 45.0, 60.0, 80.0}) cases.push_back(ensemble(0.05, dip, 20));
  cases.push_back(ensemble(0.01, 45, 40));
  cases.push_back(ensemble(0.025, 45, 30));
  cases.push_back(ensemble(0.1, 45, 10));
  return cases;
}

}  // namespace

TEST_CASE("statements: every column a declaration names is a table.csv or frames.csv column",
          "[statements]") {
  // The tables' own headers, as the sweep writes them (a study of one plain case).
  const std::vector<CaseEnsemble> one = {ensemble(0.05, 45, 20, 1)};
  const std::set<std::string> table = header_of(table_csv(one)),
                              frames = header_of(frames_csv(one));
  REQUIRE(table.size() > 100);
  REQUIRE(frames.size() > 10);
  // The check itself holds a name that is not a column to fail: not vacuous.
  auto known = [&](std::string_view column, Cases c) {
    return (reads_frames(c) ? frames : table).count(std::string(column)) == 1;
  };
  CHECK_FALSE(known("no_such_column", Cases::standard));
  CHECK_FALSE(known("zone_width", Cases::frames_standard));  // a table column, not a frames one
  CHECK(known("surface_zone_width", Cases::frames_standard));

  const std::vector<StatementDecl>& decls = statement_table();
  REQUIRE(decls.size() == 40);  // S1-S35 and T1-T5
  int names = 0, contractional = 0;
  for (std::size_t k = 0; k < decls.size(); ++k) {
    const StatementDecl& d = decls[k];
    INFO(d.id);
    CHECK(d.id == (k < 35 ? "S" + std::to_string(k + 1) : "T" + std::to_string(k - 34)));
    CHECK(!d.words.empty());
    CHECK(!d.definition.empty());
    REQUIRE(!d.checks.empty());
    for (const CheckDecl& c : d.checks) {
      INFO(c.column);
      CHECK(known(c.column, c.cases));
      // A threshold rule carries its thresholds, a trend none.
      const int wanted = verdicts::rule_row(c.rule.kind).thresholds;
      CHECK(std::isfinite(c.rule.lo) + std::isfinite(c.rule.hi) == wanted);
      ++names;
    }
    for (std::string_view a : d.also) {
      INFO(a);
      CHECK(known(a, d.checks.front().cases));  // read on the first check's selection
      ++names;
    }
    contractional += !d.normal_faults;
  }
  CHECK(names == 124);        // every check and reported column of S1-S35 and T1-T5 was looked up
  CHECK(contractional == 9);  // S4, S6, S7, S8, S11, S13, S14, S25, S29 (docs/sweep.md)
  const LayeringDecl& l1 = layering_statement();
  CHECK(l1.id == "L1");
  REQUIRE(l1.checks.size() == 2);
  for (const CheckDecl& c : l1.checks) CHECK(known(c.column, c.cases));
  for (std::string_view a : l1.also) CHECK(known(a, Cases::every));
  // At run time a column outside the tables is a logic error, not a silent n/a.
  const Study study(one, tridem::dem::Sense::reverse);
  CHECK_THROWS_AS(points_of(study, "no_such_column", Cases::standard), std::logic_error);
  CHECK_THROWS_AS(case_stats("no_such_column", one.front()), std::logic_error);
}

TEST_CASE("statements: the result model holds the numbers, the verdicts and the notes as fields",
          "[statements]") {
  const verdicts::StatementsModel model = evaluate_statements(paper_models());
  REQUIRE(model.sections.size() == 1);
  const verdicts::StatementsSection& s = model.sections.front();
  CHECK_FALSE(s.normal_faults);
  CHECK(s.weakest == 0.01);
  CHECK(s.strongest == 0.1);
  CHECK(s.fewest_packings == 3);
  CHECK(s.most_packings == 3);
  REQUIRE(s.statements.size() == 40);  // S1-S35 and the trend tests T1-T5
  CHECK(model.beyond.empty());
  const verdicts::StatementResult& s4 = s.statements[3];
  CHECK(s4.id == "S4");
  CHECK(s4.figure == "4d");
  CHECK(s4.cases == std::vector<std::string>{"standard"});
  REQUIRE(s4.checks.size() == 1);
  CHECK(s4.checks[0].rule_text == "within 20 to 30 (t tests at both ends)");
  REQUIRE(s4.checks[0].points.size() == 1);
  CHECK(s4.checks[0].points[0].label == "standard");
  CHECK(s4.checks[0].points[0].stats.mean == Approx(25));
  CHECK(s4.checks[0].points[0].stats.n == 3);
  CHECK(s4.verdict == verdicts::Verdict::agrees);
  // 25 +- 0.5 (3) against 20 and 30: T = +-17.3 with 2 df, p = 0.0033 (df-2 closed form
  // p = 1 - |t| / sqrt(2 + t^2)); Holm over the family's finite tests multiplies it by at most
  // their count.
  const double t4 = 5 / (0.5 / std::sqrt(3.0));
  CHECK(s4.checks[0].p == Approx(1 - t4 / std::sqrt(2 + t4 * t4)).epsilon(1e-9));
  CHECK(s4.checks[0].p_holm >= s4.checks[0].p);
  CHECK(s4.checks[0].p_holm < 0.05);
  CHECK(s4.also.size() == 4);
  // S15, the zone over the strength series 0.01, 0.025, 0.05, 0.1: 41, 31, 21, 11 (sd 1, n 3):
  // every pair separated, so no pair is noted.
  const verdicts::StatementResult& s15 = s.statements[14];
  REQUIRE(s15.checks.size() == 1);
  CHECK(s15.checks[0].cases == "strength series (dip 45)");
  CHECK(s15.checks[0].points.size() == 4);
  CHECK(s15.checks[0].unseparated.empty());
  CHECK(s15.verdict == verdicts::Verdict::agrees);
  // S11's dip series has no limb thickness: every pair unseparated, by label.
  const verdicts::StatementResult& s11 = s.statements[10];
  REQUIRE(s11.checks.size() == 2);
  REQUIRE(s11.checks[1].unseparated.size() == 3);
  CHECK(s11.checks[1].unseparated[0] == std::pair<std::string, std::string>{"dip 30", "dip 45"});
  CHECK(s11.cases == std::vector<std::string>{"dip 30", "dip series (eps_b 0.05)"});
}

TEST_CASE("statements: one model renders as statements.md and statements.csv", "[statements]") {
  const std::vector<CaseEnsemble> cases = paper_models();
  const verdicts::StatementsModel model = evaluate_statements(cases);
  CHECK(statements_markdown(model) == statements_markdown(cases));
  CHECK(statements_csv(model) == statements_csv(cases));
  const std::string md = statements_markdown(model);
  CHECK(
      md.find(
          "\n| S4 | the final surface dip reaches approximately 25 deg (Fig. 4d) | standard | ") !=
      std::string::npos);
  CHECK(md.find("`forelimb_dip_deg`: standard: 25 ± 0.5 (3)<br>also `surface_chord_dip_deg`: "
                "standard: n/a<br>") != std::string::npos);
  const verdicts::Tally t = verdicts::tally(model.sections.front().statements);
  CHECK(md.find("\n" + std::to_string(t.agree) + " agree, " + std::to_string(t.differ) +
                " differ, " + std::to_string(t.undetermined) +
                " undetermined of 40 statements.\n") != std::string::npos);
}

namespace {

// The paper's models with two normal-fault cases at dip 60 and a layered cover of mean strength
// 0.05 at dip 45 (its reference: the standard model; narrower: L1's zone check agrees).
std::vector<CaseEnsemble> mixed_study() {
  std::vector<CaseEnsemble> cases = paper_models();
  CaseEnsemble normal = ensemble(0.01, 60, 30), normal2 = ensemble(0.1, 60, 10);
  for (CaseEnsemble* e : {&normal, &normal2})
    for (CaseMeasures& m : e->runs) m.sense = tridem::dem::Sense::normal;
  normal.name = "normal-weak", normal2.name = "normal-strong";
  CaseEnsemble layered = ensemble(0.05, 45, 15);
  layered.name = "layered";
  for (CaseMeasures& m : layered.runs) m.layers = 3, m.mean_breaking_strain = 0.05;
  cases.push_back(normal);
  cases.push_back(normal2);
  cases.push_back(layered);
  return cases;
}

}  // namespace

TEST_CASE("statements: normal faults and layered covers in the model", "[statements]") {
  const verdicts::StatementsModel model = evaluate_statements(mixed_study());
  REQUIRE(model.sections.size() == 2);
  const verdicts::StatementsSection& n = model.sections[1];
  CHECK(n.normal_faults);
  CHECK_FALSE(n.opens_file);
  CHECK(n.strength_dip == 60);
  CHECK(n.statements[3].verdict == verdicts::Verdict::not_applicable);
  CHECK(n.statements[3].checks.empty());
  CHECK(n.statements[3].cases == std::vector<std::string>{"every case"});
  CHECK(n.statements[14].checks[0].cases == "strength series (dip 60)");
  REQUIRE(model.beyond.size() == 1);
  CHECK(model.beyond[0].layers == 3);
  REQUIRE(model.layering.size() == 1);
  CHECK(model.layering[0].reference == "breaking_strain=0.05,dip=45");             // the standard
  CHECK(model.layering[0].result.checks[1].verdict == verdicts::Verdict::agrees);  // narrower
  CHECK(model.layering[0].result.cases ==
        std::vector<std::string>{"layered: layered vs breaking_strain=0.05,dip=45"});
  const std::string csv = statements_csv(model);
  CHECK(csv.find("\nL1,") != std::string::npos);
  CHECK(csv.find(",normal faults: strength series (dip 60),") != std::string::npos);
}

TEST_CASE("report: the statements' HTML holds real line breaks, no markup as text",
          "[statements][report]") {
  const verdicts::StatementsModel model = evaluate_statements(paper_models());
  const std::string md = statements_markdown(model);
  const std::string html = tridem::app::report::statements_html(model, 2);
  CHECK(html.rfind("<h3>The paper's statements against this study</h3>\n", 0) == 0);
  // S4's numbers cell: its check, then each reported column on a line of its own.
  const auto s4 = html.find("<tr id=\"S4\" data-figure=\"4d\">");
  REQUIRE(s4 != std::string::npos);
  const std::string row = html.substr(s4, html.find("</tr>", s4) - s4);
  CHECK(row.find("<td><code>forelimb_dip_deg</code>: standard: 25 ± 0.5 (3)<br>also "
                 "<code>surface_chord_dip_deg</code>: standard: n/a<br>") != std::string::npos);
  CHECK(row.find("<td class=\"agrees\">agrees</td>") != std::string::npos);
  // Every line break of the markdown cells is a <br> element; none is text.
  CHECK(html.find("&lt;br") == std::string::npos);
  CHECK(html.find('`') == std::string::npos);
  std::size_t breaks = 0, md_breaks = 0;
  for (auto at = html.find("<br>"); at != std::string::npos; at = html.find("<br>", at + 1))
    ++breaks;
  for (auto at = md.find("<br>"); at != std::string::npos; at = md.find("<br>", at + 1))
    ++md_breaks;
  CHECK(md_breaks > 50);
  CHECK(breaks == md_breaks);
  // Text that reads as markup is escaped: the rule "< 1 (t test)", "&".
  CHECK(html.find("<code>anticline_thickness_ratio</code> &lt; 1 (t test)") != std::string::npos);
  CHECK(html.find("Finch, Hardy &amp; Gawthorpe (2003)") != std::string::npos);
  CHECK(html.find("<th>Holm p</th>") != std::string::npos);
  for (int k = 1; k <= 35; ++k)
    CHECK(html.find("<tr id=\"S" + std::to_string(k) + "\"") != std::string::npos);
  const verdicts::Tally t = verdicts::tally(model.sections.front().statements);
  CHECK(html.find("<p>" + std::to_string(t.agree) + " agree, " + std::to_string(t.differ) +
                  " differ, ") != std::string::npos);
}

TEST_CASE("report: normal-fault and layered rows in the statements' HTML", "[statements][report]") {
  const std::string html =
      tridem::app::report::statements_html(evaluate_statements(mixed_study()), 2);
  CHECK(html.find("<h4>Normal-fault cases</h4>") != std::string::npos);
  CHECK(html.find("<tr id=\"normal-S4\" data-figure=\"4d\">") != std::string::npos);
  CHECK(html.find("<td class=\"na\">not applicable (normal fault)</td>") != std::string::npos);
  CHECK(html.find("<h4>Beyond the paper: layered covers and growth strata</h4>") !=
        std::string::npos);
  CHECK(html.find("<tr id=\"L1-layered\">") != std::string::npos);
  CHECK(html.find("homogeneous -&gt; layered") != std::string::npos);
  CHECK(html.find("&lt;br") == std::string::npos);
}
