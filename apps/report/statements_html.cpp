#include "report/statements_html.hpp"

#include <algorithm>
#include <sstream>
#include <vector>

#include "report/html.hpp"
#include "study/statements/text.hpp"

namespace tridem::app::report {

namespace {

namespace text = study::statement_text;
using verdicts::Verdict;

std::string lines_html(const std::vector<std::string>& lines) {
  std::string h;
  for (const std::string& l : lines) h += (h.empty() ? "" : "<br>") + inline_html(l);
  return h;
}

std::string td(const std::string& html) {
  return "<td>" + html + "</td>";
}

std::string verdict_td(Verdict v) {
  const char* cls = v == Verdict::agrees           ? "agrees"
                    : v == Verdict::differs        ? "differs"
                    : v == Verdict::not_applicable ? "na"
                                                   : nullptr;
  const std::string open = cls ? "<td class=\"" + std::string(cls) + "\">" : std::string("<td>");
  return open + escape(verdicts::verdict_text(v)) + "</td>";
}

void heading(std::ostringstream& h, const text::Heading& head, int shift) {
  const int level = std::min(6, head.level + shift);
  h << "<h" << level << ">" << inline_html(head.text) << "</h" << level << ">\n";
}

void paragraph(std::ostringstream& h, const std::string& p) {
  h << "<p>" << inline_html(p) << "</p>\n";
}

void table_open(std::ostringstream& h, const std::vector<std::string>& columns) {
  h << "<div class=\"table\"><table>\n<thead><tr>";
  for (const std::string& c : columns) h << "<th>" << inline_html(c) << "</th>";
  h << "</tr></thead>\n<tbody>\n";
}

void table_close(std::ostringstream& h) {
  h << "</tbody></table></div>\n";
}

// A row's opening tag: an id to link to, and the paper's figure when the statement cites one.
std::string row_open(const std::string& id, const std::string& figure) {
  return "<tr id=\"" + escape(id) + "\"" +
         (figure.empty() ? std::string() : " data-figure=\"" + escape(figure) + "\"") + ">";
}

void section(std::ostringstream& h, const verdicts::StatementsSection& s, int shift) {
  heading(h, text::section_heading(s), shift);
  for (const std::string& p : text::section_intro(s)) paragraph(h, p);
  table_open(h, text::statement_columns());
  for (const verdicts::StatementResult& r : s.statements)
    h << row_open((s.normal_faults ? "normal-" : "") + r.id, r.figure) << td(escape(r.id))
      << td(inline_html(r.words)) << td(inline_html(text::cases(r)))
      << td(inline_html(r.definition)) << td(lines_html(text::number_lines(r)))
      << td(lines_html(text::rule_lines(r))) << verdict_td(r.verdict)
      << td(lines_html(text::p_lines(r))) << td(lines_html(text::holm_lines(r))) << "</tr>\n";
  table_close(h);
  paragraph(h, text::tally_line(s));
  for (const std::string& p : text::section_closing(s)) paragraph(h, p);
}

}  // namespace

std::string statements_html(const verdicts::StatementsModel& model, int heading_shift) {
  std::ostringstream h;
  for (const verdicts::StatementsSection& s : model.sections) section(h, s, heading_shift);
  if (model.beyond.empty()) return h.str();
  heading(h, text::beyond_heading(), heading_shift);
  paragraph(h, text::beyond_intro(model));
  if (model.layering.empty()) return h.str();
  paragraph(h, text::layering_intro(model));
  table_open(h, text::layering_columns());
  for (const verdicts::LayeringResult& l : model.layering)
    h << row_open(l.result.id + "-" + l.layered, "") << td(escape(l.result.id))
      << td(inline_html(l.layered)) << td(inline_html(text::layering_reference(l)))
      << td(lines_html(text::number_lines(l.result))) << td(lines_html(text::rule_lines(l.result)))
      << verdict_td(l.result.verdict) << td(lines_html(text::p_lines(l.result)))
      << td(lines_html(text::holm_lines(l.result))) << "</tr>\n";
  table_close(h);
  return h.str();
}

}  // namespace tridem::app::report
