#include "fit/defaults.hpp"

#include <algorithm>
#include <cmath>

#include "trishear/angles.hpp"

namespace tridem::fit {
namespace {

using trishear::radians_from_degrees;

struct Extent {
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
};
Extent extent_of(const Eigen::Matrix2Xd& xy) {
  return {xy.row(0).minCoeff(), xy.row(0).maxCoeff(), xy.row(1).minCoeff(), xy.row(1).maxCoeff()};
}

void set_spec(ParameterSet& set, Param p, double value, double lower, double upper) {
  set.spec[p] = {value, lower, upper, false};
}

void set_free(ParameterSet& set, std::initializer_list<Param> free) {
  for (Param p : free) set.spec[p].free = true;
}

// A point set's tip search: over its x range and from half its height (at least 1) below its base
// to its top, starting at its middle x and its base.
void tip_over(ParameterSet& set, const Extent& e) {
  const double h = std::max(1.0, e.y_max - e.y_min);
  set_spec(set, kTipX, 0.5 * (e.x_min + e.x_max), e.x_min, e.x_max);
  set_spec(set, kTipY, e.y_min, e.y_min - 0.5 * h, e.y_max);
}

// A known slip's search: 0.5 to 1.5 x it (either sign).
void slip_around(ParameterSet& set, double slip) {
  set_spec(set, kSlip, slip, std::min(0.5 * slip, 1.5 * slip), std::max(0.5 * slip, 1.5 * slip));
}

}  // namespace

ParameterSet common_defaults(double dip_deg, double s) {
  ParameterSet set;
  set_spec(set, kPs, 1.0, 0.0, 5.0);
  set_spec(set, kApex, radians_from_degrees(60), radians_from_degrees(10),
           radians_from_degrees(150));
  const double lo = std::max(5.0, dip_deg - 30.0), hi = std::min(90.0, dip_deg + 30.0);
  set_spec(set, kFaultAngle, radians_from_degrees(dip_deg), radians_from_degrees(lo),
           radians_from_degrees(hi));
  set_spec(set, kConcentration, s, std::min(0.3, s), std::max(5.0, s));
  return set;
}

ParameterSet pairs_defaults(const Pairs& pairs, double dip_deg, double s) {
  ParameterSet set = common_defaults(dip_deg, s);
  tip_over(set, extent_of(pairs.initial));
  const Eigen::Matrix2Xd d = pairs.observed - pairs.initial;
  const double reach = std::max(1e-6, 1.5 * d.colwise().norm().maxCoeff());
  const bool normal = d.row(0).mean() < 0;
  set_spec(set, kSlip, normal ? -reach / 3 : reach / 3, normal ? -reach : 0.0,
           normal ? 0.0 : reach);
  set_free(set, {kPs, kApex, kTipX, kTipY, kSlip});
  return set;
}

ParameterSet traces_defaults(const Traces& traces, double dip_deg, double s) {
  ParameterSet set = common_defaults(dip_deg, s);
  const Extent e = extent_of(traces.xy);
  tip_over(set, e);
  const double h = std::max(1.0, e.y_max - e.y_min);
  set_spec(set, kSlip, 0.5 * h, 0.0, h);
  set_free(set, {kPs, kApex, kTipX, kTipY, kSlip});
  growth_slip_defaults(set, traces);
  return set;
}

void growth_slip_defaults(ParameterSet& set, const Traces& traces) {
  double reach = 0;
  for (const auto& [bed, d] : traces.deposition_slip)
    if (std::abs(d) > std::abs(reach)) reach = d;
  if (reach == 0) return;
  const ParamSpec slip = set.spec[kSlip];
  const double width = std::max(std::abs(slip.upper - slip.lower), 0.5 * std::abs(reach));
  if (reach > 0)
    set_spec(set, kSlip, reach + 0.5 * width, reach, reach + width);
  else
    set_spec(set, kSlip, reach - 0.5 * width, reach - width, reach);
  set.spec[kSlip].free = slip.free;
}

ParameterSet frames_defaults(const RunReference& run, double s) {
  ParameterSet set = common_defaults(run.dip_deg, s);
  const double t = run.cover_thickness;
  set_spec(set, kTipX, run.tip_x, run.tip_x - t, run.tip_x + t);
  set_spec(set, kTipY, run.tip_y, run.tip_y - t, run.tip_y + 0.5 * t);
  slip_around(set, run.slip);
  set_free(set, {kPs, kApex, kSlip});
  return set;
}

double cover_thickness(const Eigen::Matrix2Xd& initial, const std::vector<Eigen::Index>& discs,
                       double basement_top_y) {
  double top = basement_top_y;
  for (Eigen::Index k : discs) top = std::max(top, initial(1, k));
  return std::max(1.0, top - basement_top_y);
}

ParameterSet window_defaults(const VelocityField& field, const WindowReference& window, double s) {
  ParameterSet set = common_defaults(window.dip_deg, s);
  double tx = window.tip_x, ty = window.tip_y;
  const double mid = 0.5 * static_cast<double>(window.start + window.end);
  double best = 1e300;
  for (const TipSample& tip : window.tip_track) {
    const double dist = std::abs(static_cast<double>(tip.step) - mid);
    if (dist < best) {
      best = dist;
      tx = tip.x;
      ty = tip.y;
    }
  }
  const Extent e = extent_of(field.position);
  set_spec(set, kTipX, std::clamp(tx, e.x_min, e.x_max), e.x_min, e.x_max);
  const double base = window.basement_top_y;
  set_spec(set, kTipY, std::clamp(ty, base, e.y_max), base, e.y_max);
  // Signed: a normal run's hanging wall moves down-dip (trishear slip < 0).
  slip_around(set, window.slip_increment);
  if (window.slip_increment == 0) set_spec(set, kSlip, 0, 0, 1);
  set_free(set, {kTipX, kTipY, kApex});
  return set;
}

}  // namespace tridem::fit
