#pragma once
// The `tridem trishear --plot` figure: beds before (thin grey) and after (alternating colours),
// the fault up to its final tip, and the final trishear zone (shaded triangle).
#include <filesystem>
#include <vector>

#include <Eigen/Core>

#include "trishear/trishear.hpp"

namespace tridem::app {

struct TrishearFigure {
  trishear::Params<double> params;  // radians
  double slip = 0;
  bool backward = false;            // input = deformed, output = restored
  Eigen::Matrix2Xd input, output;   // columns = points, in input order
  std::vector<int> bed;             // bed index per point
};

// Draws to `file` (already a temporary name) in the format of `target`'s extension.
void draw_trishear_figure(const TrishearFigure& fig, const std::filesystem::path& file,
                          const std::filesystem::path& target);

}  // namespace tridem::app
