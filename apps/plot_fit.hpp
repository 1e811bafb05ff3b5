#pragma once
// Figures of a fit (helper "fit"): the observed points with the best-fit trishear model
// overlaid, and the (ps, apex) misfit map. Written atomically; format from the extension.
#include <filesystem>
#include <vector>

#include <Eigen/Core>

#include "fit/fit.hpp"

namespace tridem::app {

// Observed (deformed) points coloured by bed in two alternating colours, the best-fit model of
// the same points drawn per bed as a line (points ordered by initial x), the fitted fault and
// tip. `initial` empty (trace mode) draws the restored beds instead of the forward model.
void plot_fit_overlay(const Eigen::Matrix2Xd& initial, const Eigen::Matrix2Xd& observed,
                      const std::vector<int>& bed, const fit::Vector& best, bool traces,
                      const std::filesystem::path& output);

// rms misfit over (apex [deg] across, ps up), grey scale (dark = low), best fit marked.
void plot_misfit_map(const fit::MisfitMap& map, const fit::Vector& best, const std::filesystem::path& output);

}  // namespace tridem::app
