#pragma once
// The study tables (docs/sweep.md): table.csv / table.md (one row per finished case),
// velocity.csv (one row per case and displacement window), statements.md (the paper's claims
// beside the measured values). Text is a pure function of the measures, so a local and an MPI
// sweep of the same cases write identical bytes.
#include <string>
#include <vector>

#include "study/measure.hpp"

namespace tridem::app::study {

std::string table_csv(const std::vector<CaseMeasures>& rows);
std::string table_markdown(const std::vector<CaseMeasures>& rows);
std::string velocity_csv(const std::vector<CaseMeasures>& rows);
// The paper's statements (Finch et al. 2003) with the measured value and a verdict against the
// stated tolerance; a statement whose case is missing says so.
std::string statements_markdown(const std::vector<CaseMeasures>& rows);

}  // namespace tridem::app::study
