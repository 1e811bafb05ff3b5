// The observations built from a run's frames as plain arrays (fit/observations.hpp): pairs of one
// or several frames with their slip fractions, growth discs, a window's start positions (stored,
// derived or interpolated) and traces.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include <fit/defaults.hpp>
#include <fit/observations.hpp>

#include "synthetic.hpp"

using namespace tridem::fit;

namespace {

// Three discs at x = 0, 1, 2; a frame moves them by `shift`.
Eigen::Matrix2Xd initial_discs() {
  Eigen::Matrix2Xd m(2, 3);
  m << 0, 1, 2, 10, 11, 12;
  return m;
}
Eigen::Matrix2Xd shifted(const Eigen::Matrix2Xd& m, double shift) {
  return (m.array() + shift).matrix();
}

}  // namespace

TEST_CASE("observations: one frame's pairs carry no slip fraction", "[fit][observations]") {
  const Eigen::Matrix2Xd initial = initial_discs();
  const Eigen::Matrix2Xd at = shifted(initial, 5);
  const std::vector<Eigen::Index> discs{2, 0};
  const Pairs p = frame_pairs(initial, {{4000, 8.0, &at}}, discs);
  REQUIRE(p.initial.cols() == 2);
  CHECK(p.initial.col(0) == initial.col(2));
  CHECK(p.initial.col(1) == initial.col(0));
  CHECK(p.observed.col(0) == at.col(2));
  CHECK(p.slip_fraction.size() == 0);
  CHECK(p.slip_start_fraction.size() == 0);
}

TEST_CASE("observations: a two-frame fit's pairs carry the frames' slip fractions",
          "[fit][observations]") {
  const Eigen::Matrix2Xd initial = initial_discs();
  const Eigen::Matrix2Xd early = shifted(initial, 1), late = shifted(initial, 3);
  const std::vector<Eigen::Index> discs{0, 1, 2};
  const std::vector<FrameView> frames{{1000, 6.0, &early}, {3000, 24.0, &late}};
  const Pairs p = frame_pairs(initial, frames, discs);
  REQUIRE(p.initial.cols() == 6);  // frame after frame
  REQUIRE(p.slip_fraction.size() == 6);
  for (Eigen::Index k = 0; k < 3; ++k) {
    CHECK(p.initial.col(k) == initial.col(k));
    CHECK(p.initial.col(3 + k) == initial.col(k));
    CHECK(p.observed.col(k) == early.col(k));
    CHECK(p.observed.col(3 + k) == late.col(k));
    CHECK(p.slip_fraction(k) == 0.25);
    CHECK(p.slip_fraction(3 + k) == 1.0);
  }
  // A normal fault's slips are negative: the fractions stay positive.
  const std::vector<FrameView> normal{{1000, -6.0, &early}, {3000, -24.0, &late}};
  CHECK(frame_pairs(initial, normal, discs).slip_fraction(0) == 0.25);
}

TEST_CASE("observations: frame fractions model the history the trishear fold made",
          "[fit][observations]") {
  // Frames of a synthetic fold at slip 10 and 20: with the fractions the truth fits both
  // exactly; read as two frames at the full slip it does not.
  test::Truth truth;
  const tridem::trishear::PointSet beds = test::beds(3, 4.0);
  const Eigen::Matrix2Xd& initial = beds.xy;
  const Eigen::Matrix2Xd half =
      tridem::trishear::forward(truth.params(), 10.0, initial, tridem::trishear::Integration{400});
  const Eigen::Matrix2Xd full =
      tridem::trishear::forward(truth.params(), 20.0, initial, tridem::trishear::Integration{400});
  std::vector<Eigen::Index> discs;
  for (Eigen::Index k = 0; k < initial.cols(); ++k) discs.push_back(k);
  FitProblem problem;
  problem.pairs = frame_pairs(initial, {{1000, 10.0, &half}, {2000, 20.0, &full}}, discs);
  problem.parameters = pairs_defaults(problem.pairs, 45, 1.0);
  problem.validate();
  CHECK(rms_misfit(problem, truth.vector(), 48) < 1e-3);
  problem.pairs.slip_fraction.setOnes();
  CHECK(rms_misfit(problem, truth.vector(), 48) > 0.5);
}

TEST_CASE("observations: frames are checked", "[fit][observations]") {
  const Eigen::Matrix2Xd initial = initial_discs();
  const Eigen::Matrix2Xd at = shifted(initial, 1);
  const Eigen::Matrix2Xd narrow = at.leftCols(2);
  const std::vector<Eigen::Index> discs{0}, outside{3};
  CHECK_THROWS_WITH(frame_pairs(initial, {}, discs), Catch::Contains("frames = none"));
  CHECK_THROWS_WITH(frame_pairs(initial, {{5, 1.0, nullptr}}, discs),
                    Catch::Contains("frame 5 position = none"));
  CHECK_THROWS_WITH(frame_pairs(initial, {{5, 1.0, &narrow}}, discs),
                    Catch::Contains("frame 5 position = 2"));
  CHECK_THROWS_WITH(frame_pairs(initial, {{5, 1.0, &at}}, outside), Catch::Contains("disc = 3"));
  CHECK_THROWS_WITH(frame_pairs(initial, {{5, 1.0, &at}, {6, 0.0, &at}}, discs),
                    Catch::Contains("last frame slip = 0"));
}

TEST_CASE("observations: growth discs join from their bonding at its slip fraction",
          "[fit][observations]") {
  const Eigen::Matrix2Xd initial = initial_discs();
  const Eigen::Matrix2Xd early = shifted(initial, 1), late = shifted(initial, 3);
  const std::vector<FrameView> frames{{1000, 5.0, &early}, {3000, 20.0, &late}};
  const std::vector<Eigen::Index> pre{0};
  // Disc 1 bonded at step 500 (slip 2), disc 2 at step 2000 (slip 12): disc 1 joins both frames,
  // disc 2 the last only.
  const std::vector<BondedDisc> growth{{1, 500, 2.0}, {2, 2000, 12.0}};
  Pairs p = frame_pairs(initial, frames, pre);
  REQUIRE(add_growth_pairs(p, initial, frames, growth) == 3);
  REQUIRE(p.initial.cols() == 5);
  REQUIRE(p.slip_start_fraction.size() == 5);
  const Eigen::VectorXd fraction = p.slip_fraction, start = p.slip_start_fraction;
  CHECK(fraction(0) == 0.25);  // the pre-growth disc at each frame
  CHECK(fraction(1) == 1.0);
  CHECK(start(0) == 0.0);
  CHECK(start(1) == 0.0);
  CHECK(p.observed.col(2) == early.col(1));  // frame 1000: disc 1
  CHECK(fraction(2) == 0.25);
  CHECK(start(2) == 0.1);
  CHECK(p.observed.col(3) == late.col(1));  // frame 3000: disc 1, then disc 2
  CHECK(p.initial.col(4) == initial.col(2));
  CHECK(p.observed.col(4) == late.col(2));
  CHECK(fraction(4) == 1.0);
  CHECK(start(4) == 0.6);

  // One frame: the pre-growth pairs had no fractions and get 1.
  const std::vector<FrameView> one{{3000, 20.0, &late}};
  Pairs q = frame_pairs(initial, one, pre);
  REQUIRE(add_growth_pairs(q, initial, one, growth) == 2);
  CHECK(q.slip_fraction(0) == 1.0);
  CHECK(q.slip_start_fraction(2) == 0.6);

  // None bonded by the frames: nothing changes.
  const std::vector<BondedDisc> later{{2, 5000, 30.0}};
  Pairs r = frame_pairs(initial, one, pre);
  CHECK(add_growth_pairs(r, initial, one, later) == 0);
  CHECK(r.initial.cols() == 1);
  CHECK(r.slip_fraction.size() == 0);
  CHECK(r.slip_start_fraction.size() == 0);
}

TEST_CASE("observations: a window starts at a stored, derived or interpolated state",
          "[fit][observations]") {
  const Eigen::Matrix2Xd initial = initial_discs();
  const std::map<long, Eigen::Matrix2Xd> frames{{1000, shifted(initial, 10)},
                                                {3000, shifted(initial, 30)}};
  std::vector<long> steps, asked;
  for (const auto& [s, f] : frames) steps.push_back(s);
  const StatePositions positions = [&](long step) -> const Eigen::Matrix2Xd& {
    asked.push_back(step);
    const auto it = frames.find(step);
    return it == frames.end() ? initial : it->second;
  };
  const Eigen::Matrix2Xd d = Eigen::Matrix2Xd::Constant(2, 3, 0.5);

  // The frame at a.
  CHECK(window_start_positions(1000, 1500, d, steps, positions) == frames.at(1000));
  CHECK(asked == std::vector<long>{1000});
  // The frame at b minus the displacement.
  asked.clear();
  CHECK(window_start_positions(2500, 3000, d, steps, positions) == frames.at(3000) - d);
  CHECK(asked == std::vector<long>{3000});
  // Between two frames: linear in step (a quarter of the way from 1000 to 3000).
  asked.clear();
  const Eigen::Matrix2Xd between = window_start_positions(1500, 2000, d, steps, positions);
  CHECK((between - shifted(initial, 15)).norm() < 1e-12);
  const std::vector<long> bracketing{1000, 3000};
  std::sort(asked.begin(), asked.end());  // in either order
  CHECK(asked == bracketing);
  // Before the first frame: from the initial positions (step 0).
  const Eigen::Matrix2Xd first = window_start_positions(500, 700, d, steps, positions);
  CHECK((first - shifted(initial, 5)).norm() < 1e-12);
  // After the last frame: the last state.
  CHECK(window_start_positions(4000, 5000, d, steps, positions) == frames.at(3000));

  // The observations take the discs asked for, at the start and with their displacement.
  Eigen::Matrix2Xd disp = d;
  disp.col(2) << 7, 8;
  const std::vector<Eigen::Index> discs{2, 1};
  const VelocityField field = window_observations(1000, 1500, disp, steps, positions, discs);
  REQUIRE(field.position.cols() == 2);
  CHECK(field.position.col(0) == frames.at(1000).col(2));
  CHECK(field.displacement.col(0) == Eigen::Vector2d(7, 8));
  CHECK(field.position.col(1) == frames.at(1000).col(1));
}

TEST_CASE("observations: traces from points, appended by bed", "[fit][observations]") {
  const Traces growth = traces_of({{3, 12.0, 1, 2}, {3, 12.0, 2, 3}, {4, NAN, 0, 1}});
  REQUIRE(growth.xy.cols() == 3);
  CHECK(growth.xy.col(1) == Eigen::Vector2d(2, 3));
  const std::vector<int> growth_beds{3, 3, 4};
  CHECK(growth.bed == growth_beds);
  REQUIRE(growth.deposition_slip.size() == 1);  // bed 4 is pre-growth
  CHECK(growth.deposition_slip.at(3) == 12.0);

  Traces traces = traces_of({{0, NAN, 5, 5}});
  traces.elevation[0] = 2;
  append_traces(traces, growth);
  CHECK(traces.xy.cols() == 4);
  CHECK(traces.xy.col(3) == Eigen::Vector2d(0, 1));
  const std::vector<int> beds{0, 3, 3, 4};
  CHECK(traces.bed == beds);
  CHECK(traces.deposition_slip.at(3) == 12.0);
  CHECK(traces.elevation.at(0) == 2);
  CHECK_THROWS_WITH(append_traces(traces, traces_of({{4, 1.0, 0, 0}})), Catch::Contains("bed = 4"));
}
