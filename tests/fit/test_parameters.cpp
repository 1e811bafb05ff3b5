// Parameter sets, scaling and option parsing: bad values give one message naming field, value
// and rule.
#include <catch2/catch.hpp>

#include "synthetic.hpp"

using namespace tridem::fit;
using namespace tridem::fit::test;

TEST_CASE("parameter names round-trip and unknown names are rejected", "[fit][params]") {
  for (int i = 0; i < kParamCount; ++i) {
    const auto p = static_cast<Param>(i);
    CHECK(param_from_name(param_name(p), "--free") == p);
  }
  CHECK_THROWS_WITH(param_from_name("dip", "--free"),
                    Catch::Contains("--free = dip") && Catch::Contains("unknown parameter"));
}

TEST_CASE("scaling maps the bounds to [-1, 1] and back", "[fit][params]") {
  const ParameterSet set = default_set(Truth{});
  const Scaling sc(set);
  Vector phys = set.values();
  phys[kPs] = 5.0;        // upper bound
  phys[kApex] = deg(10);  // lower bound
  const Vector u = sc.to_scaled(phys);
  CHECK(u[kPs] == Approx(1.0));
  CHECK(u[kApex] == Approx(-1.0));
  CHECK(u[kFaultAngle] == 0.0);  // fixed: never moves
  const Vector back = sc.to_physical(u);
  for (int i = 0; i < kParamCount; ++i)
    CHECK(back[static_cast<std::size_t>(i)] == Approx(phys[static_cast<std::size_t>(i)]));
}

TEST_CASE("invalid parameter sets name the parameter, the value and the rule", "[fit][params]") {
  ParameterSet set = default_set(Truth{});
  REQUIRE_NOTHROW(set.validate());

  SECTION("inverted bounds") {
    set.spec[kPs].lower = 3;
    set.spec[kPs].upper = 1;
    set.spec[kPs].value = 2;
    CHECK_THROWS_WITH(set.validate(), Catch::Contains("ps bounds = 3:1") &&
                                          Catch::Contains("lower bound must be below"));
  }
  SECTION("fixed apex out of range, quoted in degrees") {
    set.spec[kApex].free = false;
    set.spec[kApex].value = deg(200);
    CHECK_THROWS_WITH(set.validate(), Catch::Contains("apex = 200") && Catch::Contains("(0, 180)"));
  }
  SECTION("negative p/s bound") {
    set.spec[kPs].lower = -1;
    CHECK_THROWS_WITH(set.validate(),
                      Catch::Contains("ps lower bound = -1") && Catch::Contains(">= 0"));
  }
  SECTION("fixed s not positive") {
    set.spec[kConcentration].value = 0;
    CHECK_THROWS_WITH(set.validate(), Catch::Contains("s = 0") && Catch::Contains("> 0"));
  }
  SECTION("nothing free") {
    for (auto& s : set.spec) s.free = false;
    CHECK_THROWS_WITH(set.validate(), Catch::Contains("at least one parameter must be free"));
  }
}

TEST_CASE("robust loss parsing", "[fit][params]") {
  CHECK(parse_robust_loss("none", "--robust").kind == RobustLoss::Kind::none);
  const RobustLoss l = parse_robust_loss("cauchy:0.5", "--robust");
  CHECK(l.kind == RobustLoss::Kind::cauchy);
  CHECK(l.scale == 0.5);
  CHECK(to_string(l) == "cauchy:0.5");
  CHECK_THROWS_WITH(parse_robust_loss("gauss:1", "--robust"),
                    Catch::Contains("--robust = gauss:1"));
  CHECK_THROWS_WITH(parse_robust_loss("huber", "--robust"), Catch::Contains("needs a scale"));
  CHECK_THROWS_WITH(parse_robust_loss("huber:-2", "--robust"), Catch::Contains("> 0"));
  CHECK_THROWS_WITH(parse_robust_loss("huber:x", "--robust"), Catch::Contains("must be a number"));
}

TEST_CASE("problems with bad data are rejected before any work", "[fit][params]") {
  FitProblem fp;
  fp.parameters = default_set(Truth{});
  fp.mode = Mode::pairs;
  CHECK_THROWS_WITH(fp.validate(), Catch::Contains("need at least one correspondence"));
  fp.pairs.initial = Eigen::Matrix2Xd::Zero(2, 3);
  fp.pairs.observed = Eigen::Matrix2Xd::Zero(2, 2);
  CHECK_THROWS_WITH(fp.validate(), Catch::Contains("must match"));
  fp.mode = Mode::traces;
  fp.traces.xy = Eigen::Matrix2Xd::Zero(2, 2);
  fp.traces.bed = {0, 0};
  CHECK_THROWS_WITH(fp.validate(), Catch::Contains("at least 3 points"));
  fp.traces.elevation[0] = 2.0;
  CHECK_NOTHROW(fp.validate());
  FitOptions opt;
  opt.starts = 0;
  CHECK_THROWS_WITH(opt.validate(), Catch::Contains("starts = 0"));
}
