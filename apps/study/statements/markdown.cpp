// statements.md: the result model as markdown, the lines of a cell joined by <br> (a pipe table
// holds no newline).
#include <sstream>

#include "study/statements.hpp"
#include "study/statements/text.hpp"

namespace tridem::app::study {

namespace {

namespace text = statement_text;

std::string joined(const std::vector<std::string>& lines, const std::string& separator) {
  std::string t;
  for (const std::string& l : lines) t += (t.empty() ? "" : separator) + l;
  return t;
}

void heading(std::ostringstream& out, const text::Heading& h) {
  out << std::string(static_cast<std::size_t>(h.level), '#') << ' ' << h.text << "\n\n";
}

void table_head(std::ostringstream& out, const std::vector<std::string>& columns) {
  out << "| " << joined(columns, " | ") << " |\n|";
  for (std::size_t k = 0; k < columns.size(); ++k) out << "---|";
  out << '\n';
}

void section(std::ostringstream& out, const verdicts::StatementsSection& s) {
  // A section after another opens with a blank line.
  if (s.normal_faults && !s.opens_file) out << '\n';
  heading(out, text::section_heading(s));
  for (const std::string& p : text::section_intro(s)) out << p << "\n\n";
  table_head(out, text::statement_columns());
  for (const verdicts::StatementResult& r : s.statements)
    out << "| " << r.id << " | " << r.words << " | " << text::cases(r) << " | " << r.definition
        << " | " << joined(text::number_lines(r), "<br>") << " | "
        << joined(text::rule_lines(r), "<br>") << " | " << verdicts::verdict_text(r.verdict)
        << " | " << joined(text::p_lines(r), "<br>") << " | " << joined(text::holm_lines(r), "<br>")
        << " |\n";
  out << '\n' << text::tally_line(s) << '\n';
  for (const std::string& p : text::section_closing(s)) out << '\n' << p << '\n';
}

void beyond(std::ostringstream& out, const verdicts::StatementsModel& m) {
  if (m.beyond.empty()) return;
  out << '\n';
  heading(out, text::beyond_heading());
  out << text::beyond_intro(m) << '\n';
  if (m.layering.empty()) return;
  out << '\n' << text::layering_intro(m) << "\n\n";
  table_head(out, text::layering_columns());
  for (const verdicts::LayeringResult& l : m.layering)
    out << "| " << l.result.id << " | " << l.layered << " | " << text::layering_reference(l)
        << " | " << joined(text::number_lines(l.result), "<br>") << " | "
        << joined(text::rule_lines(l.result), "<br>") << " | "
        << verdicts::verdict_text(l.result.verdict) << " | "
        << joined(text::p_lines(l.result), "<br>") << " | "
        << joined(text::holm_lines(l.result), "<br>") << " |\n";
}

}  // namespace

std::string statements_markdown(const verdicts::StatementsModel& model) {
  std::ostringstream out;
  for (const verdicts::StatementsSection& s : model.sections) section(out, s);
  beyond(out, model);
  return out.str();
}

std::string statements_markdown(const std::vector<CaseEnsemble>& cases) {
  return statements_markdown(evaluate_statements(cases));
}

}  // namespace tridem::app::study
