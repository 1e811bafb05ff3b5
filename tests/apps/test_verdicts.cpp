// The statements' statistics and rules (apps/study/verdicts), fed hand-made numbers whose
// verdicts follow by hand: SE = sd / sqrt(n); a threshold compares mean -+ 2 SE; a pair is
// separated by 2 sqrt(sd_a^2 / n_a + sd_b^2 / n_b).
#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <vector>

#include "study/verdicts/model.hpp"
#include "study/verdicts/rules.hpp"
#include "study/verdicts/stats.hpp"

using namespace tridem::verdicts;

TEST_CASE("verdicts: mean, sample sd and n over the finite values, SE and the 2 SE interval",
          "[verdicts]") {
  const double v[] = {1, 2, NAN, 3};
  const Stats s = stats_of(v);
  CHECK(s.n == 3);
  CHECK(s.mean == 2);
  CHECK(s.sd == 1);  // sqrt(((1-2)^2 + 0 + (3-2)^2) / 2)
  // 2, 4, 4, 4, 5, 5, 7, 9: mean 5, squares summing to 32, sd sqrt(32 / 7).
  const double w[] = {2, 4, 4, 4, 5, 5, 7, 9};
  CHECK(stats_of(w).mean == 5);
  CHECK(stats_of(w).sd == Approx(std::sqrt(32.0 / 7.0)).epsilon(1e-15));
  const double one[] = {5, INFINITY};
  CHECK(stats_of(one).n == 1);
  CHECK(stats_of(one).mean == 5);
  CHECK(std::isnan(stats_of(one).sd));
  CHECK(stats_of(std::span<const double>{}).n == 0);
  CHECK(std::isnan(stats_of(std::span<const double>{}).mean));

  const Stats tight{25.0, 1.0, 4};
  CHECK(standard_error(tight) == 0.5);
  CHECK(two_se_interval(tight).lo == 24);
  CHECK(two_se_interval(tight).hi == 26);
  CHECK(std::isnan(standard_error(Stats{25.0, NAN, 1})));
  CHECK(std::isnan(two_se_interval(Stats{25.0, NAN, 1}).lo));
  CHECK(std::isnan(standard_error(Stats{25.0, 1.0, 1})));  // an sd without n >= 2 is not scatter
}

TEST_CASE("verdicts: the pair margin and separation", "[verdicts]") {
  const Stats a{1, 1, 4}, b{3, 1, 4}, c{2, 1, 4};
  CHECK(pair_margin(a, b) == Approx(std::sqrt(2.0)));  // 2 sqrt(1/4 + 1/4)
  CHECK(pair_margin(Stats{0, 3, 9}, Stats{0, 4, 4}) == Approx(2 * std::sqrt(1 + 4.0)));
  CHECK(separated(a, b) == 1);                 // 3 - 1 = 2 > 1.41
  CHECK(separated(b, a) == -1);                // the mirror
  CHECK(separated(a, c) == 0);                 // 1 < 1.41
  CHECK(separated(a, Stats{9, NAN, 1}) == 0);  // no scatter: no margin
  CHECK(std::isnan(pair_margin(a, Stats{9, NAN, 1})));
  CHECK(separated(a, Stats{NAN, 1, 4}) == 0);
}

TEST_CASE("verdicts: thresholds by two standard errors, n = 1 undetermined", "[verdicts]") {
  const Stats tight{25.0, 1.0, 4};  // 24 ... 26
  CHECK(within(tight, 20, 30) == Verdict::agrees);
  CHECK(within(tight, 25.5, 30) == Verdict::undetermined);  // straddles the band's edge
  CHECK(within(tight, 27.5, 30) == Verdict::differs);
  CHECK(within(tight, 10, 23.5) == Verdict::differs);
  CHECK(above(tight, 23.9) == Verdict::agrees);
  CHECK(above(tight, 24.5) == Verdict::undetermined);
  CHECK(above(tight, 26.1) == Verdict::differs);
  CHECK(below(tight, 26.1) == Verdict::agrees);
  CHECK(below(tight, 25.5) == Verdict::undetermined);
  CHECK(below(tight, 23.9) == Verdict::differs);
  CHECK(above(Stats{25.0, NAN, 1}, 0) == Verdict::undetermined);  // one packing: no scatter
  CHECK(above(Stats{25.0, 0.0, 3}, 24.99) == Verdict::agrees);    // identical packings: no margin
  CHECK(below(Stats{}, 1) == Verdict::undetermined);              // not measured
}

TEST_CASE("verdicts: the trend rule, its unseparated pairs, and highest at the last",
          "[verdicts]") {
  // Margin 2 sqrt(1/4 + 1/4) = 1.41 per pair.
  const std::vector<Stats> rising = {{1, 1, 4}, {3, 1, 4}, {5, 1, 4}};
  CHECK(trend(rising, true) == Verdict::agrees);
  CHECK(trend(rising, false) == Verdict::differs);
  std::vector<int> open;
  const std::vector<Stats> mixed = {{1, 1, 4}, {2, 1, 4}, {5, 1, 4}};  // first pair not separated
  CHECK(trend(mixed, true, &open) == Verdict::agrees);                 // the extremes decide
  CHECK(open == std::vector<int>{0});
  open.clear();
  const std::vector<Stats> flat = {{1, 1, 4}, {5, 1, 4}, {1.5, 1, 4}};
  CHECK(trend(flat, true, &open) == Verdict::undetermined);  // up, down, extremes 0.5 apart
  CHECK(open == std::vector<int>{1});
  CHECK(trend(std::vector<Stats>{{1, NAN, 1}, {9, NAN, 1}}, true) == Verdict::undetermined);
  CHECK(trend(std::vector<Stats>{{1, 1, 4}}, true) == Verdict::undetermined);

  CHECK(highest_last(mixed) == Verdict::agrees);  // 5 exceeds 1 and 2 by more than 1.41
  const std::vector<Stats> middle = {{1, 1, 4}, {5, 1, 4}, {3, 1, 4}};
  CHECK(highest_last(middle) == Verdict::differs);  // 5 exceeds the last (3) by 2
  const std::vector<Stats> close = {{1, 1, 4}, {3, 1, 4}, {3.5, 1, 4}};
  CHECK(highest_last(close) == Verdict::undetermined);  // 3.5 - 3 = 0.5
  CHECK(highest_last(std::vector<Stats>{{1, 1, 4}}) == Verdict::undetermined);
}

TEST_CASE("verdicts: several verdicts combined, every rule kind in the rule table", "[verdicts]") {
  using V = Verdict;
  CHECK(combine(std::vector<V>{}) == V::undetermined);
  CHECK(combine(std::vector<V>{V::agrees, V::agrees}) == V::agrees);
  CHECK(combine(std::vector<V>{V::agrees, V::undetermined}) == V::undetermined);
  CHECK(combine(std::vector<V>{V::undetermined, V::differs, V::agrees}) == V::differs);

  std::set<RuleKind> kinds;
  for (const RuleRow& r : rule_table()) {
    CHECK(kinds.insert(r.kind).second);  // each kind once
    CHECK(&rule_row(r.kind) == &r);
    CHECK(!r.name.empty());
  }
  CHECK(kinds.size() == 6);
  CHECK(rule_row(RuleKind::above).thresholds == 1);
  CHECK(rule_row(RuleKind::within).thresholds == 2);
  CHECK(rule_row(RuleKind::increasing).thresholds == 0);

  // judge: a threshold holds at every point; a trend reports its pairs; no point: undetermined.
  const std::vector<Stats> two = {{25, 1, 4}, {28, 1, 4}};  // 24 ... 26 and 27 ... 29
  CHECK(judge(greater_than(23), two).verdict == V::agrees);
  CHECK(judge(greater_than(25), two).verdict == V::undetermined);
  CHECK(judge(less_than(26.5), two).verdict == V::differs);  // the second lies above
  CHECK(judge(between(20, 30), two).verdict == V::agrees);
  CHECK(judge(kIncreasing, two).verdict == V::agrees);
  CHECK(judge(kDecreasing, two).verdict == V::differs);
  CHECK(judge(kHighestLast, two).verdict == V::agrees);
  CHECK(judge(greater_than(0), std::vector<Stats>{}).verdict == V::undetermined);
  const Judgement j = judge(kIncreasing, std::vector<Stats>{{1, 1, 4}, {2, 1, 4}, {5, 1, 4}});
  CHECK(j.verdict == V::agrees);
  CHECK(j.unseparated == std::vector<int>{0});
}

TEST_CASE("verdicts: a check judged by labels, a statement's verdict and the tally", "[verdicts]") {
  const CheckResult three = judge_check(
      "zone_width", "strength series (dip 45)", kDecreasing, "decreasing",
      {{"eps_b 0.01", {40, 1, 4}}, {"eps_b 0.05", {39, 1, 4}}, {"eps_b 0.1", {20, 1, 4}}});
  CHECK(three.verdict == Verdict::agrees);
  REQUIRE(three.unseparated.size() == 1);
  CHECK(three.unseparated[0].first == "eps_b 0.01");
  CHECK(three.unseparated[0].second == "eps_b 0.05");
  // Over two points the verdict says it all: no pairs listed.
  const CheckResult pair = judge_check("zone_width", "standard vs strongest", kDecreasing, "",
                                       {{"standard", {40, 1, 4}}, {"strong", {39, 1, 4}}});
  CHECK(pair.verdict == Verdict::undetermined);
  CHECK(pair.unseparated.empty());
  const CheckResult missing = judge_check("zone_width", "dip 30", greater_than(0), "", {});
  CHECK(missing.verdict == Verdict::undetermined);

  CHECK(statement_verdict({three, three}) == Verdict::agrees);
  CHECK(statement_verdict({three, pair}) == Verdict::undetermined);
  CHECK(statement_verdict({}) == Verdict::undetermined);

  std::vector<StatementResult> s(5);
  s[0].verdict = s[1].verdict = Verdict::agrees;
  s[2].verdict = Verdict::differs;
  s[3].verdict = Verdict::not_applicable;
  const Tally t = tally(s);
  CHECK(t.agree == 2);
  CHECK(t.differ == 1);
  CHECK(t.undetermined == 1);
  CHECK(t.not_applicable == 1);
  CHECK(t.all == 5);
  CHECK(verdict_text(Verdict::not_applicable) == "not applicable (normal fault)");
  CHECK(verdict_text(Verdict::undetermined) == "undetermined");
}
