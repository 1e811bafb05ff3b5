// The statements' rules (apps/study/verdicts), fed hand-made numbers whose verdicts follow by
// hand: SE = sd / sqrt(n); a threshold's t test T = (mean - t) / SE with n - 1 df against the
// table's t_{0.975,3} = 3.182446; Welch's T = diff / sqrt(sd_a^2/n_a + sd_b^2/n_b), here with
// equal sd and n (df 2 (n - 1) = 6, t_{0.975,6} = 2.446912); Holm over the family.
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
  CHECK(std::isnan(standard_error(Stats{25.0, NAN, 1})));
  CHECK(std::isnan(standard_error(Stats{25.0, 1.0, 1})));  // an sd without n >= 2 is not scatter
}

namespace {

std::vector<Sample> samples(const std::vector<Stats>& stats) {
  std::vector<Sample> out;
  for (const Stats& s : stats) out.push_back({s, {}, NAN});
  return out;
}

// A rule alone in its family (Holm p = raw p).
Verdict alone(const Rule& r, const std::vector<Stats>& stats) {
  Judgement j = judge(r, samples(stats));
  for (Test& t : j.tests) t.holm = t.p;
  return verdict_of(r, j.tests);
}

}  // namespace

TEST_CASE("verdicts: threshold rules by the one-sample t test (n - 1 df)", "[verdicts]") {
  const std::vector<Stats> tight = {{25.0, 1.0, 4}};         // SE 0.5, df 3: decides beyond 1.59
  CHECK(alone(greater_than(23), tight) == Verdict::agrees);  // T = 4
  CHECK(alone(greater_than(24), tight) == Verdict::undetermined);  // T = 2 < 3.18
  CHECK(alone(greater_than(27), tight) == Verdict::differs);       // T = -4
  CHECK(alone(less_than(27), tight) == Verdict::agrees);
  CHECK(alone(less_than(23), tight) == Verdict::differs);
  CHECK(alone(between(20, 30), tight) == Verdict::agrees);        // T = 10 and -10
  CHECK(alone(between(24, 30), tight) == Verdict::undetermined);  // T = 2 against 24
  CHECK(alone(between(27, 30), tight) == Verdict::differs);       // below 27 by T = -4
  CHECK(alone(between(10, 23), tight) == Verdict::differs);
  // The 2 SE rule called T = 2.2 (n 4) a decision; with 3 df it is not.
  CHECK(alone(greater_than(25 - 2.2 * 0.5), tight) == Verdict::undetermined);
  CHECK(alone(greater_than(25 - 3.2 * 0.5), tight) == Verdict::agrees);
  CHECK(alone(greater_than(0), {{25.0, NAN, 1}}) == Verdict::undetermined);  // one packing
  CHECK(alone(greater_than(24.99), {{25.0, 0.0, 3}}) == Verdict::agrees);    // identical packings
  CHECK(alone(less_than(1), {Stats{}}) == Verdict::undetermined);            // not measured
  CHECK(alone(greater_than(0), {}) == Verdict::undetermined);
  // Every point must agree; one differing point makes the check differ.
  CHECK(alone(greater_than(23), {{25, 1, 4}, {28, 1, 4}}) == Verdict::agrees);
  CHECK(alone(less_than(26.5), {{24, 0.1, 4}, {29, 1, 4}}) == Verdict::differs);  // T = 5
}

TEST_CASE("verdicts: a bound (p/s >= 1) is consistent unless shown below", "[verdicts]") {
  // n = 2 at 0.55 +- 0.155: T = -4.1 with 1 df, p = 2 (1/2 - atan(4.1) / pi) = 0.152: consistent.
  const Judgement j = judge(at_least(1), samples({{0.55, 0.155, 2}}));
  REQUIRE(j.tests.size() == 1);
  const double t = 0.45 / (0.155 / std::sqrt(2.0));
  CHECK(j.tests[0].p == Approx(2 * (0.5 - std::atan(t) / std::acos(-1.0))).epsilon(1e-9));
  CHECK(j.tests[0].side == -1);
  CHECK(alone(at_least(1), {{0.55, 0.155, 2}}) == Verdict::agrees);
  CHECK(alone(at_least(1), {{0.5, 0.1, 5}}) == Verdict::differs);  // T = -11.2, 4 df
  CHECK(alone(at_least(1), {{1.5, 1, 5}, {0.9, 0.5, 5}}) == Verdict::agrees);
  CHECK(alone(at_least(1), {{1.5, NAN, 1}}) == Verdict::undetermined);
}

TEST_CASE("verdicts: trends by Welch's test, unseparated pairs, highest at the last",
          "[verdicts]") {
  // Welch between {m, 1, 4} points: SE of the difference sqrt(1/2), df 6.
  const std::vector<Stats> rising = {{1, 1, 4}, {3, 1, 4}, {5, 1, 4}};
  CHECK(alone(kIncreasing, rising) == Verdict::agrees);  // 4 / 0.707 = 5.7
  CHECK(alone(kDecreasing, rising) == Verdict::differs);
  const Judgement r = judge(kIncreasing, samples(rising));
  CHECK(r.unseparated.empty());  // each neighbour: T = 2.83 > 2.447
  const std::vector<Stats> mixed = {{1, 1, 4}, {2, 1, 4}, {5, 1, 4}};
  const Judgement m = judge(kIncreasing, samples(mixed));
  CHECK(m.unseparated == std::vector<int>{0});          // T = 1.41
  CHECK(alone(kIncreasing, mixed) == Verdict::agrees);  // first vs last decides
  const std::vector<Stats> flat = {{1, 1, 4}, {5, 1, 4}, {1.5, 1, 4}};
  CHECK(alone(kIncreasing, flat) == Verdict::undetermined);  // first vs last: T = 0.71
  CHECK(judge(kIncreasing, samples(flat)).unseparated == std::vector<int>{1});
  CHECK(alone(kIncreasing, {{1, NAN, 1}, {9, NAN, 1}}) == Verdict::undetermined);
  CHECK(alone(kIncreasing, {{1, 1, 4}}) == Verdict::undetermined);

  CHECK(alone(kHighestLast, mixed) == Verdict::agrees);  // 5 vs 1 (T 5.7) and vs 2 (T 4.2)
  // 5 exceeds the last (3): T = -2.83, beyond 2.447 (raw p 0.03).
  CHECK(alone(kHighestLast, {{1, 1, 4}, {5, 1, 4}, {3, 1, 4}}) == Verdict::differs);
  CHECK(alone(kHighestLast, {{1, 1, 4}, {3, 1, 4}, {3.5, 1, 4}}) == Verdict::undetermined);
}

TEST_CASE("verdicts: the slope rule over every packing against log10 x", "[verdicts]") {
  // x = 0.01, 0.1, 1 (log10 -2, -1, 0), two packings each at mean -1, 0, 1 +- 0.5: slope 1,
  // SSE = 6 x 0.25, Sxx = 4: se = sqrt(1.5 / 4 / 4), T = 3.27 with 4 df (t_{0.975,4} = 2.776).
  std::vector<Sample> p = {{{}, {-1.5, -0.5}, 0.01}, {{}, {-0.5, 0.5}, 0.1}, {{}, {0.5, 1.5}, 1}};
  for (Sample& s : p) s.stats = stats_of(s.values);
  const Judgement j = judge(slope(true, true), p);
  CHECK(j.trend.slope.slope == Approx(1).epsilon(1e-12));
  CHECK(j.trend.slope.se == Approx(std::sqrt(1.5 / 16)).epsilon(1e-12));
  CHECK(j.trend.slope.lo == Approx(1 - 2.776445 * std::sqrt(1.5 / 16)).margin(1e-6));
  REQUIRE(j.tests.size() == 1);
  CHECK(j.tests[0].side == 1);
  CHECK(j.tests[0].p < 0.05);
  CHECK(j.trend.jt_p < 0.05);
  CHECK(judge(slope(false, true), p).tests[0].side == -1);
  Judgement d = judge(slope(false, true), p);
  for (Test& t : d.tests) t.holm = t.p;
  CHECK(verdict_of(slope(false, true), d.tests) == Verdict::differs);
}

TEST_CASE("verdicts: combine, the rule table, Holm across the family", "[verdicts]") {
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
  CHECK(kinds.size() == 9);
  CHECK(rule_row(RuleKind::above).thresholds == 1);
  CHECK(rule_row(RuleKind::within).thresholds == 2);
  CHECK(rule_row(RuleKind::at_least).thresholds == 1);
  CHECK(rule_row(RuleKind::increasing).thresholds == 0);

  // 25 +- 1 (4) against 25 - 3.5 x 0.5: T = 3.5 with 3 df, p from the df-3 closed form
  // F(t) = 1/2 + (u / (1 + u^2) + atan u) / pi, u = t / sqrt 3: 0.0394. Alone it agrees; two such
  // checks in one family: Holm doubles the smaller p (0.079), both undetermined.
  const CheckResult c =
      judge_check("x", "standard", greater_than(25 - 3.5 * 0.5), "", {{"standard", {25, 1, 4}}});
  REQUIRE(c.tests.size() == 1);
  const double u = 3.5 / std::sqrt(3.0);
  CHECK(c.tests[0].p ==
        Approx(2 * (0.5 - (u / (1 + u * u) + std::atan(u)) / std::acos(-1.0))).epsilon(1e-9));
  StatementResult one;
  one.checks = {c};
  adjust_family({&one});
  CHECK(one.verdict == V::agrees);
  CHECK(one.checks[0].p_holm == Approx(one.checks[0].p));
  StatementResult a, b;
  a.checks = {c}, b.checks = {c};
  adjust_family({&a, &b});
  CHECK(a.checks[0].p_holm == Approx(2 * a.checks[0].p));
  CHECK(a.verdict == V::undetermined);
  CHECK(b.verdict == V::undetermined);
  StatementResult na;
  na.verdict = V::not_applicable;
  adjust_family({&na});
  CHECK(na.verdict == V::not_applicable);
}

TEST_CASE("verdicts: a check judged by labels, a statement's verdict and the tally", "[verdicts]") {
  CheckResult three = judge_check(
      "zone_width", "strength series (dip 45)", kDecreasing, "decreasing",
      {{"eps_b 0.01", {40, 1, 4}}, {"eps_b 0.05", {39, 1, 4}}, {"eps_b 0.1", {20, 1, 4}}});
  REQUIRE(three.unseparated.size() == 1);
  CHECK(three.unseparated[0].first == "eps_b 0.01");
  CHECK(three.unseparated[0].second == "eps_b 0.05");
  // Over two points the verdict says it all: no pairs listed.
  CheckResult pair = judge_check("zone_width", "standard vs strongest", kDecreasing, "",
                                 {{"standard", {40, 1, 4}}, {"strong", {39, 1, 4}}});
  CHECK(pair.unseparated.empty());
  StatementResult s3, sp, sm;
  s3.checks = {three};
  sp.checks = {pair};
  sm.checks = {judge_check("zone_width", "dip 30", greater_than(0), "", {})};
  adjust_family({&s3, &sp, &sm});  // Welch 40 vs 20: T = 28, p ~ 1e-7: decides after Holm
  CHECK(s3.checks[0].verdict == Verdict::agrees);
  CHECK(sp.checks[0].verdict == Verdict::undetermined);
  CHECK(sm.checks[0].verdict == Verdict::undetermined);
  CHECK(std::isnan(sm.checks[0].p));

  CHECK(statement_verdict({s3.checks[0], s3.checks[0]}) == Verdict::agrees);
  CHECK(statement_verdict({s3.checks[0], sp.checks[0]}) == Verdict::undetermined);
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
