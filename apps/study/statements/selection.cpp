#include "study/statements/selection.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <stdexcept>

#include "common/format.hpp"
#include "study/cases.hpp"

namespace tridem::app::study {

namespace {

using verdicts::Point;

bool near(double a, double b) {
  return std::abs(a - b) < 1e-9 * std::max(1.0, std::abs(b));
}

std::string eps_label(const CaseEnsemble* e) {
  return "eps_b " + fmt::general(e->runs.front().breaking_strain, 6);
}
std::string dip_label(const CaseEnsemble* e) {
  return "dip " + fmt::general(e->runs.front().dip_deg, 6);
}

// The cases of a selection with their labels; empty when a case is missing.
std::vector<std::pair<std::string, const CaseEnsemble*>> select(const Study& s, Cases c) {
  using P = std::vector<std::pair<std::string, const CaseEnsemble*>>;
  auto one = [](const std::string& label, const CaseEnsemble* e) {
    return e ? P{{label, e}} : P{};
  };
  auto two = [](const std::string& la, const CaseEnsemble* a, const std::string& lb,
                const CaseEnsemble* b) {
    return a && b ? P{{la, a}, {lb, b}} : P{};
  };
  c = for_sense(s, c);
  switch (c) {
    case Cases::standard:
    case Cases::frames_standard:
      return one("standard", s.standard);
    case Cases::weak:
      return s.weak ? one(eps_label(s.weak), s.weak) : P{};
    case Cases::strong:
    case Cases::frames_strong:
      return s.strong ? one(eps_label(s.strong), s.strong) : P{};
    case Cases::dip30:
      return one("dip 30", s.at_dip(30));
    case Cases::dip80:
      return one("dip 80", s.at_dip(80));
    case Cases::dips: {
      P p;
      for (auto* e : s.dips) p.emplace_back(dip_label(e), e);
      return p.size() >= 2 ? p : P{};
    }
    case Cases::strengths: {
      P p;
      for (auto* e : s.strengths) p.emplace_back(eps_label(e), e);
      return p.size() >= 2 ? p : P{};
    }
    case Cases::standard_strong:
      return s.strong && s.strong != s.standard
                 ? two("standard", s.standard, "strong " + eps_label(s.strong), s.strong)
                 : P{};
    case Cases::strong_weak:
      return s.weak ? two("strong " + eps_label(s.strong), s.strong, "weak " + eps_label(s.weak),
                          s.weak)
                    : P{};
    case Cases::weak_and_strong:
      return s.weak ? two("weak " + eps_label(s.weak), s.weak, "strong " + eps_label(s.strong),
                          s.strong)
                    : P{};
    case Cases::every: {
      P p;
      for (auto* e : s.all) p.emplace_back(e->name, e);
      return p;
    }
  }
  return {};
}

// A selection's name; the strength series and its ends lie at `strength_dip` (45 for the paper's
// reverse faults, the normal cases' most frequent dip).
std::string selection_name(Cases c, double strength_dip) {
  const std::string dip = "dip " + fmt::general(strength_dip, 6);
  switch (c) {
    case Cases::standard:
      return "standard";
    case Cases::weak:
      return "weakest at " + dip;
    case Cases::strong:
      return "strongest at " + dip;
    case Cases::dip30:
      return "dip 30";
    case Cases::dip80:
      return "dip 80";
    case Cases::dips:
      return "dip series (eps_b 0.05)";
    case Cases::strengths:
      return "strength series (" + dip + ")";
    case Cases::standard_strong:
      return "standard vs strongest";
    case Cases::strong_weak:
      return "strongest vs weakest";
    case Cases::weak_and_strong:
      return "weakest and strongest";
    case Cases::every:
      return "every case";
    case Cases::frames_standard:
      return "standard, stored frames";
    case Cases::frames_strong:
      return "strongest, stored frames";
  }
  return "";
}

std::vector<double> finite(const std::vector<double>& v) {
  std::vector<double> f;
  std::copy_if(v.begin(), v.end(), std::back_inserter(f),
               [](double x) { return std::isfinite(x); });
  return f;
}

// The points of a frames.csv column: the ensemble at each stored frame, by step.
std::vector<Point> frame_points(const std::string& column, const CaseEnsemble& e) {
  const Column<FrameRow>* col = nullptr;
  for (const auto& c : frame_columns())
    if (c.name == column) col = &c;
  if (col == nullptr)
    throw std::logic_error("statement column " + column + " is not a frames column");
  // The paper's frames (figs 4-10) when the runs stored them, not the extra frames at the
  // displacement windows' starts.
  const std::vector<long> paper = paper_frame_steps(e.runs.front().steps);
  const bool have_paper = std::any_of(e.runs.begin(), e.runs.end(), [&](const CaseMeasures& m) {
    return std::any_of(m.frame_measures.begin(), m.frame_measures.end(),
                       [&](const FrameMeasures& f) {
                         return std::find(paper.begin(), paper.end(), f.step) != paper.end();
                       });
  });
  std::map<long, std::vector<double>> by_step;
  std::map<long, std::vector<double>> slips;
  for (const CaseMeasures& m : e.runs)
    for (const FrameMeasures& f : m.frame_measures) {
      if (have_paper && std::find(paper.begin(), paper.end(), f.step) == paper.end()) continue;
      by_step[f.step].push_back(col->number(FrameRow{&m, &f}));
      slips[f.step].push_back(f.slip);
    }
  std::vector<Point> points;
  for (const auto& [step, values] : by_step) {
    const double slip = stats_of(slips[step]).mean;
    points.push_back({"slip " + fmt::general(slip, 3), stats_of(values), finite(values), slip});
  }
  return points;
}

}  // namespace

Study::Study(const std::vector<CaseEnsemble>& cases, dem::Sense of_sense) : sense(of_sense) {
  std::map<double, int> at_dip;
  for (const CaseEnsemble& e : cases)
    if (!e.runs.empty() && e.runs.front().sense == sense) ++at_dip[e.runs.front().dip_deg];
  if (sense == dem::Sense::normal && !at_dip.empty())
    strength_dip = std::max_element(at_dip.begin(), at_dip.end(), [](auto& a, auto& b) {
                     return a.second < b.second;
                   })->first;
  for (const CaseEnsemble& e : cases) {
    if (e.runs.empty() || e.runs.front().sense != sense) continue;
    const CaseMeasures& m = e.runs.front();
    all.push_back(&e);
    if (near(m.dip_deg, strength_dip)) strengths.push_back(&e);
    if (near(m.breaking_strain, 0.05)) dips.push_back(&e);
    if (sense == dem::Sense::reverse && near(m.dip_deg, 45) && near(m.breaking_strain, 0.05))
      standard = &e;
  }
  std::stable_sort(strengths.begin(), strengths.end(), [](auto* a, auto* b) {
    return a->runs.front().breaking_strain < b->runs.front().breaking_strain;
  });
  std::stable_sort(dips.begin(), dips.end(), [](auto* a, auto* b) {
    return a->runs.front().dip_deg < b->runs.front().dip_deg;
  });
  if (strengths.size() >= 2) weak = strengths.front(), strong = strengths.back();
}

const CaseEnsemble* Study::at_dip(double dip) const {
  for (const CaseEnsemble* e : dips)
    if (near(e->runs.front().dip_deg, dip)) return e;
  return nullptr;
}

bool has_cases(const std::vector<CaseEnsemble>& cases, dem::Sense sense) {
  return std::any_of(cases.begin(), cases.end(), [&](const CaseEnsemble& e) {
    return !e.runs.empty() && e.runs.front().sense == sense;
  });
}

bool paper_model(const CaseEnsemble& e) {
  return e.runs.empty() || (e.runs.front().layers == 0 && e.runs.front().growth_rate == 0);
}

std::vector<CaseEnsemble> paper_cases(const std::vector<CaseEnsemble>& cases) {
  std::vector<CaseEnsemble> out;
  std::copy_if(cases.begin(), cases.end(), std::back_inserter(out), paper_model);
  return out;
}

Cases for_sense(const Study& s, Cases c) {
  if (s.sense == dem::Sense::reverse) return c;
  if (c == Cases::standard) return Cases::every;
  if (c == Cases::frames_standard) return Cases::frames_strong;
  if (c == Cases::standard_strong) return Cases::weak_and_strong;
  return c;
}

std::string cases_text(const Study& s, Cases c) {
  return selection_name(for_sense(s, c), s.strength_dip);
}

namespace {
std::vector<double> case_values(const std::string& column, const CaseEnsemble& e) {
  for (const auto& c : table_columns())
    if (c.name == column) {
      std::vector<double> v;
      for (const CaseMeasures& m : e.runs) v.push_back(c.number(m));
      return v;
    }
  throw std::logic_error("statement column " + column + " is not a table column");
}
}  // namespace

verdicts::Stats case_stats(const std::string& column, const CaseEnsemble& e) {
  return stats_of(case_values(column, e));
}

verdicts::Point case_point(std::string label, const std::string& column, const CaseEnsemble& e,
                           bool by_dip) {
  const std::vector<double> v = case_values(column, e);
  const CaseMeasures& m = e.runs.front();
  return {std::move(label), stats_of(v), finite(v), by_dip ? m.dip_deg : m.breaking_strain};
}

std::vector<Point> points_of(const Study& s, const std::string& column, Cases c) {
  std::vector<Point> points;
  const auto selected = select(s, c);
  if (reads_frames(c))
    return selected.empty() ? points : frame_points(column, *selected.front().second);
  for (const auto& [label, e] : selected)
    points.push_back(case_point(label, column, *e, for_sense(s, c) == Cases::dips));
  return points;
}

const CaseEnsemble* layering_reference(const CaseEnsemble& layered,
                                       const std::vector<CaseEnsemble>& cases) {
  const CaseMeasures& l = layered.runs.front();
  for (const CaseEnsemble& h : cases) {
    if (h.runs.empty() || !paper_model(h)) continue;
    const CaseMeasures& m = h.runs.front();
    if (m.sense == l.sense && near(m.dip_deg, l.dip_deg) &&
        std::abs(m.breaking_strain - l.mean_breaking_strain) <=
            kSameMeanStrength * l.mean_breaking_strain)
      return &h;
  }
  return nullptr;
}

}  // namespace tridem::app::study
