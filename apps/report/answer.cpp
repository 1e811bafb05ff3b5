#include "report/answer.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "common/format.hpp"
#include "report/html.hpp"
#include "study/statements/text.hpp"

namespace tridem::app::report {

namespace {

using verdicts::Verdict;

// The words of a case key in the question.
std::string key_words(const std::string& key) {
  if (key == "breaking_strain") return "cover strength (breaking strain)";
  if (key == "dip") return "basement fault dip";
  std::string words = key;
  std::replace(words.begin(), words.end(), '_', ' ');
  return words;
}

// "1.40 [0.75, 2.05]": the mean and its interval; the mean alone without one; "-" for none.
std::string point_text(const plot::Series& s, double x) {
  for (std::size_t k = 0; k < s.x.size(); ++k) {
    if (std::abs(s.x[k] - x) > 1e-9 * std::max(1.0, std::abs(x))) continue;
    std::string t = fmt::fixed(s.y[k], 2);
    if (k < s.lo.size() && std::isfinite(s.lo[k]) && std::isfinite(s.hi[k]))
      t += " [" + fmt::fixed(s.lo[k], 2) + ", " + fmt::fixed(s.hi[k], 2) + "]";
    return t;
  }
  return "-";
}

// `label(x)` names the case of a row ("breaking strain 0.01", "dip 30 deg").
void panel_rows(std::ostringstream& h, const SweepPsPanel& p,
                const std::function<std::string(double)>& label) {
  std::set<double> xs;
  for (const plot::Series* s : {&p.estimator, &p.fitted, &p.tracked, &p.front})
    xs.insert(s->x.begin(), s->x.end());
  for (double x : xs)
    h << "<tr><td class=\"num\">" << escape(label(x)) << "</td><td class=\"num\">"
      << point_text(p.estimator, x) << "</td><td class=\"num\">" << point_text(p.fitted, x)
      << "</td><td class=\"num\">" << point_text(p.tracked, x) << "</td><td class=\"num\">"
      << point_text(p.front, x) << "</td></tr>\n";
}

std::string verdict_class(Verdict v) {
  return v == Verdict::agrees           ? "agrees"
         : v == Verdict::differs        ? "differs"
         : v == Verdict::not_applicable ? "na"
                                        : "undetermined";
}

// A statement's row: its id on the page, the link's text, the result.
struct Row {
  std::string anchor, label;
  const verdicts::StatementResult* result;
};

// One line per verdict: "agrees 12: S1 S4 ...", each id a link to its row.
void counts(std::ostringstream& h, const std::vector<Row>& rows) {
  std::map<Verdict, std::vector<Row>> by;
  for (const Row& row : rows) by[row.result->verdict].push_back(row);
  h << "<ul class=\"verdicts\">\n";
  for (Verdict v :
       {Verdict::agrees, Verdict::differs, Verdict::undetermined, Verdict::not_applicable}) {
    const auto it = by.find(v);
    if (it == by.end()) continue;
    h << "<li><span class=\"badge " << verdict_class(v) << "\">"
      << escape(verdicts::verdict_text(v)) << " " << it->second.size() << "</span> ";
    for (const Row& r : it->second)
      h << "<a href=\"#" << escape(r.anchor) << "\" title=\"" << escape(r.result->words) << "\">"
        << escape(r.label) << "</a> ";
    h << "</li>\n";
  }
  h << "</ul>\n";
}

}  // namespace

std::string study_question(const std::vector<std::string>& cases) {
  std::vector<std::string> keys;
  std::map<std::string, std::set<std::string>> values;
  for (const std::string& name : cases) {
    std::istringstream in(name);
    for (std::string pair; std::getline(in, pair, ',');) {
      const auto eq = pair.find('=');
      if (eq == std::string::npos) continue;
      const std::string key = pair.substr(0, eq);
      if (values.count(key) == 0) keys.push_back(key);
      values[key].insert(pair.substr(eq + 1));
    }
  }
  std::vector<std::string> varied;
  for (const std::string& k : keys)
    if (values[k].size() > 1) varied.push_back(key_words(k));
  std::string with;
  for (std::size_t k = 0; k < varied.size(); ++k)
    with += (k == 0 ? "" : k + 1 == varied.size() ? " and with " : ", ") + varied[k];
  return "How does the trishear propagation-to-slip ratio (p/s) of the fold above the basement "
         "fault change" +
         (with.empty() ? std::string(" between the cases") : " with " + with) +
         ", and do the paper's statements hold?";
}

std::string ps_table_html(const SweepPs& ps) {
  std::ostringstream h;
  h << "<div class=\"table\"><table>\n<thead><tr><th>case</th><th>study estimator</th>"
       "<th>least-squares history fit</th><th>tracked tip</th><th>broken-bond front</th></tr>"
       "</thead>\n<tbody>\n";
  panel_rows(h, ps.strength, [&](double x) {
    return "breaking strain " + fmt::general(x, 4) + " (" + ps.strength.title + ")";
  });
  panel_rows(h, ps.dip,
             [&](double x) { return "dip " + fmt::general(x, 4) + " deg (" + ps.dip.title + ")"; });
  h << "</tbody></table></div>\n";
  return h.str();
}

std::string verdict_counts_html(const verdicts::StatementsModel& model) {
  namespace text = study::statement_text;
  std::ostringstream h;
  for (const verdicts::StatementsSection& s : model.sections) {
    std::vector<Row> rows;
    for (const verdicts::StatementResult& r : s.statements)
      rows.push_back({(s.normal_faults ? "normal-" : "") + r.id, r.id, &r});
    h << "<p class=\"counts-head\">" << inline_html(text::section_heading(s).text) << " ("
      << rows.size() << " statements)</p>\n";
    counts(h, rows);
  }
  if (!model.layering.empty()) {
    std::vector<Row> rows;
    for (const verdicts::LayeringResult& l : model.layering)
      rows.push_back({l.result.id + "-" + l.layered, l.result.id + " " + l.layered, &l.result});
    h << "<p class=\"counts-head\">Layered covers (" << rows.size() << " rows)</p>\n";
    counts(h, rows);
  }
  return h.str();
}

}  // namespace tridem::app::report
