#pragma once
// The statements of Finch, Hardy & Gawthorpe (2003), sections 3 and 4 (S1-S35), and L1 on
// layered covers, judged on a study (docs/sweep.md "The paper's statements"): declarations
// (statements/declarations), the cases they read (statements/selection), the statistics and
// rules (verdicts/, a library without I/O), the result model (verdicts/model.hpp,
// statements/evaluate) and one renderer per format: statements.md and statements.csv here, the
// report's HTML in apps/report/statements_html.
#include <string>
#include <vector>

#include "study/ensemble.hpp"
#include "study/statements/evaluate.hpp"
#include "study/verdicts/model.hpp"

namespace tridem::app::study {

// statements.md: every statement S1-S35 as a row, and a count of the verdicts; the reverse-fault
// cases first (the paper's models), then, when the study has normal-fault cases, the same table
// on those alone (contractional statements "not applicable (normal fault)"); then the cases
// beyond the paper and L1.
std::string statements_markdown(const verdicts::StatementsModel& model);
std::string statements_markdown(const std::vector<CaseEnsemble>& cases);
// statements.csv: one row per point of each check (a case, or a stored frame) and of each
// reported-beside column: id, the statement's verdict, check (1, 2, ... or `also`), column,
// cases, rule, the check's verdict, point (its label), mean, sd, n. Rows of normal-fault cases
// follow, their cases prefixed "normal faults: ", then L1's.
std::string statements_csv(const verdicts::StatementsModel& model);
std::string statements_csv(const std::vector<CaseEnsemble>& cases);

}  // namespace tridem::app::study
