#pragma once
// A traces CSV (bed,x,y) of known truth for the fit CLI tests: five flat beds at y = 2..10 folded
// by trishear (dip 40 deg, apex 50 deg, p/s 1.5, tip at the origin) through a slip of 8.
#include <filesystem>
#include <fstream>
#include <numbers>

#include "trishear/trishear.hpp"

namespace tridem_test {

inline void write_folded_traces(const std::filesystem::path& csv_path) {
  constexpr double rad = std::numbers::pi / 180;
  const tridem::trishear::Params<double> truth{40 * rad, 50 * rad, 1.5, 1.0, 0.0, 0.0};
  const tridem::trishear::PointSet beds =
      tridem::trishear::flat_beds({2, 4, 6, 8, 10}, -40, 40, 1.0);
  const Eigen::Matrix2Xd folded = tridem::trishear::forward(truth, 8.0, beds.xy);
  std::ofstream csv(csv_path);
  csv << "bed,x,y\n";
  csv.precision(17);
  for (Eigen::Index k = 0; k < folded.cols(); ++k)
    csv << beds.bed[k] << ',' << folded(0, k) << ',' << folded(1, k) << '\n';
}

}  // namespace tridem_test
