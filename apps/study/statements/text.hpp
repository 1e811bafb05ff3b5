#pragma once
// The words of the statements' tables, shared by their renderers (statements.md here, the
// report's HTML in apps/report/statements_html): headings, paragraphs, column headers and the
// lines of a cell, each a plain line of text whose only markup is `code` (a column name). A
// renderer joins and escapes them for its format; nothing here joins lines.
#include <string>
#include <vector>

#include "study/verdicts/model.hpp"

namespace tridem::app::study::statement_text {

// "25 ± 0.5 (3)", "25 (1)", "n/a": 3 significant digits.
[[nodiscard]] std::string stats(const verdicts::Stats& s);
// "standard: 25 ± 0.5 (3); ..." or "case(s) not in this study".
[[nodiscard]] std::string points(const std::vector<verdicts::Point>& points);

// The numbers cell of a statement: one line per check ("`col`: points (pairs not separated: ...)
// [verdict]", the verdict when it has several checks), then one per column reported beside
// ("also `col`: points").
[[nodiscard]] std::vector<std::string> number_lines(const verdicts::StatementResult& r);
// The p and Holm p cells: one line per check, the deciding test's ("n/a" without a test,
// "< 0.0001" below that).
[[nodiscard]] std::vector<std::string> p_lines(const verdicts::StatementResult& r);
[[nodiscard]] std::vector<std::string> holm_lines(const verdicts::StatementResult& r);
// The rule cell: one line per check ("`col` rule").
[[nodiscard]] std::vector<std::string> rule_lines(const verdicts::StatementResult& r);
// The case(s) cell: every check's selection, each once, "; "-separated.
[[nodiscard]] std::string cases(const verdicts::StatementResult& r);

// A section: its heading (level 1: the file's title; 2: a section of it), its paragraphs before
// the table, the tally line after it and the paragraphs after that.
struct Heading {
  int level;
  std::string text;
};
[[nodiscard]] Heading section_heading(const verdicts::StatementsSection& s);
[[nodiscard]] std::vector<std::string> section_intro(const verdicts::StatementsSection& s);
[[nodiscard]] std::vector<std::string> statement_columns();
[[nodiscard]] std::string tally_line(const verdicts::StatementsSection& s);
[[nodiscard]] std::vector<std::string> section_closing(const verdicts::StatementsSection& s);

// The section on the cases beyond the paper (level 2) and L1's table.
[[nodiscard]] Heading beyond_heading();
[[nodiscard]] std::string beyond_intro(const verdicts::StatementsModel& m);
[[nodiscard]] std::string layering_intro(const verdicts::StatementsModel& m);
[[nodiscard]] std::vector<std::string> layering_columns();
[[nodiscard]] std::string layering_reference(const verdicts::LayeringResult& l);

}  // namespace tridem::app::study::statement_text
