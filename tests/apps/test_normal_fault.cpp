// Normal faults through the interfaces (issue 13, part 3): `--sense` of simulate, sweep and
// trishear, the run file's sense attribute, the resume refusal, the fit of a normal run (slip < 0),
// the sense column of the study tables and the statements of normal-fault cases.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "io/hdf5.hpp"
#include "io/run_file.hpp"
#include "simulate_test_util.hpp"
#include "study/ensemble.hpp"
#include "study/statements.hpp"
#include "study/tables.hpp"

namespace fs = std::filesystem;
using namespace tridem_test;
using tridem::app::RunData;

namespace {

// The small model of test_simulate.cpp (300 discs, 4000 steps, 2 units of slip), quiet.
std::string quiet_run() {
  return small_run() + " -q";
}

}  // namespace

TEST_CASE("simulate and sweep sense: anything but reverse or normal is exit 2 with the rule",
          "[apps][normal][input]") {
  TempDir dir("sense-input");
  const Result cli = run_tridem(dir.path, quiet_run() + " --sense up -o run.h5");
  CHECK(cli.status == 2);
  CHECK(cli.err.find("sense = up: must be reverse or normal") != std::string::npos);
  const fs::path conf = dir.path / "bad.toml";
  std::ofstream(conf) << "sense = \"sideways\"\n";
  const Result toml = run_tridem(dir.path, quiet_run() + " --config bad.toml -o run.h5");
  CHECK(toml.status == 2);
  CHECK(toml.err.find("bad.toml:1:9: sense = \"sideways\": must be reverse or normal") !=
        std::string::npos);
  const Result number = run_tridem(dir.path, quiet_run() + " --sense 1 -o run.h5");
  CHECK(number.status == 2);
  CHECK(number.err.find("sense = 1: must be reverse or normal") != std::string::npos);
  const Result sweep =
      run_tridem(dir.path, "sweep --dip 60 --sense reverse,downward --no-fit -q -o sw");
  CHECK(sweep.status == 2);
  CHECK(sweep.err.find("must be reverse or normal") != std::string::npos);
  CHECK_FALSE(fs::exists(dir.path / "run.h5"));
}

TEST_CASE("a normal run file: attribute sense, slips < 0, the resolved config says so",
          "[apps][normal][run_file]") {
  TempDir dir("sense-run");
  REQUIRE(run_tridem(dir.path, quiet_run() + " --sense normal -o normal.h5").status == 0);
  REQUIRE(run_tridem(dir.path, quiet_run() + " -o reverse.h5").status == 0);
  const RunData normal = tridem::app::read_run_file(dir.path / "normal.h5");
  const RunData reverse = tridem::app::read_run_file(dir.path / "reverse.h5");
  CHECK(normal.sense == tridem::dem::Sense::normal);
  CHECK(reverse.sense == tridem::dem::Sense::reverse);
  CHECK(normal.slip_per_step == reverse.slip_per_step);  // the magnitude; the sense gives the sign
  CHECK(normal.frames.at(3000).slip == Approx(-1.5));
  CHECK(reverse.frames.at(3000).slip == Approx(1.5));
  CHECK(normal.tip.slip.back() == Approx(-2.0));
  CHECK(tridem::app::slip_between(normal, 1000, 3000) == Approx(-1.0));
  CHECK(normal.config.find("sense = \"normal\"\n") != std::string::npos);
  // A reverse run's file is as before the sense existed: no attribute, no config line.
  CHECK(reverse.config.find("sense") == std::string::npos);
  const tridem::app::h5::File rf((dir.path / "reverse.h5").string(),
                                 tridem::app::h5::File::Mode::read);
  CHECK_FALSE(rf.has_attr("sense"));
  const tridem::app::h5::File nf((dir.path / "normal.h5").string(),
                                 tridem::app::h5::File::Mode::read);
  CHECK(nf.attr_string("sense") == "normal");
  // The written image reads back the same sense.
  tridem::app::write_run_file(dir.path / "copy.h5", normal);
  CHECK(tridem::app::read_run_file(dir.path / "copy.h5").sense == tridem::dem::Sense::normal);
}

TEST_CASE("resume refuses a checkpoint of the other sense", "[apps][normal][resume]") {
  TempDir dir("sense-resume");
  const std::string args = quiet_run() + " --checkpoint-every 1000 -o run.h5";
  REQUIRE(run_tridem(dir.path, args + " --sense normal --stop-after 2000").status == 0);
  const Result as_reverse = run_tridem(dir.path, args + " --resume");
  CHECK(as_reverse.status == 2);
  CHECK(as_reverse.err.find("--resume = run.h5.ckpt: checkpoint of a normal-fault run: resume "
                            "needs --sense normal") != std::string::npos);
  CHECK_FALSE(fs::exists(dir.path / "run.h5"));
  REQUIRE(run_tridem(dir.path, args + " --sense normal --resume").status == 0);
  CHECK(tridem::app::read_run_file(dir.path / "run.h5").frames.rbegin()->second.slip ==
        Approx(-2.0));
  // And the other way round.
  fs::remove(dir.path / "run.h5");
  REQUIRE(run_tridem(dir.path, args + " --stop-after 2000").status == 0);
  const Result as_normal = run_tridem(dir.path, args + " --sense normal --resume");
  CHECK(as_normal.status == 2);
  CHECK(as_normal.err.find("checkpoint of a reverse-fault run: resume needs --sense reverse") !=
        std::string::npos);
}

TEST_CASE("a normal run is fitted with slip < 0", "[apps][normal][fit]") {
  TempDir dir("sense-fit");
  REQUIRE(run_tridem(dir.path, quiet_run() + " --sense normal --dip 60 -o run.h5").status == 0);
  const Result r = run_tridem(dir.path, "fit run.h5 --frame all --json --no-store -o fit.json");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const nlohmann::json j = nlohmann::json::parse(slurp(dir.path / "fit.json"));
  // The slip's bounds are those of the run's sense: [1.5, 0.5] x the last frame's slip (-2).
  CHECK(j["slip"].get<double>() < 0);
  CHECK(j["slip"].get<double>() >= -3.0);
  CHECK(j["slip"].get<double>() <= -1.0);
  const Result v =
      run_tridem(dir.path, "fit run.h5 --velocity 500_2500 --json --no-store -o vel.json");
  INFO(v.err);
  REQUIRE(v.status == 0);
  CHECK(nlohmann::json::parse(slurp(dir.path / "vel.json"))["slip"].get<double>() == Approx(-1.0));
}

TEST_CASE("trishear --sense: the slip's magnitude, signed by the sense",
          "[apps][normal][trishear]") {
  TempDir dir("sense-trishear");
  const std::string fold =
      "trishear --dip 60 --ps 1.5 --apex 60 --beds 2,4 --x-range -20,20 --dx 2 ";
  REQUIRE(run_tridem(dir.path, fold + "--slip 10 --sense normal -o a.csv").status == 0);
  REQUIRE(run_tridem(dir.path, fold + "--slip -10 -o b.csv").status == 0);
  REQUIRE(run_tridem(dir.path, fold + "--slip 10 --sense reverse -o c.csv").status == 0);
  REQUIRE(run_tridem(dir.path, fold + "--slip 10 -o d.csv").status == 0);
  CHECK(slurp(dir.path / "a.csv") == slurp(dir.path / "b.csv"));
  CHECK(slurp(dir.path / "c.csv") == slurp(dir.path / "d.csv"));
  CHECK(slurp(dir.path / "a.csv") != slurp(dir.path / "c.csv"));
  const Result negative = run_tridem(dir.path, fold + "--slip -10 --sense normal -o e.csv");
  CHECK(negative.status == 2);
  CHECK(negative.err.find("--slip = -10: with --sense, give the slip's magnitude") !=
        std::string::npos);
  const Result bad = run_tridem(dir.path, fold + "--slip 10 --sense up -o e.csv");
  CHECK(bad.status == 2);
  CHECK(bad.err.find("--sense = up: must be reverse or normal") != std::string::npos);
  CHECK_FALSE(fs::exists(dir.path / "e.csv"));
}

TEST_CASE("study tables: a sense column with normal cases, and the statements of normal faults",
          "[apps][normal][sweep]") {
  using namespace tridem::app::study;
  auto ensemble = [](const std::string& name, double eps, tridem::dem::Sense sense, double width,
                     double dip) {
    CaseEnsemble e{name, 3, {}};
    for (int k = 0; k < 3; ++k) {
      CaseMeasures m;
      m.name = name;
      m.packing = k + 1;
      m.breaking_strain = eps;
      m.dip_deg = 60;
      m.sense = sense;
      m.zone_width = width + k;
      m.forelimb_dip_deg = dip + k;
      e.runs.push_back(m);
    }
    return e;
  };
  const std::vector<CaseEnsemble> reverse = {
      ensemble("breaking_strain=0.05,dip=60", 0.05, tridem::dem::Sense::reverse, 30, 30)};
  std::vector<CaseEnsemble> normal = {
      ensemble("breaking_strain=0.01", 0.01, tridem::dem::Sense::normal, 90, 10),
      ensemble("breaking_strain=0.1", 0.1, tridem::dem::Sense::normal, 20, 40)};
  // A study of reverse faults keeps its columns; normal cases add `sense` after dip_deg.
  CHECK(table_csv(reverse).find(",sense,") == std::string::npos);
  CHECK(packings_csv(reverse).find(",sense,") == std::string::npos);
  CHECK(table_csv(normal).rfind("case,breaking_strain,dip_deg,sense,particles,", 0) == 0);
  CHECK(table_csv(normal).find("\nbreaking_strain=0.01,0.01,60,normal,") != std::string::npos);
  CHECK(packings_csv(normal).rfind("case,packing,seed,breaking_strain,dip_deg,sense,", 0) == 0);
  CHECK(packings_csv(normal).find("\nbreaking_strain=0.1,2,0,0.1,60,normal,") != std::string::npos);

  // Statements: contractional ones are not applicable, the others read the normal cases (the
  // strength series at their dip, 60).
  const std::string md = statements_markdown(normal);
  CHECK(md.rfind("# The paper's statements against this study: normal faults\n", 0) == 0);
  auto row = [&](const std::string& text, const std::string& id) {
    const auto at = text.find("\n| " + id + " | ");
    REQUIRE(at != std::string::npos);
    return text.substr(at + 1, text.find('\n', at + 1) - at - 1);
  };
  for (const char* id : {"S4", "S6", "S7", "S8", "S11", "S13", "S14", "S25", "S29"})
    CHECK(row(md, id).find("| not applicable (normal fault) |") != std::string::npos);
  CHECK(row(md, "S15").find("strength series (dip 60)") != std::string::npos);
  CHECK(row(md, "S15").find("| agrees |") != std::string::npos);  // weaker: broader
  CHECK(row(md, "S16").find("| agrees |") != std::string::npos);  // weaker: shallower
  CHECK(md.find("9 not applicable of 40 statements") != std::string::npos);
  const std::string csv = statements_csv(normal);
  CHECK(csv.find(
            "\nS4,not applicable (normal fault),,,normal faults: every case,,,n/a,n/a,n/a,0,,\n") !=
        std::string::npos);
  CHECK(csv.find("\nS15,agrees,1,zone_width,normal faults: strength series (dip 60),") !=
        std::string::npos);
  // A normal window's slip increment is < 0; the velocity fit's rms is scaled by its magnitude.
  VelocityWindowFit window;
  window.fit.rms = 0.1;
  window.slip_increment = -2.0;
  CHECK(window.rms_norm() == Approx(0.05));
  // A reverse-only study: no normal section; a mixed one: the reverse table first, then the normal
  // one.
  CHECK(statements_markdown(reverse).find("Normal-fault") == std::string::npos);
  normal.push_back(reverse.front());
  const std::string mixed = statements_markdown(normal);
  CHECK(mixed.rfind("# The paper's statements against this study\n", 0) == 0);
  CHECK(mixed.find("\n## Normal-fault cases\n") != std::string::npos);
}
