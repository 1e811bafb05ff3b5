#pragma once
// The statements of Finch, Hardy & Gawthorpe (2003), sections 3 and 4 (S1-S35), each with its
// case(s), measure, the ensemble numbers and a verdict by a stated rule (docs/sweep.md "The
// paper's statements"). Table-driven: a statement is a few lines naming table columns and rules.
#include <string>
#include <vector>

#include "study/ensemble.hpp"

namespace tridem::app::study {

// not_applicable: a statement about contraction, on normal-fault cases.
enum class Verdict { agrees, differs, undetermined, not_applicable };

// A threshold rule on one ensemble (mean +- 2 standard errors, sd / sqrt(n)): `above` agrees when
// mean - 2 SE > t, differs when mean + 2 SE < t; `below` the mirror; `within` agrees when the
// interval lies inside [lo, hi], differs when it lies wholly outside. Undetermined otherwise and
// for n < 2 (no scatter).
Verdict above(const Stats& s, double t);
Verdict below(const Stats& s, double t);
Verdict within(const Stats& s, double lo, double hi);

// The trend rule ("X increases along the ordered points"): every neighbouring pair differs in
// the stated direction by more than 2 sqrt(sd_a^2 / n_a + sd_b^2 / n_b) -> agrees; every pair in
// the opposite direction by that margin -> differs; otherwise the extremes (first and last)
// decide with the same margin, else undetermined. `unseparated` receives the indices i of the
// pairs (i, i + 1) not separated in the stated direction.
Verdict trend(const std::vector<Stats>& points, bool increasing,
              std::vector<int>* unseparated = nullptr);

std::string verdict_text(Verdict v);

// statements.md: every statement S1-S35 as a row, and a count of the verdicts; the reverse-fault
// cases first (the paper's models), then, when the study has normal-fault cases, the same table
// on those alone (contractional statements "not applicable (normal fault)").
std::string statements_markdown(const std::vector<CaseEnsemble>& cases);
// statements.csv: one row per point of each check (a case, or a stored frame) and of each
// reported-beside column: id, the statement's verdict, check (1, 2, ... or `also`), column,
// cases, rule, the check's verdict, point (its label), mean, sd, n. Rows of normal-fault cases
// follow, their cases prefixed "normal faults: ".
std::string statements_csv(const std::vector<CaseEnsemble>& cases);

}  // namespace tridem::app::study
