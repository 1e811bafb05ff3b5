#pragma once
// The first screen of `tridem report` (the answer before the evidence): the study's question,
// p/s against cover strength and against dip (the study figure's points as a short table), and
// the statements' verdict counts with a link to each statement's row.
#include <string>
#include <vector>

#include "plot/sweep_ps.hpp"
#include "study/verdicts/model.hpp"

namespace tridem::app::report {

// "How does ... change with <the keys the case names vary>?" from the case names (key=value,...).
std::string study_question(const std::vector<std::string>& cases);

// The points of both panels: one row per case (panel, x, then mean [95 % interval] of each
// series; "-" where a series has no point there).
std::string ps_table_html(const SweepPs& ps);

// Per statements section, each verdict with its count and the links (#S4, #normal-S4, ...), and
// the layered-cover rows (#L1-<case>).
std::string verdict_counts_html(const verdicts::StatementsModel& model);

}  // namespace tridem::app::report
