#include "study/verdicts/rules.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace tridem::verdicts {

Verdict above(const Stats& s, double t) {
  const Interval i = two_se_interval(s);
  if (std::isnan(i.lo)) return Verdict::undetermined;
  return i.lo > t ? Verdict::agrees : i.hi < t ? Verdict::differs : Verdict::undetermined;
}

Verdict below(const Stats& s, double t) {
  const Interval i = two_se_interval(s);
  if (std::isnan(i.lo)) return Verdict::undetermined;
  return i.hi < t ? Verdict::agrees : i.lo > t ? Verdict::differs : Verdict::undetermined;
}

Verdict within(const Stats& s, double lo, double hi) {
  const Interval i = two_se_interval(s);
  if (std::isnan(i.lo)) return Verdict::undetermined;
  if (i.lo > lo && i.hi < hi) return Verdict::agrees;
  if (i.hi < lo || i.lo > hi) return Verdict::differs;
  return Verdict::undetermined;
}

Verdict trend(std::span<const Stats> points, bool increasing, std::vector<int>* unseparated) {
  if (points.size() < 2) return Verdict::undetermined;
  const int sign = increasing ? 1 : -1;
  bool all_stated = true, all_opposite = true;
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    const int d = sign * separated(points[k], points[k + 1]);
    all_stated = all_stated && d > 0;
    all_opposite = all_opposite && d < 0;
    if (d <= 0 && unseparated) unseparated->push_back(static_cast<int>(k));
  }
  if (all_stated) return Verdict::agrees;
  if (all_opposite) return Verdict::differs;
  const int extremes = sign * separated(points.front(), points.back());
  return extremes > 0 ? Verdict::agrees : extremes < 0 ? Verdict::differs : Verdict::undetermined;
}

Verdict highest_last(std::span<const Stats> points) {
  std::vector<Verdict> vs;
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    const int d = separated(points[k], points.back());
    vs.push_back(d > 0 ? Verdict::agrees : d < 0 ? Verdict::differs : Verdict::undetermined);
  }
  return combine(vs);
}

Verdict combine(std::span<const Verdict> vs) {
  if (vs.empty()) return Verdict::undetermined;
  if (std::any_of(vs.begin(), vs.end(), [](Verdict v) { return v == Verdict::differs; }))
    return Verdict::differs;
  if (std::all_of(vs.begin(), vs.end(), [](Verdict v) { return v == Verdict::agrees; }))
    return Verdict::agrees;
  return Verdict::undetermined;
}

namespace {

// A threshold rule at every point.
template <Verdict (*at_point)(const Rule&, const Stats&)>
Judgement every_point(const Rule& r, std::span<const Stats> points) {
  std::vector<Verdict> vs;
  for (const Stats& s : points) vs.push_back(at_point(r, s));
  return {combine(vs), {}};
}
Verdict above_at(const Rule& r, const Stats& s) {
  return above(s, r.lo);
}
Verdict below_at(const Rule& r, const Stats& s) {
  return below(s, r.hi);
}
Verdict within_at(const Rule& r, const Stats& s) {
  return within(s, r.lo, r.hi);
}
Judgement trend_of(std::span<const Stats> points, bool increasing) {
  Judgement j;
  j.verdict = trend(points, increasing, &j.unseparated);
  return j;
}

constexpr std::array<RuleRow, 6> kRuleTable = {{
    {RuleKind::above, "threshold above", 1, every_point<above_at>},
    {RuleKind::below, "threshold below", 1, every_point<below_at>},
    {RuleKind::within, "threshold within", 2, every_point<within_at>},
    {RuleKind::increasing, "trend, increasing", 0,
     [](const Rule&, std::span<const Stats> p) { return trend_of(p, true); }},
    {RuleKind::decreasing, "trend, decreasing", 0,
     [](const Rule&, std::span<const Stats> p) { return trend_of(p, false); }},
    {RuleKind::highest_last, "highest at the last", 0,
     [](const Rule&, std::span<const Stats> p) {
       return Judgement{highest_last(p), {}};
     }},
}};

}  // namespace

std::span<const RuleRow> rule_table() {
  return kRuleTable;
}

const RuleRow& rule_row(RuleKind kind) {
  for (const RuleRow& r : kRuleTable)
    if (r.kind == kind) return r;
  throw std::logic_error("a rule kind without a row in the rule table");
}

Judgement judge(const Rule& rule, std::span<const Stats> points) {
  if (points.empty()) return {};
  return rule_row(rule.kind).apply(rule, points);
}

}  // namespace tridem::verdicts
