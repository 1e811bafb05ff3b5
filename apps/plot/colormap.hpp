#pragma once
// Colour maps of the figures.
#include <algorithm>
#include <array>
#include <cstddef>

#include "plot/page.hpp"

namespace tridem::app::plot {

// Eight stops of matplotlib's viridis (perceptually uniform, colour-blind safe), dark = low.
constexpr std::array<Color, 8> kViridis = {{{0.267, 0.005, 0.329, 1},
                                            {0.275, 0.194, 0.497, 1},
                                            {0.213, 0.359, 0.552, 1},
                                            {0.153, 0.498, 0.558, 1},
                                            {0.122, 0.632, 0.530, 1},
                                            {0.290, 0.762, 0.429, 1},
                                            {0.626, 0.854, 0.224, 1},
                                            {0.993, 0.906, 0.144, 1}}};

inline Color viridis(double t) {
  t = std::clamp(t, 0.0, 1.0) * static_cast<double>(kViridis.size() - 1);
  const auto k = std::min(static_cast<std::size_t>(t), kViridis.size() - 2);
  const double f = t - static_cast<double>(k);
  const Color& a = kViridis[k];
  const Color& b = kViridis[k + 1];
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b), 1};
}

}  // namespace tridem::app::plot
