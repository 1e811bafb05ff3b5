#include "study/ensemble.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "config/dem_params.hpp"
#include "study/estimators.hpp"

namespace tridem::app::study {

namespace {

constexpr double kKmPerUnit = 0.25;  // 1 length unit = 250 m (Finch et al. 2003)

const dem::SurfaceMeasures* bed_top(const CaseMeasures& m, int k) {
  return k >= 0 && static_cast<std::size_t>(k) < m.beds.top.size()
             ? &m.beds.top[static_cast<std::size_t>(k)]
             : nullptr;
}
double bed_height(const CaseMeasures& m, int k) {
  return bed_top(m, k) ? m.beds.height[static_cast<std::size_t>(k)] : NAN;
}
double bed_width(const CaseMeasures& m, int k) {
  return bed_top(m, k) ? bed_top(m, k)->zone_width : NAN;
}
double bed_dip(const CaseMeasures& m, int k) {
  return bed_top(m, k) ? bed_top(m, k)->limb.dip_deg : NAN;
}
double bed_chord(const CaseMeasures& m, int k) {
  return bed_top(m, k) ? bed_top(m, k)->chord_dip_deg : NAN;
}

// 1 / 0: the frame has an overhang line; NaN: not measured (no frame, no line inside the walls).
double overhang_flag(const dem::SurfaceVoids& v) {
  return v.lines > 0 ? (v.overhang() ? 1.0 : 0.0) : NAN;
}

double first_finite(const std::vector<double>& v, bool from_end) {
  for (std::size_t k = 0; k < v.size(); ++k) {
    const double x = v[from_end ? v.size() - 1 - k : k];
    if (std::isfinite(x)) return x;
  }
  return NAN;
}

using C = Column<CaseMeasures>;
using Get = std::function<double(const CaseMeasures&)>;
C setting(std::string name, Get g) {
  return {std::move(name), Format::setting_real, std::move(g), {}};
}
C setting_int(std::string name, Get g) {
  return {std::move(name), Format::setting_integer, std::move(g), {}};
}
C real(std::string name, Get g) {
  return {std::move(name), Format::real, std::move(g), {}};
}
C integer(std::string name, Get g) {
  return {std::move(name), Format::integer, std::move(g), {}};
}
C text(std::string name, std::function<std::string(const CaseMeasures&)> t) {
  return {std::move(name), Format::text, {}, std::move(t)};
}
// A column of the first displacement window (NaN / `none` without one).
C window_real(std::string name, std::function<double(const VelocityWindowFit&)> g) {
  return real(std::move(name), [g](const CaseMeasures& m) {
    const auto* v = first_window(m);
    return v ? g(*v) : NAN;
  });
}
C fit_value(std::string name, FitRecord CaseMeasures::*record, fit::Param p) {
  return real(std::move(name), [record, p](const CaseMeasures& m) { return (m.*record).value(p); });
}
C fit_sigma(std::string name, FitRecord CaseMeasures::*record, fit::Param p) {
  return real(std::move(name), [record, p](const CaseMeasures& m) { return (m.*record).sigma(p); });
}

std::vector<C> make_table_columns() {
  using M = CaseMeasures;
  std::vector<C> c = {
      text("case", [](const M& m) { return m.name; }),
      setting("breaking_strain", [](const M& m) { return m.breaking_strain; }),
      setting("dip_deg", [](const M& m) { return m.dip_deg; }),
      setting_int("particles", [](const M& m) { return static_cast<double>(m.particles); }),
      setting_int("steps", [](const M& m) { return static_cast<double>(m.steps); }),
      real("slip", [](const M& m) { return m.final_slip; }),
      real("gravity_number", [](const M& m) { return m.gravity_number; }),
      fit_value("fit_ps", &M::fit, fit::kPs),
      fit_sigma("fit_ps_sigma", &M::fit, fit::kPs),
      fit_value("fit_apex_deg", &M::fit, fit::kApex),
      fit_sigma("fit_apex_sigma", &M::fit, fit::kApex),
      fit_value("fit_tip_x", &M::fit, fit::kTipX),
      fit_sigma("fit_tip_x_sigma", &M::fit, fit::kTipX),
      fit_value("fit_tip_y", &M::fit, fit::kTipY),
      fit_sigma("fit_tip_y_sigma", &M::fit, fit::kTipY),
      fit_value("fit_slip", &M::fit, fit::kSlip),
      fit_sigma("fit_slip_sigma", &M::fit, fit::kSlip),
      real("fit_rms", [](const M& m) { return m.fit.rms; }),
      fit_value("hist_ps", &M::history, fit::kPs),
      fit_sigma("hist_ps_sigma", &M::history, fit::kPs),
      fit_value("hist_apex_deg", &M::history, fit::kApex),
      fit_sigma("hist_apex_sigma", &M::history, fit::kApex),
      fit_value("hist_tip_x", &M::history, fit::kTipX),
      fit_value("hist_tip_y", &M::history, fit::kTipY),
      fit_value("hist_slip", &M::history, fit::kSlip),
      real("hist_rms", [](const M& m) { return m.history.rms; }),
      integer("hist_frames",
              [](const M& m) { return static_cast<double>(m.history.frames.size()); }),
      real("hist_ps_profile_lo", [](const M& m) { return ps_profile_range(m.history).first; }),
      real("hist_ps_profile_hi", [](const M& m) { return ps_profile_range(m.history).second; }),
      text("hist_at_bound", [](const M& m) { return bound_text(m.history); }),
      real("measured_ps", [](const M& m) { return m.measured_ps; }),
      integer("ps_samples", [](const M& m) { return m.ps_samples; }),
      real("fault_angle_in_cover_deg", [](const M& m) { return m.fault_angle_in_cover_deg; }),
      real("tip_height_fraction", [](const M& m) { return m.tip_height_fraction; }),
      integer("tip_breached", [](const M& m) { return m.tip_breached ? 1.0 : 0.0; }),
      real("forelimb_dip_deg", [](const M& m) { return m.forelimb_dip_deg; }),
      real("forelimb_max_dip_deg", [](const M& m) { return m.forelimb_max_dip_deg; }),
      real("forelimb_limb_width", [](const M& m) { return m.forelimb_limb_width; }),
      real("zone_width", [](const M& m) { return m.zone_width; }),
      real("zone_width_km", [](const M& m) { return m.zone_width * kKmPerUnit; }),
      real("zone_width_threshold", [](const M& m) { return m.zone_width_threshold; }),
      real("zone_width_threshold_km",
           [](const M& m) { return m.zone_width_threshold * kKmPerUnit; }),
      real("footwall_level", [](const M& m) { return m.footwall_level; }),
      real("hanging_wall_level", [](const M& m) { return m.hanging_wall_level; }),
      integer("bonds", [](const M& m) { return static_cast<double>(m.bonds); }),
      integer("broken_bonds", [](const M& m) { return static_cast<double>(m.broken_bonds); }),
      real("broken_fraction",
           [](const M& m) {
             return m.bonds > 0 ? static_cast<double>(m.broken_bonds) / static_cast<double>(m.bonds)
                                : NAN;
           }),
      text("vel_window",
           [](const M& m) {
             const auto* v = first_window(m);
             return v ? v->window : std::string("none");
           }),
      window_real("vel_tip_x", [](const VelocityWindowFit& v) { return v.fit.value(fit::kTipX); }),
      window_real("vel_tip_y", [](const VelocityWindowFit& v) { return v.fit.value(fit::kTipY); }),
      window_real("vel_apex_deg",
                  [](const VelocityWindowFit& v) { return v.fit.value(fit::kApex); }),
      window_real("vel_rms", [](const VelocityWindowFit& v) { return v.fit.rms; }),
      window_real("vel_hw_boundary_dip_deg",
                  [](const VelocityWindowFit& v) { return v.hw_boundary_dip_deg; }),
      text("vel_hw_boundary_sense",
           [](const M& m) {
             const auto* v = first_window(m);
             return v ? fit_sense(*v) : std::string("n/a");
           }),
      window_real("dem_hw_boundary_dip_deg",
                  [](const VelocityWindowFit& v) { return v.dem_hw_boundary_dip_deg; }),
      text("dem_hw_boundary_sense",
           [](const M& m) {
             const auto* v = first_window(m);
             return v ? dem_sense(*v) : std::string("n/a");
           }),
      integer("dem_boundary_rows",
              [](const M& m) {
                const auto* v = first_window(m);
                return v ? v->dem_boundary_rows : 0.0;
              }),
      real("front_ps", [](const M& m) { return m.front_ps; }),
      integer("front_ps_samples", [](const M& m) { return m.front_ps_samples; }),
      real("front_height_fraction", [](const M& m) { return m.front_height_fraction; }),
      integer("front_breached", [](const M& m) { return m.front_breached ? 1.0 : 0.0; }),
      real("final_front_x", [](const M& m) { return m.final_front_x; }),
      real("final_front_y", [](const M& m) { return m.final_front_y; }),
      integer("final_front_bonds", [](const M& m) { return m.final_front_bonds; }),
      real("front_link", [](const M& m) { return m.front_link; }),
      real("front_depth", [](const M& m) { return m.front_depth; }),
      // Cavities, overhangs and the scarp of the last frame (docs/sweep.md "Overhangs and scarps")
      integer("overhang", [](const M& m) { return overhang_flag(m.voids); }),
      real("overhang_width", [](const M& m) { return m.voids.overhang_width; }),
      real("max_void_height", [](const M& m) { return m.voids.max_void_height; }),
      real("max_void_clearance", [](const M& m) { return m.voids.max_void_clearance; }),
      real("scarp_dip_deg", [](const M& m) { return m.voids.scarp_dip_deg; }),
      real("scarp_x", [](const M& m) { return m.voids.scarp_x; }),
      // ---- measures of the paper's statements (issue 9; docs/sweep.md "Statement measures")
      real("zone_hinge_left", [](const M& m) { return m.zone_hinge_left; }),
      real("zone_hinge_right", [](const M& m) { return m.zone_hinge_right; }),
      real("surface_chord_dip_deg", [](const M& m) { return m.surface_chord_dip_deg; }),
      real("zone_hw_fraction", [](const M& m) { return m.zone_hw_fraction; }),
      real("upper_bed_limb_dip_deg", [](const M& m) { return bed_dip(m, m.upper_bed); }),
      real("upper_bed_chord_dip_deg", [](const M& m) { return bed_chord(m, m.upper_bed); }),
      real("upper_bed_zone_width", [](const M& m) { return bed_width(m, m.upper_bed); }),
      real("mid_bed_height", [](const M& m) { return bed_height(m, m.mid_bed); }),
      real("mid_bed_zone_width", [](const M& m) { return bed_width(m, m.mid_bed); }),
      real("mid_bed_limb_dip_deg", [](const M& m) { return bed_dip(m, m.mid_bed); }),
      real("mid_bed_hw_fraction", [](const M& m) { return m.mid_bed_hw_fraction; }),
      real("deep_bed_height", [](const M& m) { return bed_height(m, m.deep_bed); }),
      real("deep_bed_zone_width", [](const M& m) { return bed_width(m, m.deep_bed); }),
      real("deep_bed_limb_dip_deg", [](const M& m) { return bed_dip(m, m.deep_bed); }),
      real("zone_width_height_slope", [](const M& m) { return m.beds.width_height_slope; }),
      real("zone_width_at_base", [](const M& m) { return m.beds.width_at_base; }),
      real("zone_width_base_fraction", [](const M& m) { return m.zone_width_base_fraction; }),
      real("zone_widening", [](const M& m) { return m.zone_widening; }),
      real("bed_dip_height_slope", [](const M& m) { return m.beds.dip_height_slope; }),
      integer("hinge_beds", [](const M& m) { return m.beds.hinge_beds; }),
      real("anticline_thickness_ratio",
           [](const M& m) { return m.beds.anticline_thickness_ratio; }),
      real("syncline_thickness_ratio", [](const M& m) { return m.beds.syncline_thickness_ratio; }),
      real("anticline_broken_density", [](const M& m) { return m.beds.anticline_broken_density; }),
      real("syncline_broken_density", [](const M& m) { return m.beds.syncline_broken_density; }),
      real("hinge_broken_density_excess",
           [](const M& m) {
             return m.beds.anticline_broken_density - m.beds.syncline_broken_density;
           }),
      real("limb_thickness_ratio", [](const M& m) { return m.beds.limb_thickness_ratio; }),
      real("limb_thickness_cv", [](const M& m) { return m.beds.limb_thickness_cv; }),
      real("zone_thickness_log_rms", [](const M& m) { return m.beds.zone_thickness_log_rms; }),
      integer("fault_cut_beds", [](const M& m) { return m.beds.fault_cut_beds; }),
      real("fault_fold_pair_fraction", [](const M& m) { return m.beds.fault_fold_pair_fraction; }),
      real("fault_fold_curvature", [](const M& m) { return m.beds.fault_fold_curvature; }),
      real("front_cluster_angle_deg", [](const M& m) { return m.front_cluster_angle_deg; }),
      real("front_line_angle_deg", [](const M& m) { return m.front_line_angle_deg; }),
      real("localisation_index", [](const M& m) { return m.localisation_index; }),
      real("front_cluster_fraction", [](const M& m) { return m.front_cluster_fraction; }),
      window_real("dem_hw_boundary_antithetic_deg",
                  [](const VelocityWindowFit& v) { return v.dem_hw_boundary_antithetic_deg(); }),
      // The angle between the DEM boundary line and the basement fault line, 0-90 deg.
      real("dem_hw_boundary_fault_angle_deg",
           [](const M& m) -> double {
             const auto* v = first_window(m);
             if (!v) return NAN;
             const double d = v->dem_hw_boundary_dip_deg,
                          line = v->dem_hw_boundary_antithetic ? 180.0 - d : d;
             const double a = std::fmod(std::abs(line - m.dip_deg), 180.0);
             return std::min(a, 180.0 - a);
           }),
      integer("transition_rows",
              [](const M& m) {
                const auto* v = first_window(m);
                return v ? v->zone.rows : 0.0;
              }),
      window_real("transition_width_slope",
                  [](const VelocityWindowFit& v) { return v.zone.width_height_slope; }),
      window_real("transition_apex_x", [](const VelocityWindowFit& v) { return v.zone.apex_x; }),
      window_real("transition_apex_y", [](const VelocityWindowFit& v) { return v.zone.apex_y; }),
      window_real("transition_apex_distance",
                  [](const VelocityWindowFit& v) { return v.apex_distance; }),
      window_real("transition_monotonic_fraction",
                  [](const VelocityWindowFit& v) { return v.zone.monotonic_fraction; }),
      window_real("hw_vector_misalignment_deg",
                  [](const VelocityWindowFit& v) { return v.hw_vector_misalignment_deg; }),
      window_real("vel_rms_norm", [](const VelocityWindowFit& v) { return v.rms_norm(); }),
      window_real("hw_scatter_norm",
                  [](const VelocityWindowFit& v) { return v.zone.hanging_wall_scatter; }),
      window_real(
          "vel_rms_excess",
          [](const VelocityWindowFit& v) { return v.rms_norm() / v.zone.hanging_wall_scatter; }),
      real("vel_tip_advance", [](const M& m) { return m.vel_tip_advance; }),
      real("front_window_advance", [](const M& m) { return m.front_window_advance; }),
      real("vel_tip_advance_ratio",
           [](const M& m) { return m.vel_tip_advance / m.front_window_advance; }),
      real("hist_bed_rms_bottom", [](const M& m) { return first_finite(m.hist_bed_rms, false); }),
      real("hist_bed_rms_top", [](const M& m) { return first_finite(m.hist_bed_rms, true); }),
      real("hist_bed_rms_slope", [](const M& m) { return m.hist_bed_rms_slope; }),
      real("hist_ps_determined", [](const M& m) { return determined_history_ps(m); }),
      // 1 / 0 per run (n/a: the fit file does not say); the ensemble mean is the fraction
      // converged.
      integer("fit_converged", [](const M& m) { return m.fit_converged; }),
      integer("hist_converged", [](const M& m) { return m.hist_converged; }),
      window_real("vel_converged", [](const VelocityWindowFit& v) { return v.fit_converged; }),
      real("hist_fault_deg", [](const M& m) { return m.history.value(fit::kFaultAngle); }),
  };
  // Per estimator (study/estimators.hpp; `ls` is the history fit above, prefix `hist`): its p/s
  // where determined (converged, not on a bound: as hist_ps_determined), the run's bootstrap 95 %
  // interval of p/s, and 1 when a second minimum lies within 5 % of the best rms (ambiguous).
  for (const Estimator& e : estimators()) {
    std::string prefix = e.name == "ls" ? "hist" : e.name;
    std::replace(prefix.begin(), prefix.end(), '-', '_');
    const std::string name = e.name;
    auto record = [name](const M& m) -> const FitRecord* {
      const EstimatorFit* f = m.estimate(name);
      return f && f->fit.present ? &f->fit : nullptr;
    };
    if (e.name != "ls")
      c.push_back(real(prefix + "_ps_determined", [name](const M& m) -> double {
        const EstimatorFit* f = m.estimate(name);
        if (!f || !f->fit.present || f->converged == 0.0) return NAN;
        return f->fit.on_bound(fit::kPs) ? NAN : f->fit.value(fit::kPs);
      }));
    for (std::size_t end : {0u, 1u})
      c.push_back(
          real(prefix + (end == 0 ? "_ps_boot95_lo" : "_ps_boot95_hi"), [record, end](const M& m) {
            const FitRecord* f = record(m);
            return f && f->bootstrap.ps.ci95.size() == 2 ? f->bootstrap.ps.ci95[end] : NAN;
          }));
    c.push_back(integer(prefix + "_ambiguous", [record](const M& m) {
      const FitRecord* f = record(m);
      return f && !f->minima.empty() ? (f->ambiguous ? 1.0 : 0.0) : NAN;
    }));
  }
  return c;
}

std::vector<Column<WindowRow>> make_window_columns() {
  using W = WindowRow;
  using V = Column<W>;
  auto r = [](std::string name, std::function<double(const VelocityWindowFit&)> g) {
    return V{std::move(name), Format::real, [g](const W& w) { return g(*w.window); }, {}};
  };
  auto f = [&r](std::string name, fit::Param p, bool sigma) {
    return r(std::move(name), [p, sigma](const VelocityWindowFit& v) {
      return sigma ? v.fit.sigma(p) : v.fit.value(p);
    });
  };
  return {
      V{"case", Format::text, {}, [](const W& w) { return w.run->name; }},
      V{"breaking_strain",
        Format::setting_real,
        [](const W& w) { return w.run->breaking_strain; },
        {}},
      V{"dip_deg", Format::setting_real, [](const W& w) { return w.run->dip_deg; }, {}},
      V{"window", Format::text, {}, [](const W& w) { return w.window->window; }},
      f("tip_x", fit::kTipX, false),
      f("tip_x_sigma", fit::kTipX, true),
      f("tip_y", fit::kTipY, false),
      f("tip_y_sigma", fit::kTipY, true),
      f("apex_deg", fit::kApex, false),
      f("apex_sigma", fit::kApex, true),
      f("fault_deg", fit::kFaultAngle, false),
      f("slip_increment", fit::kSlip, false),
      r("rms", [](const VelocityWindowFit& v) { return v.fit.rms; }),
      r("hw_boundary_dip_deg", [](const VelocityWindowFit& v) { return v.hw_boundary_dip_deg; }),
      V{"hw_boundary_sense", Format::text, {}, [](const W& w) { return fit_sense(*w.window); }},
      r("dem_hw_boundary_dip_deg",
        [](const VelocityWindowFit& v) { return v.dem_hw_boundary_dip_deg; }),
      V{"dem_hw_boundary_sense", Format::text, {}, [](const W& w) { return dem_sense(*w.window); }},
      V{"dem_boundary_rows",
        Format::integer,
        [](const W& w) { return w.window->dem_boundary_rows; },
        {}},
      r("dem_hw_boundary_antithetic_deg",
        [](const VelocityWindowFit& v) { return v.dem_hw_boundary_antithetic_deg(); }),
      V{"transition_rows", Format::integer, [](const W& w) { return w.window->zone.rows; }, {}},
      r("transition_width_slope",
        [](const VelocityWindowFit& v) { return v.zone.width_height_slope; }),
      r("transition_apex_x", [](const VelocityWindowFit& v) { return v.zone.apex_x; }),
      r("transition_apex_y", [](const VelocityWindowFit& v) { return v.zone.apex_y; }),
      r("transition_apex_distance", [](const VelocityWindowFit& v) { return v.apex_distance; }),
      r("transition_monotonic_fraction",
        [](const VelocityWindowFit& v) { return v.zone.monotonic_fraction; }),
      r("hw_vector_angle_deg",
        [](const VelocityWindowFit& v) { return v.zone.hanging_wall_angle_deg; }),
      r("hw_vector_misalignment_deg",
        [](const VelocityWindowFit& v) { return v.hw_vector_misalignment_deg; }),
      r("rms_norm", [](const VelocityWindowFit& v) { return v.rms_norm(); }),
      r("hw_scatter_norm", [](const VelocityWindowFit& v) { return v.zone.hanging_wall_scatter; }),
      r("rms_excess",
        [](const VelocityWindowFit& v) { return v.rms_norm() / v.zone.hanging_wall_scatter; }),
      V{"fit_converged", Format::integer, [](const W& w) { return w.window->fit_converged; }, {}},
  };
}

std::vector<Column<FrameRow>> make_frame_columns() {
  using F = FrameRow;
  using V = Column<F>;
  auto r = [](std::string name, std::function<double(const FrameMeasures&)> g) {
    return V{std::move(name), Format::real, [g](const F& f) { return g(*f.frame); }, {}};
  };
  auto i = [](std::string name, std::function<double(const FrameMeasures&)> g) {
    return V{std::move(name), Format::integer, [g](const F& f) { return g(*f.frame); }, {}};
  };
  return {
      V{"case", Format::text, {}, [](const F& f) { return f.run->name; }},
      V{"breaking_strain",
        Format::setting_real,
        [](const F& f) { return f.run->breaking_strain; },
        {}},
      V{"dip_deg", Format::setting_real, [](const F& f) { return f.run->dip_deg; }, {}},
      V{"step",
        Format::setting_integer,
        [](const F& f) { return static_cast<double>(f.frame->step); },
        {}},
      r("slip", [](const FrameMeasures& f) { return f.slip; }),
      r("surface_limb_dip_deg", [](const FrameMeasures& f) { return f.limb_dip_deg; }),
      r("surface_zone_width", [](const FrameMeasures& f) { return f.zone_width; }),
      r("surface_chord_dip_deg", [](const FrameMeasures& f) { return f.chord_dip_deg; }),
      r("front_up_dip_distance", [](const FrameMeasures& f) { return f.front_up_dip_distance; }),
      i("front_bonds", [](const FrameMeasures& f) { return f.front_bonds; }),
      i("broken_bonds", [](const FrameMeasures& f) { return f.broken_bonds; }),
      r("localisation_index", [](const FrameMeasures& f) { return f.localisation_index; }),
      i("overhang", [](const FrameMeasures& f) { return overhang_flag(f.voids); }),
      r("overhang_width", [](const FrameMeasures& f) { return f.voids.overhang_width; }),
      r("max_void_height", [](const FrameMeasures& f) { return f.voids.max_void_height; }),
      r("scarp_dip_deg", [](const FrameMeasures& f) { return f.voids.scarp_dip_deg; }),
  };
}

bool measure(Format f) {
  return f == Format::real || f == Format::integer;
}

// The group's value of a numeric column as written.
std::string number_cell(Format format, const Stats& s) {
  if (s.n == 0) return "n/a";
  if ((format == Format::integer || format == Format::setting_integer) &&
      s.mean == std::floor(s.mean) && std::abs(s.mean) < 9e15)
    return fmt::integer(s.mean);
  return fmt::general(s.mean, 6);
}

template <class Row>
Stats column_stats(const Column<Row>& c, const std::vector<Row>& rows) {
  std::vector<double> v;
  for (const Row& r : rows) v.push_back(c.number(r));
  return stats_of(v);
}

template <class Row>
std::string cell(const Column<Row>& c, const std::vector<Row>& rows) {
  if (c.format == Format::text) {
    std::string joined, first = rows.empty() ? std::string("n/a") : c.text(rows.front());
    bool same = true;
    for (const Row& r : rows) {
      const std::string t = c.text(r);
      same = same && t == first;
      joined += (joined.empty() ? "" : "/") + t;
    }
    return csv_field(same ? first : joined);
  }
  if (c.format == Format::setting_real || c.format == Format::setting_integer) {
    if (rows.empty()) return "n/a";
    Stats one;
    one.mean = c.number(rows.front());
    one.n = std::isfinite(one.mean) ? 1 : 0;
    return number_cell(c.format, one);
  }
  return number_cell(c.format, column_stats(c, rows));
}

}  // namespace

std::string bound_text(const FitRecord& f) {
  if (!f.present) return "n/a";
  std::string s;
  for (const std::string& n : f.at_bound) s += (s.empty() ? "" : ";") + n;
  return s.empty() ? "none" : s;
}

const VelocityWindowFit* first_window(const CaseMeasures& m) {
  return m.velocity.empty() ? nullptr : &m.velocity.front();
}

std::string fit_sense(const VelocityWindowFit& v) {
  if (!std::isfinite(v.hw_boundary_dip_deg)) return "n/a";
  return v.hw_boundary_antithetic ? "antithetic" : "synthetic";
}

std::string dem_sense(const VelocityWindowFit& v) {
  if (!std::isfinite(v.dem_hw_boundary_dip_deg)) return "n/a";
  return v.dem_hw_boundary_antithetic ? "antithetic" : "synthetic";
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

const std::vector<Column<CaseMeasures>>& table_columns() {
  static const std::vector<Column<CaseMeasures>> columns = make_table_columns();
  return columns;
}
const std::vector<Column<WindowRow>>& window_columns() {
  static const std::vector<Column<WindowRow>> columns = make_window_columns();
  return columns;
}
const std::vector<Column<FrameRow>>& frame_columns() {
  static const std::vector<Column<FrameRow>> columns = make_frame_columns();
  return columns;
}

std::vector<Column<CaseMeasures>> case_columns(const std::vector<CaseEnsemble>& cases) {
  std::vector<Column<CaseMeasures>> columns = table_columns();
  const bool normal = std::any_of(cases.begin(), cases.end(), [](const CaseEnsemble& e) {
    return std::any_of(e.runs.begin(), e.runs.end(),
                       [](const CaseMeasures& m) { return m.sense == dem::Sense::normal; });
  });
  auto any_run = [&](auto&& pred) {
    return std::any_of(cases.begin(), cases.end(), [&](const CaseEnsemble& e) {
      return std::any_of(e.runs.begin(), e.runs.end(), pred);
    });
  };
  // Columns of what a study may hold beyond the paper's models, present only when it does (the
  // tables of other studies keep their columns).
  auto after = [&](const char* name) {
    return std::find_if(columns.begin(), columns.end(),
                        [&](const auto& c) { return c.name == name; }) +
           1;
  };
  if (normal)
    columns.insert(after("dip_deg"),
                   text("sense", [](const CaseMeasures& m) { return sense_name(m.sense); }));
  if (any_run([](const CaseMeasures& m) { return m.layers > 0; })) {
    columns.insert(
        after("breaking_strain"),
        {setting_int("layers", [](const CaseMeasures& m) { return static_cast<double>(m.layers); }),
         setting("mean_breaking_strain",
                 [](const CaseMeasures& m) { return m.mean_breaking_strain; })});
  }
  if (any_run([](const CaseMeasures& m) { return m.growth_rate != 0; })) {
    columns.insert(after("dip_deg"),
                   setting("growth_rate", [](const CaseMeasures& m) { return m.growth_rate; }));
    // fit-growth.json: the last frame with the growth-bed tops (NaN for cases without growth)
    columns.insert(after("fit_rms"),
                   {fit_value("growth_fit_ps", &CaseMeasures::growth_fit, fit::kPs),
                    fit_sigma("growth_fit_ps_sigma", &CaseMeasures::growth_fit, fit::kPs),
                    fit_value("growth_fit_apex_deg", &CaseMeasures::growth_fit, fit::kApex),
                    real("growth_fit_rms", [](const CaseMeasures& m) { return m.growth_fit.rms; }),
                    integer("growth_fit_converged",
                            [](const CaseMeasures& m) { return m.growth_fit_converged; })});
  }
  return columns;
}

template <class Row>
std::string ensemble_csv(const std::vector<Column<Row>>& columns,
                         const std::vector<std::vector<Row>>& groups) {
  std::ostringstream out;
  std::string header;
  for (const auto& c : columns) header += (header.empty() ? "" : ",") + c.name;
  header += ",packings";
  for (const auto& c : columns)
    if (measure(c.format)) header += "," + c.name + "_sd," + c.name + "_n";
  out << header << '\n';
  for (const std::vector<Row>& rows : groups) {
    std::string line;
    for (const auto& c : columns) line += (line.empty() ? "" : ",") + cell(c, rows);
    line += "," + std::to_string(rows.size());
    for (const auto& c : columns)
      if (measure(c.format)) {
        const Stats s = column_stats(c, rows);
        line += "," + fmt::general(s.sd, 6) + "," + std::to_string(s.n);
      }
    out << line << '\n';
  }
  return out.str();
}

template std::string ensemble_csv(const std::vector<Column<CaseMeasures>>&,
                                  const std::vector<std::vector<CaseMeasures>>&);
template std::string ensemble_csv(const std::vector<Column<WindowRow>>&,
                                  const std::vector<std::vector<WindowRow>>&);
template std::string ensemble_csv(const std::vector<Column<FrameRow>>&,
                                  const std::vector<std::vector<FrameRow>>&);

std::string packings_csv(const std::vector<CaseEnsemble>& cases) {
  const std::vector<Column<CaseMeasures>> columns = case_columns(cases);
  std::ostringstream out;
  out << "case,packing,seed";
  for (std::size_t k = 1; k < columns.size(); ++k) out << ',' << columns[k].name;
  out << '\n';
  for (const CaseEnsemble& e : cases)
    for (const CaseMeasures& m : e.runs) {
      out << csv_field(e.name) << ',' << m.packing << ',' << m.seed;
      const std::vector<CaseMeasures> one{m};
      for (std::size_t k = 1; k < columns.size(); ++k) out << ',' << cell(columns[k], one);
      out << '\n';
    }
  return out.str();
}

}  // namespace tridem::app::study
