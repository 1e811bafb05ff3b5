#include "study/verdicts/rules.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace tridem::verdicts {

namespace {

int sign_of(double d) {
  return d > 0 ? 1 : d < 0 ? -1 : 0;
}

// A point's test of mean = t; `toward` +1 when the statement wants the mean above t.
Test against(const Stats& s, double t, int toward, int index) {
  Test k;
  k.a = index;
  k.p = one_sample_t(s, t).p;
  k.side = toward * sign_of(s.mean - t);
  return k;
}

Judgement per_point(std::span<const Sample> points, double t, int toward) {
  Judgement j;
  for (std::size_t i = 0; i < points.size(); ++i)
    j.tests.push_back(against(points[i].stats, t, toward, static_cast<int>(i)));
  return j;
}

Judgement within_band(const Rule& r, std::span<const Sample> points) {
  Judgement j;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Stats& s = points[i].stats;
    Test k;
    k.a = static_cast<int>(i);
    if (s.mean > r.lo && s.mean < r.hi) {
      k.side = 1;
      k.p = std::max(one_sample_t(s, r.lo).p, one_sample_t(s, r.hi).p);
    } else if (std::isfinite(s.mean)) {
      k.side = -1;
      k.p = one_sample_t(s, s.mean <= r.lo ? r.lo : r.hi).p;
    }
    j.tests.push_back(k);
  }
  return j;
}

// Welch's test of point a against point b, `toward` +1 when the statement wants b above a.
Test pair_test(std::span<const Sample> points, std::size_t a, std::size_t b, int toward) {
  Test k;
  k.a = static_cast<int>(a), k.b = static_cast<int>(b);
  k.p = welch_t(points[a].stats, points[b].stats).p;
  k.side = toward * sign_of(points[b].stats.mean - points[a].stats.mean);
  return k;
}

Judgement trend_of(std::span<const Sample> points, int toward) {
  Judgement j;
  if (points.size() < 2) return j;
  j.tests.push_back(pair_test(points, 0, points.size() - 1, toward));
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    const Test t = pair_test(points, k, k + 1, toward);
    if (!(t.side > 0 && t.p < kAlpha)) j.unseparated.push_back(static_cast<int>(k));
  }
  return j;
}

Judgement highest_at_last(std::span<const Sample> points) {
  Judgement j;
  for (std::size_t k = 0; k + 1 < points.size(); ++k)
    j.tests.push_back(pair_test(points, k, points.size() - 1, 1));
  return j;
}

Judgement slope_of(const Rule& r, std::span<const Sample> points, int toward) {
  Judgement j;
  std::vector<double> x, y;
  std::vector<std::vector<double>> groups;
  for (const Sample& p : points) {
    const double at = r.log_x ? std::log10(p.x) : p.x;
    groups.emplace_back();
    for (double v : p.values) {
      x.push_back(at), y.push_back(v);
      groups.back().push_back(toward * v);  // JT tests an increasing trend
    }
  }
  j.trend.slope = ols_slope(x, y, 0.95);
  j.trend.jt = jonckheere_terpstra(groups);
  j.trend.jt_p = j.trend.jt.p_increasing;
  Test k;
  k.p = j.trend.slope.p;
  k.side = toward * sign_of(j.trend.slope.slope);
  j.tests.push_back(k);
  return j;
}

constexpr std::array<RuleRow, 9> kRuleTable = {{
    {RuleKind::above, "threshold above", 1,
     [](const Rule& r, std::span<const Sample> p) { return per_point(p, r.lo, 1); }},
    {RuleKind::below, "threshold below", 1,
     [](const Rule& r, std::span<const Sample> p) { return per_point(p, r.hi, -1); }},
    {RuleKind::within, "threshold within", 2, within_band},
    {RuleKind::increasing, "trend, increasing", 0,
     [](const Rule&, std::span<const Sample> p) { return trend_of(p, 1); }},
    {RuleKind::decreasing, "trend, decreasing", 0,
     [](const Rule&, std::span<const Sample> p) { return trend_of(p, -1); }},
    {RuleKind::highest_last, "highest at the last", 0,
     [](const Rule&, std::span<const Sample> p) { return highest_at_last(p); }},
    {RuleKind::at_least, "bound at least", 1,
     [](const Rule& r, std::span<const Sample> p) { return per_point(p, r.lo, 1); }},
    {RuleKind::slope_increasing, "slope, increasing", 0,
     [](const Rule& r, std::span<const Sample> p) { return slope_of(r, p, 1); }},
    {RuleKind::slope_decreasing, "slope, decreasing", 0,
     [](const Rule& r, std::span<const Sample> p) { return slope_of(r, p, -1); }},
}};

bool decides(const Test& t) {
  return t.holm < kAlpha;  // false for NaN
}

}  // namespace

Judgement judge(const Rule& rule, std::span<const Sample> points) {
  if (points.empty()) return {};
  return rule_row(rule.kind).apply(rule, points);
}

Verdict verdict_of(const Rule& rule, std::span<const Test> tests) {
  if (tests.empty()) return Verdict::undetermined;
  if (std::any_of(tests.begin(), tests.end(),
                  [](const Test& t) { return t.side < 0 && decides(t); }))
    return Verdict::differs;
  if (rule.kind == RuleKind::at_least)
    // Consistent with the bound unless shown below it; every point needs a test (n >= 2).
    return std::all_of(tests.begin(), tests.end(), [](const Test& t) { return std::isfinite(t.p); })
               ? Verdict::agrees
               : Verdict::undetermined;
  if (std::all_of(tests.begin(), tests.end(),
                  [](const Test& t) { return t.side > 0 && decides(t); }))
    return Verdict::agrees;
  return Verdict::undetermined;
}

const Test* deciding_test(std::span<const Test> tests) {
  const Test* against = nullptr;
  for (const Test& t : tests)
    if (t.side < 0 && decides(t) && (!against || t.holm < against->holm)) against = &t;
  if (against) return against;
  const Test* weakest = nullptr;
  for (const Test& t : tests) {  // NaN (no test) counts as the weakest
    if (weakest && std::isnan(weakest->holm)) break;
    if (!weakest || std::isnan(t.holm) || t.holm > weakest->holm) weakest = &t;
  }
  return weakest;
}

Verdict combine(std::span<const Verdict> vs) {
  if (vs.empty()) return Verdict::undetermined;
  if (std::any_of(vs.begin(), vs.end(), [](Verdict v) { return v == Verdict::differs; }))
    return Verdict::differs;
  if (std::all_of(vs.begin(), vs.end(), [](Verdict v) { return v == Verdict::agrees; }))
    return Verdict::agrees;
  return Verdict::undetermined;
}

std::span<const RuleRow> rule_table() {
  return kRuleTable;
}

const RuleRow& rule_row(RuleKind kind) {
  for (const RuleRow& r : kRuleTable)
    if (r.kind == kind) return r;
  throw std::logic_error("a rule kind without a row in the rule table");
}

}  // namespace tridem::verdicts
