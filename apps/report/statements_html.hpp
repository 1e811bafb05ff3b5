#pragma once
// The statements' result model (apps/study/verdicts/model.hpp) as HTML for `tridem report`: the
// same headings, paragraphs and tables as statements.md (apps/study/statements/text.hpp), a
// cell's lines separated by <br> elements, verdict cells classed (agrees, differs, na) so the page
// can colour them, each statement's row with an id (S4, normal-S4, L1-<case>).
#include <string>

#include "study/verdicts/model.hpp"

namespace tridem::app::report {

// Headings shifted down by `heading_shift` levels (the file's title is <h3> with shift 2).
std::string statements_html(const verdicts::StatementsModel& model, int heading_shift);

}  // namespace tridem::app::report
