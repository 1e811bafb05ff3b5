// The study's estimators as data (apps/study/estimators.hpp): the selection a sweep's
// --estimators makes, the frames each rule picks from a measured run, and the estimator tables'
// numbers against hand-computed ones.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "study/estimator_tables.hpp"
#include "study/estimators.hpp"

using namespace tridem::app;
using namespace tridem::app::study;

namespace {

std::vector<std::string> names(const std::vector<Estimator>& list) {
  std::vector<std::string> out;
  for (const Estimator& e : list) out.push_back(e.name);
  return out;
}

// A run with frames at slips 3.3, 8.25, 16.5, 21.45, 26.4 (the paper run's) and a front that
// breaches the cover at the fourth.
CaseMeasures paper_like_run() {
  CaseMeasures m;
  m.final_slip = 26.4;
  const std::vector<long> steps = {132000, 330000, 660000, 858000, 1056000};
  const std::vector<double> slips = {3.3, 8.25, 16.5, 21.45, 26.4};
  for (std::size_t k = 0; k < steps.size(); ++k) {
    FrameMeasures f;
    f.step = steps[k];
    f.slip = slips[k];
    m.frame_measures.push_back(f);
    FrontSample s;
    s.step = steps[k];
    s.bonds = 10;
    s.in_cover = k < 3;
    m.fronts.push_back(s);
  }
  return m;
}

}  // namespace

TEST_CASE("estimators: the selection always holds ls and the study's estimator, each once",
          "[apps][sweep][estimators]") {
  CHECK(names(select_estimators("all", "--estimators")) ==
        std::vector<std::string>{"ls", "robust", "horizons", "ls-every", "ls-early"});
  CHECK(names(select_estimators("horizons", "--estimators")) ==
        std::vector<std::string>{"ls", "robust", "horizons"});
  CHECK(names(select_estimators("ls-early,ls,ls-early", "--estimators")) ==
        std::vector<std::string>{"ls", "robust", "ls-early"});
  CHECK(std::string(kStudyEstimator) == "robust");
  CHECK_THROWS_WITH(select_estimators("ls,bogus", "--estimators"),
                    Catch::Contains("--estimators = bogus") && Catch::Contains("not an estimator"));
  // Every file is distinct: two estimators never write one fit file.
  const std::vector<Estimator>& all = estimators();
  for (std::size_t i = 0; i < all.size(); ++i)
    for (std::size_t j = i + 1; j < all.size(); ++j) CHECK(all[i].file != all[j].file);
}

TEST_CASE("estimators: each frame rule picks its frames from a measured run",
          "[apps][sweep][estimators]") {
  const CaseMeasures m = paper_like_run();
  CHECK(frame_argument(FrameRule::last, m) == "last");
  CHECK(frame_argument(FrameRule::every, m) == "all");
  // The front leaves the cover at the fourth frame: the three before it.
  CHECK(frame_argument(FrameRule::before_breach, m) == "132000,330000,660000");
  // slip <= 26.4 / 3 = 8.8: the first two.
  CHECK(frame_argument(FrameRule::early, m) == "132000,330000");
  CaseMeasures never = m;
  for (FrontSample& s : never.fronts) s.in_cover = true;
  CHECK(frame_argument(FrameRule::before_breach, never) == "all");
}

TEST_CASE("estimator tables: the mean, its t interval and the ambiguous count of one case",
          "[apps][sweep][estimators]") {
  CaseEnsemble c;
  c.name = "breaking_strain=0.05,dip=45";
  c.packings = 3;
  const std::vector<double> ps = {1.0, 2.0, 3.0};
  for (std::size_t k = 0; k < ps.size(); ++k) {
    CaseMeasures m;
    m.packing = static_cast<int>(k) + 1;
    m.breaking_strain = 0.05;
    m.dip_deg = 45;
    EstimatorFit e;
    e.estimator = "robust";
    e.converged = 1;
    e.fit.present = true;
    e.fit.param[tridem::fit::kPs].value = ps[k];
    e.fit.rms = 0.5;
    e.fit.ambiguous = k == 0;
    m.estimates.push_back(e);
    c.runs.push_back(m);
  }
  const std::string csv = estimators_csv({c});
  INFO(csv);
  // mean 2, sd 1, n 3: 2 -+ t_{0.975,2} / sqrt(3) = 2 -+ 4.302653 / 1.732051 = 2 -+ 2.48414.
  CHECK(csv.find("robust,3,3,2,1,3,-0.484138,4.48414,n/a,1,0,0,0.5\n") != std::string::npos);
  // ... no bootstrap (n/a), 1 ambiguous, 0 on a bound, 0 below their landscape, mean rms 0.5;
  // the header names every one of those columns.
  CHECK(csv.rfind("case,breaking_strain,dip_deg,estimator,packings,fitted,ps_mean,ps_sd,ps_n,"
                  "ps_ci95_lo,ps_ci95_hi,bootstrap_ps_width95_median,ambiguous,ps_on_bound,"
                  "landscape_below_fit,rms_mean\n",
                  0) == 0);
}
