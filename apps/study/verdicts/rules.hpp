#pragma once
// The rules that turn ensembles into verdicts (docs/sweep.md "The paper's statements", Rules):
// plain Stats in, a Verdict out. A rule is a kind (a row of kRuleTable: its function) with its
// thresholds; a new rule is a function here and a row in the table (rules.cpp).
#include <span>
#include <string_view>
#include <vector>

#include "study/verdicts/stats.hpp"

namespace tridem::verdicts {

// not_applicable: a statement about contraction, on normal-fault cases (never a rule's result).
enum class Verdict { agrees, differs, undetermined, not_applicable };

// Threshold rules on one ensemble (mean +- 2 standard errors, two_se_interval): `above` agrees
// when mean - 2 SE > t, differs when mean + 2 SE < t; `below` the mirror; `within` agrees when the
// interval lies inside [lo, hi], differs when it lies wholly outside. Undetermined otherwise and
// without scatter (n < 2).
[[nodiscard]] Verdict above(const Stats& s, double t);
[[nodiscard]] Verdict below(const Stats& s, double t);
[[nodiscard]] Verdict within(const Stats& s, double lo, double hi);

// The trend rule ("X increases along the ordered points"): every neighbouring pair differs in
// the stated direction by more than pair_margin -> agrees; every pair in the opposite direction
// by that margin -> differs; otherwise the extremes (first and last) decide with the same margin,
// else undetermined. `unseparated` receives the indices i of the pairs (i, i + 1) not separated in
// the stated direction.
[[nodiscard]] Verdict trend(std::span<const Stats> points, bool increasing,
                            std::vector<int>* unseparated = nullptr);

// "Highest at the last point": the last point exceeds every other by pair_margin -> agrees; one
// exceeds it by the margin -> differs; else undetermined.
[[nodiscard]] Verdict highest_last(std::span<const Stats> points);

// Several verdicts as one: none -> undetermined; one differs -> differs; all agree -> agrees;
// else undetermined.
[[nodiscard]] Verdict combine(std::span<const Verdict> verdicts);

// A rule with its thresholds: above (lo), below (hi), within (lo, hi); the others have none.
enum class RuleKind { above, below, within, increasing, decreasing, highest_last };
struct Rule {
  RuleKind kind = RuleKind::above;
  double lo = NAN, hi = NAN;
};
[[nodiscard]] constexpr Rule greater_than(double t) {
  return {RuleKind::above, t, NAN};
}
[[nodiscard]] constexpr Rule less_than(double t) {
  return {RuleKind::below, NAN, t};
}
[[nodiscard]] constexpr Rule between(double lo, double hi) {
  return {RuleKind::within, lo, hi};
}
inline constexpr Rule kIncreasing{RuleKind::increasing};
inline constexpr Rule kDecreasing{RuleKind::decreasing};
inline constexpr Rule kHighestLast{RuleKind::highest_last};

// A rule applied to its points (in their order): the verdict, and for a trend the pairs (i, i + 1)
// not separated in the stated direction.
struct Judgement {
  Verdict verdict = Verdict::undetermined;
  std::vector<int> unseparated;
};
// No point: undetermined. Threshold rules hold at every point (combine of each point's verdict).
[[nodiscard]] Judgement judge(const Rule& rule, std::span<const Stats> points);

// The rule table: every kind once, with its name (as docs/sweep.md calls it), the thresholds it
// reads and its function.
struct RuleRow {
  RuleKind kind;
  std::string_view name;
  int thresholds;  // 0, 1 (above: lo, below: hi) or 2 (lo, hi)
  Judgement (*apply)(const Rule&, std::span<const Stats>);
};
[[nodiscard]] std::span<const RuleRow> rule_table();
[[nodiscard]] const RuleRow& rule_row(RuleKind kind);

}  // namespace tridem::verdicts
