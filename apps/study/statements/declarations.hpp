#pragma once
// The statements of Finch, Hardy & Gawthorpe (2003), sections 3 and 4 (S1-S35), and the paper's
// closing expectation on layered covers (L1), as declarations: the paper's words, the measure,
// and per check a table.csv column (frames.csv's for a selection of stored frames), the cases it
// reads and the rule with its threshold (docs/sweep.md "The paper's statements"). The rules and
// statistics are apps/study/verdicts; tests/apps/test_statements.cpp checks every column named
// here against the tables' columns.
#include <string_view>
#include <vector>

#include "study/verdicts/rules.hpp"

namespace tridem::app::study {

// Which cases a check reads (selection.hpp turns it into points).
enum class Cases {
  standard,  // dip 45, breaking strain 0.05
  weak,
  strong,  // lowest / highest breaking strain at dip 45 (of at least two)
  dip30,
  dip80,            // breaking strain 0.05
  dips,             // breaking strain 0.05, by dip
  strengths,        // dip 45, by breaking strain
  standard_strong,  // [standard, strong]
  strong_weak,      // [strong, weak]
  weak_and_strong,  // [weak, strong], each on its own
  every,            // every case, in table order
  frames_standard,  // the standard case's stored frames, by slip
  frames_strong,    // the strongest case's stored frames, by slip
};

// A selection of stored frames: its columns are frames.csv's.
[[nodiscard]] bool reads_frames(Cases c);

struct CheckDecl {
  std::string_view column;
  Cases cases;
  verdicts::Rule rule;
};

struct StatementDecl {
  std::string_view id;
  std::string_view words;       // the paper's words, short
  std::string_view definition;  // the measure
  std::vector<CheckDecl> checks;
  std::vector<std::string_view> also;  // columns reported beside, on the first check's cases
  // false: about contraction or quoting a number of the paper's reverse models (docs/sweep.md
  // "Normal faults"), not judged on normal-fault cases.
  bool normal_faults = true;
  std::string_view figure = {};  // the paper's figure the words cite
};

// S1-S35, in order, then the trend tests T1, ... (a slope rule on a p/s measure each).
[[nodiscard]] const std::vector<StatementDecl>& statement_table();

// L1 (section 5): each layered case against the homogeneous case without growth of the same
// sense and dip whose breaking strain is the layered cover's thickness-weighted mean (within
// kSameMeanStrength, relative). Kink-like: a steeper steepest forelimb dip on a narrower fold
// zone, each by the trend rule over the pair (reference -> layered).
inline constexpr double kSameMeanStrength = 0.01;
struct LayeringDecl {
  std::string_view id;
  std::string_view words;
  std::vector<CheckDecl> checks;  // cases: Cases::every (the pair)
  std::vector<std::string_view> also;
};
[[nodiscard]] const LayeringDecl& layering_statement();

}  // namespace tridem::app::study
