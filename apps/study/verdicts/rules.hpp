#pragma once
// The rules that turn ensembles into verdicts (docs/sweep.md "The paper's statements", Rules):
// plain numbers in, tests and a Verdict out. A rule is a kind (a row of kRuleTable: its function)
// with its thresholds; a new rule is a function here and a row in the table (rules.cpp).
//
// A rule makes one or more tests of its points (each with a p-value); the family of every test of
// a statements table is Holm-corrected (adjust_family in model.hpp) and a test decides at a
// Holm-adjusted p < kAlpha. Then: agrees when every test decides on the statement's side, differs
// when one decides on the other side, else undetermined (a bound: agrees unless one decides
// against it). Every test needs n >= 2 per point (NaN p otherwise: undetermined).
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "study/verdicts/stats.hpp"

namespace tridem::verdicts {

// not_applicable: a statement about contraction, on normal-fault cases (never a rule's result).
enum class Verdict { agrees, differs, undetermined, not_applicable };

// The family-wise error rate of a statements table's family of tests.
inline constexpr double kAlpha = 0.05;

// The values a rule reads at one point: the ensemble's Stats, every finite value (one per
// packing) and the point's position along its series (breaking strain, dip or slip; NaN none).
struct Sample {
  Stats stats;
  std::vector<double> values;
  double x = NAN;
};

// A rule with its thresholds: above (lo), below (hi), within (lo, hi), at_least (lo: a bound the
// data must not be shown to fall below); slope_* regress every packing's value on x (log10 x
// when log_x); the others have none.
enum class RuleKind {
  above,
  below,
  within,
  increasing,
  decreasing,
  highest_last,
  at_least,
  slope_increasing,
  slope_decreasing
};
struct Rule {
  RuleKind kind = RuleKind::above;
  double lo = NAN, hi = NAN;
  bool log_x = false;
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
[[nodiscard]] constexpr Rule at_least(double bound) {
  return {RuleKind::at_least, bound, NAN};
}
[[nodiscard]] constexpr Rule slope(bool increasing, bool log_x) {
  return {increasing ? RuleKind::slope_increasing : RuleKind::slope_decreasing, NAN, NAN, log_x};
}
inline constexpr Rule kIncreasing{RuleKind::increasing};
inline constexpr Rule kDecreasing{RuleKind::decreasing};
inline constexpr Rule kHighestLast{RuleKind::highest_last};

// One test of a rule: what it compares (point indices; b < 0 for a one-point test, both < 0 for a
// test over every point), its raw p-value, and the side its estimate lies on (+1 the statement's,
// -1 the other, 0 neither: an estimate exactly at the threshold).
struct Test {
  int a = -1, b = -1;
  double p = NAN;
  int side = 0;
  double holm = NAN;  // set by the family (adjust_family)
};

// Beside a slope rule: the OLS slope of every packing's value on x with its 95 % t interval and
// p; the Jonckheere-Terpstra test over the points as ordered groups (one-sided p in the stated
// direction).
struct TrendNumbers {
  SlopeTest slope;
  JTTest jt;
  double jt_p = NAN;
};

struct Judgement {
  std::vector<Test> tests;
  // A trend over ordered points: the neighbouring pairs (i, i + 1) whose Welch test (raw p <
  // kAlpha) does not separate them in the stated direction.
  std::vector<int> unseparated;
  TrendNumbers trend;  // slope rules only
};

// The raw tests of a rule on its points, in their order. No point: no test.
//  above t / below t: per point the one-sample t test (n - 1 df) of mean = t, two-sided;
//  within lo..hi: per point, a mean inside: the larger p of the tests against lo and hi (both
//    must decide: the 1 - alpha t interval inside the band), a mean outside: the test against
//    the bound it passes;
//  increasing / decreasing: Welch's test of the first against the last point;
//  highest_last: Welch's test of each other point against the last;
//  at_least b: per point the one-sample t test of mean = b (a mean below b: side -1);
//  slope_*: the OLS slope's t test (n - 2 df) over every packing's value.
[[nodiscard]] Judgement judge(const Rule& rule, std::span<const Sample> points);

// The verdict of a rule's tests once adjusted (Test::holm): see the header comment.
[[nodiscard]] Verdict verdict_of(const Rule& rule, std::span<const Test> tests);

// The test that states a check's p: one that decides against the statement (the smallest Holm
// p), else the weakest of the tests (the largest Holm p; they must all decide to agree). Null
// without tests.
[[nodiscard]] const Test* deciding_test(std::span<const Test> tests);

// Several verdicts as one: none -> undetermined; one differs -> differs; all agree -> agrees;
// else undetermined.
[[nodiscard]] Verdict combine(std::span<const Verdict> verdicts);

// The rule table: every kind once, with its name (as docs/sweep.md calls it), the thresholds it
// reads and its function.
struct RuleRow {
  RuleKind kind;
  std::string_view name;
  int thresholds;  // 0, 1 (above, at_least: lo; below: hi) or 2 (lo, hi)
  Judgement (*apply)(const Rule&, std::span<const Sample>);
};
[[nodiscard]] std::span<const RuleRow> rule_table();
[[nodiscard]] const RuleRow& rule_row(RuleKind kind);

}  // namespace tridem::verdicts
