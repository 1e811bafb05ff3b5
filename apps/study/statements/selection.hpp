#pragma once
// The cases a statement's check reads (docs/sweep.md "The paper's statements", Cases): the
// standard model, the strength and dip series, their ends, stored frames; per fault sense, and
// the paper's models only (homogeneous covers without growth strata). Turns a declaration's
// column and selection into labelled points (verdicts::Point) for the rules.
#include <string>
#include <utility>
#include <vector>

#include "study/ensemble.hpp"
#include "study/statements/declarations.hpp"
#include "study/verdicts/model.hpp"

namespace tridem::app::study {

// The cases of one fault sense. Reverse: the paper's selections. Normal (extension, beyond the
// paper): the strength series is the normal cases at their most frequent dip, the dip series
// those at breaking strain 0.05, and the standard model's checks read every normal case, each
// on its own (the paper's standard is a reverse model; see for_sense).
struct Study {
  dem::Sense sense = dem::Sense::reverse;
  std::vector<const CaseEnsemble*> all, strengths, dips;
  const CaseEnsemble* standard = nullptr;
  const CaseEnsemble* weak = nullptr;
  const CaseEnsemble* strong = nullptr;
  double strength_dip = 45;

  Study(const std::vector<CaseEnsemble>& cases, dem::Sense of_sense);
  [[nodiscard]] const CaseEnsemble* at_dip(double dip) const;
};

// Whether some case with runs has this sense.
[[nodiscard]] bool has_cases(const std::vector<CaseEnsemble>& cases, dem::Sense sense);

// The paper's models: a homogeneous cover without growth strata. Layered and growth cases are
// not points of its strength or dip series (a layered cover of mean breaking strain 0.055 is not
// a cover of strength 0.055), so the paper's statements read the others only.
[[nodiscard]] bool paper_model(const CaseEnsemble& e);
[[nodiscard]] std::vector<CaseEnsemble> paper_cases(const std::vector<CaseEnsemble>& cases);

// The selection a check reads in this study. No standard model among normal faults: its checks
// read every case (each must agree), its frames the strongest cover's, and "standard vs
// strongest" the weakest against the strongest.
[[nodiscard]] Cases for_sense(const Study& s, Cases c);

// A selection as the tables name it in this study (the normal strength series at its own dip).
[[nodiscard]] std::string cases_text(const Study& s, Cases c);

// The points of a column on a selection: one per case (labelled as the selection names it), or
// per stored frame ("slip <s>") for a frames selection; empty when a case is missing.
// std::logic_error for a column the tables do not have.
[[nodiscard]] std::vector<verdicts::Point> points_of(const Study& s, const std::string& column,
                                                     Cases c);

// The ensemble of a table.csv column over one case's runs.
[[nodiscard]] verdicts::Stats case_stats(const std::string& column, const CaseEnsemble& e);
// A case's point: its label, the column's ensemble and finite values, at x = its breaking strain
// (its dip when by_dip).
[[nodiscard]] verdicts::Point case_point(std::string label, const std::string& column,
                                         const CaseEnsemble& e, bool by_dip = false);

// L1's reference of a layered case: the homogeneous case without growth of the same sense and
// dip whose breaking strain is the layered cover's thickness-weighted mean (within
// kSameMeanStrength, relative); nullptr when the study has none.
[[nodiscard]] const CaseEnsemble* layering_reference(const CaseEnsemble& layered,
                                                     const std::vector<CaseEnsemble>& cases);

}  // namespace tridem::app::study
