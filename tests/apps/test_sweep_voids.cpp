// The study's cavities, overhangs and scarps (apps/study: measure_run's voids of the last frame,
// the table.csv columns, table.md's "Overhangs and scarps" counts and t intervals).
#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "study/ensemble.hpp"
#include "study/measure.hpp"
#include "study/tables.hpp"

using tridem::app::study::CaseEnsemble;
using tridem::app::study::CaseMeasures;

namespace {

// Touching discs of radius 1 in 10 hexagonal rows over [0, 40]; rows 4-6 without the discs whose
// centres lie in [14, 26] when `cavity`.
Eigen::Matrix2Xd layer(bool cavity) {
  std::vector<Eigen::Vector2d> c;
  for (int k = 0; k < 10; ++k)
    for (double x = 1.0 + (k % 2); x + 1.0 <= 40.0 + 1e-9; x += 2.0)
      if (!(cavity && k >= 4 && k <= 6 && x >= 14.0 && x <= 26.0))
        c.emplace_back(x, 1.0 + k * std::sqrt(3.0));
  Eigen::Matrix2Xd p(2, static_cast<Eigen::Index>(c.size()));
  for (std::size_t k = 0; k < c.size(); ++k) p.col(static_cast<Eigen::Index>(k)) = c[k];
  return p;
}

std::string field(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  std::vector<std::string> h, r;
  std::stringstream hs(header), rs(row);
  for (std::string x; std::getline(hs, x, ',');) h.push_back(x);
  for (std::string x; std::getline(rs, x, ',');) r.push_back(x);
  for (std::size_t k = 0; k < h.size() && k < r.size(); ++k)
    if (h[k] == name) return r[k];
  return "no column " + name;
}

}  // namespace

TEST_CASE("study voids: the last frame's cavity is an overhang, the first frame's layer is not",
          "[sweep][measures][voids]") {
  tridem::app::RunData run;
  run.width = 40;
  run.fault_dip_deg = 45;
  run.tip_x = 20;
  const Eigen::Matrix2Xd flat = layer(false), holed = layer(true);
  run.radius = Eigen::VectorXd::Ones(flat.cols());
  run.initial_position = flat;
  // The cavity's frame: the removed discs at NaN (as growth discs not yet deposited).
  Eigen::Matrix2Xd last = Eigen::Matrix2Xd::Constant(2, flat.cols(), NAN);
  last.leftCols(holed.cols()) = holed;
  run.frames[100].position = flat;
  run.frames[200].position = last;
  const CaseMeasures m = tridem::app::study::measure_run(run, tridem::app::study::MeasureOptions{});
  CHECK(m.voids.lines > 0);
  CHECK(m.voids.overhang());
  CHECK(m.voids.overhang_width == Approx(12.0).margin(2.0));
  CHECK(m.voids.max_void_height >= 4 * std::sqrt(3.0) - 2 - 1e-9);
}

TEST_CASE("study voids: table.csv columns and table.md's counts and t intervals per case",
          "[sweep][ensemble][voids]") {
  CaseMeasures a, b;
  a.name = b.name = "c";
  a.voids.lines = b.voids.lines = 100;
  a.voids.overhang_lines = 40;
  a.voids.overhang_width = 2.0, b.voids.overhang_width = 0.0;
  a.voids.max_void_height = 4.0, b.voids.max_void_height = 2.0;
  a.voids.scarp_dip_deg = 50.0, b.voids.scarp_dip_deg = 10.0;
  const std::vector<CaseEnsemble> cases = {CaseEnsemble{"c", 2, {a, b}}};
  const std::string csv = tridem::app::study::table_csv(cases);
  CHECK(field(csv, "overhang") == "0.5");
  CHECK(field(csv, "overhang_n") == "2");
  CHECK(field(csv, "overhang_width") == "1");
  CHECK(field(csv, "max_void_height") == "3");
  CHECK(field(csv, "scarp_dip_deg") == "30");
  // A run without a frame (no line measured) is not counted as a run without an overhang.
  CaseMeasures none;
  none.name = "c";
  const std::string md = tridem::app::study::table_markdown({CaseEnsemble{"c", 3, {a, b, none}}});
  // mean 3, sd sqrt 2, n 2: t_{0.975, 1} = 12.706, half-width 12.706 sqrt(2) / sqrt(2).
  CHECK(md.find("| c | 1 of 2 | 2.0 | 3.00 [-9.71, 15.71] (2) | 30.0 [-224.1, 284.1] (2) |") !=
        std::string::npos);
}
