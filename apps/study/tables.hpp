#pragma once
// The study tables (docs/sweep.md): table.csv / table.md (one row per case: the ensemble of its
// packings), packings.csv (one row per run), velocity.csv (per case and displacement window),
// frames.csv (per case and stored frame); statements.md is statements.hpp's. Text is a pure
// function of the measures, so a local and an MPI sweep of the same cases write identical bytes.
#include <string>
#include <vector>

#include "study/ensemble.hpp"

namespace tridem::app::study {

std::string table_csv(const std::vector<CaseEnsemble>& cases);
std::string table_markdown(const std::vector<CaseEnsemble>& cases);
std::string velocity_csv(const std::vector<CaseEnsemble>& cases);
std::string frames_csv(const std::vector<CaseEnsemble>& cases);
// table.md's section on cavities, overhangs and scarps (surface_tables.cpp).
std::string overhang_markdown(const std::vector<CaseEnsemble>& cases);

}  // namespace tridem::app::study
