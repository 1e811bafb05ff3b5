#pragma once
// The statements' result model (docs/sweep.md "The paper's statements"): what statements.md,
// statements.csv and the report's page show, as plain fields. Built by apps/study/statements
// from a study's ensembles, rendered by one renderer per format; nothing here is markup.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "study/verdicts/rules.hpp"
#include "study/verdicts/stats.hpp"

namespace tridem::verdicts {

// One point of a check: a case (its label in the selection) or a stored frame ("slip <s>").
// values: every finite value (one per packing); x: the point's place along its series (breaking
// strain, dip or slip; NaN none), read by the slope rules.
struct Point {
  std::string label;
  Stats stats;
  std::vector<double> values = {};
  double x = NAN;
};

// One check: a column on the points of a selection, judged by a rule.
struct CheckResult {
  std::string column;
  std::string cases;  // the selection, as the tables name it ("strength series (dip 45)")
  Rule rule;
  std::string rule_text;      // the rule as the tables state it ("> 0 (t test)")
  std::vector<Point> points;  // empty: the case(s) are not in the study
  // The labels of the pairs of a trend over more than two points that are not separated in the
  // stated direction (the tables note them); empty otherwise.
  std::vector<std::pair<std::string, std::string>> unseparated;
  std::vector<Test> tests;  // the rule's tests; Holm p set by adjust_family
  TrendNumbers trend;       // slope rules
  // Each point's 95 % t interval (n - 1 df; NaN bounds for n < 2), for the bound rule's note.
  std::vector<Interval> intervals;
  // The check's p-value and its Holm-adjusted value: the deciding test's (deciding_test); NaN
  // without a test.
  double p = NAN, p_holm = NAN;
  Verdict verdict = Verdict::undetermined;
};

// A column reported beside a statement's checks, on the first check's selection; not judged.
struct AlsoResult {
  std::string column;
  std::string cases;
  std::vector<Point> points;
};

struct StatementResult {
  std::string id, words, definition;  // the paper's words (short), the measure's definition
  std::string figure;                 // the paper's figure the statement cites ("" none)
  std::vector<std::string> cases;     // every check's selection, each once, in order
  std::vector<CheckResult> checks;    // none when not applicable
  std::vector<AlsoResult> also;
  Verdict verdict = Verdict::undetermined;
};

// A check's rule applied to its points: the raw tests and the unseparated pairs by label. Its
// verdict, p and Holm p come with its family (adjust_family).
[[nodiscard]] CheckResult judge_check(std::string column, std::string cases, const Rule& rule,
                                      std::string rule_text, std::vector<Point> points);

// The family of every test of these statements' checks: Holm's step-down adjustment across all
// of them, then each check's verdict (verdict_of), p and Holm p (deciding_test) and each
// statement's verdict (statement_verdict; not_applicable stays).
void adjust_family(std::vector<StatementResult*> statements);

// The verdict of a statement: its checks' verdicts combined (combine).
[[nodiscard]] Verdict statement_verdict(const std::vector<CheckResult>& checks);

struct Tally {
  int agree = 0, differ = 0, undetermined = 0, not_applicable = 0, all = 0;
};
[[nodiscard]] Tally tally(const std::vector<StatementResult>& statements);

// The statements judged on the cases of one fault sense.
struct StatementsSection {
  bool normal_faults = false;             // the cases with sense = normal (beyond the paper)
  bool opens_file = false;                // a normal section with no reverse section before it
  double strength_dip = 45;               // the strength series' dip
  double weakest = NAN, strongest = NAN;  // the strength series' ends (NaN: fewer than two)
  std::size_t fewest_packings = 0, most_packings = 0;
  std::vector<StatementResult> statements;
};

// A case the paper's statements do not read: a layered cover or growth strata.
struct BeyondCase {
  std::string name;
  int layers = 0;
  double mean_breaking_strain = NAN;
  double growth_rate = 0;
};

// L1: one layered case against its homogeneous reference.
struct LayeringResult {
  std::string layered;
  std::string reference;  // "" when the study has none
  StatementResult result;
};

struct StatementsModel {
  std::vector<StatementsSection> sections;  // reverse first, then normal faults
  std::vector<BeyondCase> beyond;           // empty: no section beyond the paper
  std::vector<LayeringResult> layering;
  std::string layering_words;  // L1's statement (the paper's section 5)
};

[[nodiscard]] std::string verdict_text(Verdict v);

}  // namespace tridem::verdicts
