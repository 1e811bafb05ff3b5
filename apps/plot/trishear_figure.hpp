#pragma once
// The `tridem trishear --plot` figure: beds before (thin grey) and after (alternating colours;
// growth beds in another colour family), the fault up to its final tip, and the final trishear
// zone (shaded triangle).
#include <filesystem>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "trishear/trishear.hpp"

namespace tridem::app {

struct TrishearFigure {
  trishear::Params<double> params;  // radians
  double slip = 0;
  bool backward = false;           // input = deformed, output = restored
  Eigen::Matrix2Xd input, output;  // columns = points, in input order
  std::vector<int> bed;            // bed index per point
  // Beds from this index on are growth beds (input = their flat deposited positions), drawn in
  // greens and oranges apart from the pre-growth blues and reds.
  int first_growth_bed = std::numeric_limits<int>::max();
};

// Draws to `file` (already a temporary name) in the format of `target`'s extension.
void draw_trishear_figure(const TrishearFigure& fig, const std::filesystem::path& file,
                          const std::filesystem::path& target);

}  // namespace tridem::app
