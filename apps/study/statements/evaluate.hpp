#pragma once
// The statements judged on a study: the declarations (declarations.hpp) read through the case
// selections (selection.hpp) into the result model (verdicts/model.hpp) that statements.md,
// statements.csv and the report render.
#include <vector>

#include "study/ensemble.hpp"
#include "study/statements/declarations.hpp"
#include "study/verdicts/model.hpp"

namespace tridem::app::study {

// The reverse-fault cases first (the paper's models), then, when the study has normal-fault
// cases, the same statements on those alone (contractional statements not applicable); the
// paper's models only (paper_cases). Then the cases beyond the paper and L1 on each layered case.
[[nodiscard]] verdicts::StatementsModel evaluate_statements(const std::vector<CaseEnsemble>& cases);

// The rule as the tables state it; `c` the selection as the study reads it (for_sense).
[[nodiscard]] std::string rule_text(const verdicts::Rule& r, Cases c);

}  // namespace tridem::app::study
