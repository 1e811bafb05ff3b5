#pragma once
// `tridem trishear`'s options and model without its files: the CLI (commands/trishear.cpp) and the
// Python module (apps/python) validate and compute through these, so both take the same keywords
// and defaults and give the same messages ("--dip = 100: must lie in (0, 90] degrees").
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dem/params.hpp"
#include "trishear/beds.hpp"
#include "trishear/params.hpp"

namespace tridem::app {

struct TrishearOptions {
  double dip_deg = 0, ps = 0, apex_deg = 0, slip = 0, s = 1;
  std::vector<double> tip = {0.0, 0.0};
  int increments = trishear::Integration{}.increments;
  std::string points;
  std::vector<double> beds;
  std::vector<double> x_range = {-50.0, 50.0};
  double dx = 1.0;
  bool backward = false;
  std::string output;
  std::string plot;
  std::optional<dem::Sense> sense;  // --sense: --slip is the magnitude, the sense its sign
  std::string growth_beds;          // --growth-beds S1:Y1,S2:Y2,... (deposition slip:level)
  std::optional<double> growth_rate, growth_every;  // --growth-rate R --growth-every DS
  [[nodiscard]] bool growth() const { return !growth_beds.empty() || growth_rate || growth_every; }
};

// The pre-growth points and the growth strata (empty without --growth-*), in output order.
struct TrishearModel {
  trishear::PointSet in;          // pre-growth input points
  Eigen::Matrix2Xd out;           // ... moved
  trishear::GrowthStrata growth;  // growth beds: deposited and deformed positions
  int first_growth_bed = 0;       // the bed number of the first growth bed
};

// The flags' parameters: --sense applied to o.slip (its sign), then every flag checked. Throws
// InputError naming the flag.
trishear::Params<double> trishear_params(TrishearOptions& o);

// The model of `o` (after trishear_params): the points of --points or --beds, or `given` (points
// from memory, field name "points"), moved forward (or backward) and the growth beds of --growth-*.
TrishearModel trishear_model(const TrishearOptions& o, const trishear::Params<double>& params,
                             const trishear::PointSet* given = nullptr);

}  // namespace tridem::app
