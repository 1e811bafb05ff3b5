#include "study/tables.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <sstream>
#include <utility>

namespace tridem::app::study {

namespace {

constexpr double kKmPerUnit = 0.25;  // 1 length unit = 250 m (Finch et al. 2003)

// CSV numbers: 6 significant digits, "n/a" for NaN (never an invented value).
std::string num(double v, int digits = 6) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// Markdown numbers: fixed decimals.
std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string pm(double v, double sigma, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  if (!std::isfinite(sigma)) return fixed(v, decimals);
  return fixed(v, decimals) + " ± " + fixed(sigma, decimals);
}

const VelocityWindowFit* first_window(const CaseMeasures& m) {
  return m.velocity.empty() ? nullptr : &m.velocity.front();
}

std::string sense(const VelocityWindowFit& v) {
  if (!std::isfinite(v.hw_boundary_dip_deg)) return "n/a";
  return v.hw_boundary_antithetic ? "antithetic" : "synthetic";
}

std::string dem_sense(const VelocityWindowFit& v) {
  if (!std::isfinite(v.dem_hw_boundary_dip_deg)) return "n/a";
  return v.dem_hw_boundary_antithetic ? "antithetic" : "synthetic";
}

std::string range_text(const FitRecord& f) {
  const auto [lo, hi] = ps_profile_range(f);
  if (!std::isfinite(lo)) return "n/a";
  return fixed(lo, 1) + "-" + fixed(hi, 1);
}

std::string bound_text(const FitRecord& f) {
  if (!f.present) return "n/a";
  std::string s;
  for (const std::string& n : f.at_bound) s += (s.empty() ? "" : ";") + n;
  return s.empty() ? "none" : s;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// A fit's convergence (FitRecord::converged): 1, 0, or n/a without a fit.
std::string converged_text(const FitRecord& f) { return f.present ? (f.converged ? "1" : "0") : "n/a"; }

bool near(double a, double b) { return std::abs(a - b) < 1e-9 * std::max(1.0, std::abs(b)); }

}  // namespace

std::string table_csv(const std::vector<CaseMeasures>& rows) {
  std::ostringstream out;
  out << "case,breaking_strain,dip_deg,particles,steps,slip,"
         "fit_ps,fit_ps_sigma,fit_apex_deg,fit_apex_sigma,fit_tip_x,fit_tip_x_sigma,fit_tip_y,fit_tip_y_sigma,"
         "fit_slip,fit_slip_sigma,fit_rms,"
         "hist_ps,hist_ps_sigma,hist_apex_deg,hist_apex_sigma,hist_tip_x,hist_tip_y,hist_slip,hist_rms,hist_frames,"
         "hist_ps_profile_lo,hist_ps_profile_hi,hist_at_bound,"
         "measured_ps,ps_samples,fault_angle_in_cover_deg,tip_height_fraction,tip_breached,"
         "forelimb_dip_deg,forelimb_max_dip_deg,forelimb_limb_width,zone_width,zone_width_km,zone_width_threshold,zone_width_threshold_km,"
         "footwall_level,hanging_wall_level,"
         "bonds,broken_bonds,broken_fraction,"
         "vel_window,vel_tip_x,vel_tip_y,vel_apex_deg,vel_rms,vel_hw_boundary_dip_deg,vel_hw_boundary_sense,"
         "dem_hw_boundary_dip_deg,dem_hw_boundary_sense,dem_boundary_rows,"
         "front_ps,front_ps_samples,front_height_fraction,front_breached,final_front_x,final_front_y,"
         "final_front_bonds,front_link,front_depth,fit_converged,hist_converged,hist_fault_deg\n";
  // Fault-front columns close every row (after the velocity window's).
  auto front_fields = [](const CaseMeasures& m) {
    std::ostringstream f;
    f << ',' << num(m.front_ps) << ',' << m.front_ps_samples << ',' << num(m.front_height_fraction) << ','
      << (m.front_breached ? 1 : 0) << ',' << num(m.final_front_x) << ',' << num(m.final_front_y) << ','
      << m.final_front_bonds << ',' << num(m.front_link) << ',' << num(m.front_depth) << ',' << converged_text(m.fit) << ','
      << converged_text(m.history) << ',' << num(m.history.value(fit::kFaultAngle)) << '\n';
    return f.str();
  };
  for (const CaseMeasures& m : rows) {
    const FitRecord& f = m.fit;
    out << csv_field(m.name) << ',' << num(m.breaking_strain) << ',' << num(m.dip_deg) << ',' << m.particles << ','
        << m.steps << ',' << num(m.final_slip) << ',' << num(f.value(fit::kPs)) << ',' << num(f.sigma(fit::kPs)) << ','
        << num(f.value(fit::kApex)) << ',' << num(f.sigma(fit::kApex)) << ',' << num(f.value(fit::kTipX)) << ',' << num(f.sigma(fit::kTipX)) << ','
        << num(f.value(fit::kTipY)) << ',' << num(f.sigma(fit::kTipY)) << ',' << num(f.value(fit::kSlip)) << ',' << num(f.sigma(fit::kSlip)) << ','
        << num(f.rms) << ',';
    {
      const FitRecord& h = m.history;
      const auto [lo, hi] = ps_profile_range(h);
      out << num(h.value(fit::kPs)) << ',' << num(h.sigma(fit::kPs)) << ',' << num(h.value(fit::kApex)) << ',' << num(h.sigma(fit::kApex)) << ','
          << num(h.value(fit::kTipX)) << ',' << num(h.value(fit::kTipY)) << ',' << num(h.value(fit::kSlip)) << ',' << num(h.rms) << ',' << h.frames.size() << ','
          << num(lo) << ',' << num(hi) << ',' << bound_text(h) << ',';
    }
    out << num(m.measured_ps) << ',' << m.ps_samples << ',' << num(m.fault_angle_in_cover_deg)
        << ',' << num(m.tip_height_fraction) << ',' << (m.tip_breached ? 1 : 0) << ',' << num(m.forelimb_dip_deg)
        << ',' << num(m.forelimb_max_dip_deg) << ',' << num(m.forelimb_limb_width) << ',' << num(m.zone_width) << ',' << num(m.zone_width * kKmPerUnit) << ','
        << num(m.zone_width_threshold) << ',' << num(m.zone_width_threshold * kKmPerUnit) << ',' << num(m.footwall_level) << ','
        << num(m.hanging_wall_level) << ',' << m.bonds << ',' << m.broken_bonds << ','
        << num(m.bonds > 0 ? static_cast<double>(m.broken_bonds) / static_cast<double>(m.bonds) : NAN) << ',';
    if (const VelocityWindowFit* v = first_window(m)) {
      out << v->window << ',' << num(v->fit.value(fit::kTipX)) << ',' << num(v->fit.value(fit::kTipY)) << ',' << num(v->fit.value(fit::kApex)) << ','
          << num(v->fit.rms) << ',' << num(v->hw_boundary_dip_deg) << ',' << sense(*v) << ','
          << num(v->dem_hw_boundary_dip_deg) << ',' << dem_sense(*v) << ',' << v->dem_boundary_rows << front_fields(m);
    } else {
      out << "none,n/a,n/a,n/a,n/a,n/a,n/a,n/a,n/a,0" << front_fields(m);
    }
  }
  return out.str();
}

std::string table_markdown(const std::vector<CaseMeasures>& rows) {
  std::ostringstream out;
  out << "| case | eps_b | dip [deg] | fit p/s | fit apex [deg] | fit tip x, y | fit slip | rms | "
         "history p/s | history apex [deg] | history tip x, y | history rms | p/s profile within 1 % | history on bound | "
         "tip p/s | front p/s | forelimb dip, mean (steepest) [deg] | zone width, hinges (1-unit threshold) [km] | broken bonds | velocity window | vel tip x, y | "
         "vel apex [deg] | HW boundary dip, fit [deg] | HW boundary dip, DEM [deg] | converged (last frame, history) | history p/s vs front p/s |\n";
  out << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const CaseMeasures& m : rows) {
    const FitRecord& f = m.fit;
    const std::string tip = std::isfinite(f.value(fit::kTipX)) ? pm(f.value(fit::kTipX), f.sigma(fit::kTipX), 2) + ", " + pm(f.value(fit::kTipY), f.sigma(fit::kTipY), 2) : "n/a";
    out << "| " << m.name << " | " << num(m.breaking_strain) << " | " << num(m.dip_deg) << " | " << pm(f.value(fit::kPs), f.sigma(fit::kPs), 2)
        << " | " << pm(f.value(fit::kApex), f.sigma(fit::kApex), 1) << " | " << tip << " | " << pm(f.value(fit::kSlip), f.sigma(fit::kSlip), 2) << " | "
        << fixed(f.rms, 3) << " | " << pm(m.history.value(fit::kPs), m.history.sigma(fit::kPs), 2) << " | "
        << pm(m.history.value(fit::kApex), m.history.sigma(fit::kApex), 1) << " | "
        << (std::isfinite(m.history.value(fit::kTipX)) ? fixed(m.history.value(fit::kTipX), 2) + ", " + fixed(m.history.value(fit::kTipY), 2) : std::string("n/a"))
        << " | " << fixed(m.history.rms, 3) << " | " << range_text(m.history) << " | " << bound_text(m.history) << " | " << fixed(m.measured_ps, 2) << " | " << fixed(m.front_ps, 2) << " | " << fixed(m.forelimb_dip_deg, 1) << " ("
        << fixed(m.forelimb_max_dip_deg, 1) << ") | " << fixed(m.zone_width * kKmPerUnit, 2) << " ("
        << fixed(m.zone_width_threshold * kKmPerUnit, 2) << ") | " << m.broken_bonds << " of " << m.bonds << " | ";
    if (const VelocityWindowFit* v = first_window(m)) {
      const std::string vtip = std::isfinite(v->fit.value(fit::kTipX)) ? fixed(v->fit.value(fit::kTipX), 2) + ", " + fixed(v->fit.value(fit::kTipY), 2) : "n/a";
      out << v->window << " | " << vtip << " | " << fixed(v->fit.value(fit::kApex), 1) << " | "
          << (std::isfinite(v->hw_boundary_dip_deg) ? fixed(v->hw_boundary_dip_deg, 1) + " " + sense(*v) : "n/a") << " | "
          << (std::isfinite(v->dem_hw_boundary_dip_deg) ? fixed(v->dem_hw_boundary_dip_deg, 1) + " " + dem_sense(*v) : "n/a")
          << " | ";
    } else {
      out << "none | n/a | n/a | n/a | n/a | ";
    }
    out << converged_text(m.fit) << ", " << converged_text(m.history) << " | " << fixed(m.history.value(fit::kPs), 2)
        << " vs " << fixed(m.front_ps, 2) << " |\n";
  }
  out << "\nLengths in model units (1 unit = 250 m); zone width in km. Fit columns from `tridem fit` (run-file "
         "mode, last frame; ± one sigma); history columns from `tridem fit --frame all` (every stored frame fitted "
         "together) with its p/s profile: the p/s nodes whose re-fitted rms is within 1 % of the lowest; `tip p/s` from the DEM's tracked fault tip; `front p/s` from the post-hoc broken-bond front of the stored frames; converged: 1 when the fit's polish stopped on Ceres' tolerances (0: its values are not a minimum); n/a: not measured "
         "(see docs/sweep.md).\n";
  return out.str();
}

std::string velocity_csv(const std::vector<CaseMeasures>& rows) {
  std::ostringstream out;
  out << "case,breaking_strain,dip_deg,window,tip_x,tip_x_sigma,tip_y,tip_y_sigma,apex_deg,apex_sigma,fault_deg,"
         "slip_increment,rms,hw_boundary_dip_deg,hw_boundary_sense,dem_hw_boundary_dip_deg,dem_hw_boundary_sense,"
         "dem_boundary_rows\n";
  for (const CaseMeasures& m : rows) {
    for (const VelocityWindowFit& v : m.velocity) {
      const FitRecord& f = v.fit;
      out << csv_field(m.name) << ',' << num(m.breaking_strain) << ',' << num(m.dip_deg) << ',' << v.window << ','
          << num(f.value(fit::kTipX)) << ',' << num(f.sigma(fit::kTipX)) << ',' << num(f.value(fit::kTipY)) << ',' << num(f.sigma(fit::kTipY)) << ','
          << num(f.value(fit::kApex)) << ',' << num(f.sigma(fit::kApex)) << ',' << num(f.value(fit::kFaultAngle)) << ',' << num(f.value(fit::kSlip)) << ','
          << num(f.rms) << ',' << num(v.hw_boundary_dip_deg) << ',' << sense(v) << ','
          << num(v.dem_hw_boundary_dip_deg) << ',' << dem_sense(v) << ',' << v.dem_boundary_rows << '\n';
    }
  }
  return out.str();
}

std::string statements_markdown(const std::vector<CaseMeasures>& rows) {
  auto find = [&](const std::function<bool(const CaseMeasures&)>& pred) -> const CaseMeasures* {
    for (const CaseMeasures& m : rows)
      if (pred(m)) return &m;
    return nullptr;
  };
  const CaseMeasures* standard = find([](const CaseMeasures& m) { return near(m.dip_deg, 45) && near(m.breaking_strain, 0.05); });
  // The strength series: every case at 45 deg, by breaking strain.
  std::vector<const CaseMeasures*> series;
  for (const CaseMeasures& m : rows)
    if (near(m.dip_deg, 45)) series.push_back(&m);
  std::sort(series.begin(), series.end(), [](auto* a, auto* b) { return a->breaking_strain < b->breaking_strain; });
  const CaseMeasures* weak = series.size() >= 2 ? series.front() : nullptr;
  const CaseMeasures* strong = series.size() >= 2 ? series.back() : nullptr;

  std::ostringstream out;
  out << "# The paper's statements against this study\n\n"
         "Finch, Hardy & Gawthorpe (2003). Standard model: dip 45 deg, breaking strain 0.05; strength series at "
         "45 deg (weakest and strongest cover in this study: "
      << (weak ? num(weak->breaking_strain) : "n/a") << " and " << (strong ? num(strong->breaking_strain) : "n/a")
      << "). Verdicts use the tolerance given in each row.\n\n";
  out << "| # | statement (paper) | case(s) | measured | tolerance | verdict |\n|---|---|---|---|---|---|\n";
  int index = 0;
  auto row = [&](const std::string& statement, const std::string& cases, const std::string& measured,
                 const std::string& tolerance, std::optional<bool> agrees) {
    out << "| " << ++index << " | " << statement << " | " << cases << " | " << measured << " | " << tolerance << " | "
        << (agrees ? (*agrees ? "agrees" : "differs") : "n/a") << " |\n";
  };
  const std::string missing = "case not in this study";
  auto ps_of = [](const CaseMeasures& m) {
    // The history fit (every frame together) when it ran, else the last-frame fit, else the
    // tracked-tip p/s; the text says which. One frame alone trades p/s against the tip.
    if (std::isfinite(m.history.value(fit::kPs)))
      return std::make_pair(m.history.value(fit::kPs), "history fit, profile within 1 %: " + range_text(m.history) +
                                              ", on bound: " + bound_text(m.history) + "; last frame " + fixed(m.fit.value(fit::kPs), 2));
    if (std::isfinite(m.fit.value(fit::kPs))) return std::make_pair(m.fit.value(fit::kPs), std::string("last-frame fit"));
    return std::make_pair(m.measured_ps, std::string("tracked tip"));
  };

  // 1. Final surface dip of the standard model.
  if (standard) {
    const double v = standard->forelimb_dip_deg;
    row("final surface dip reaches approximately 25 deg (standard model, Fig. 4d)", standard->name,
        "forelimb mean dip " + fixed(v, 1) + " deg over a " + fixed(standard->forelimb_limb_width * kKmPerUnit, 2) +
            " km limb (steepest smoothed slope " + fixed(standard->forelimb_max_dip_deg, 1) + " deg)",
        "25 ± 5 deg", std::isfinite(v) ? std::optional<bool>(std::abs(v - 25) <= 5) : std::nullopt);
  } else {
    row("final surface dip approximately 25 deg (standard)", missing, "n/a", "25 ± 5 deg", std::nullopt);
  }
  // 2. Fault angle in the cover.
  if (standard) {
    const double v = standard->fault_angle_in_cover_deg;
    row("the fault propagates into the cover at approximately the basement dip (45 deg)", standard->name,
        "broken-bond line " + fixed(v, 1) + " deg", "45 ± 10 deg",
        std::isfinite(v) ? std::optional<bool>(std::abs(v - standard->dip_deg) <= 10) : std::nullopt);
  } else {
    row("fault propagates at about the basement dip (standard)", missing, "n/a", "45 ± 10 deg", std::nullopt);
  }
  // 3. Not through the whole cover. Both measures are reported; the verdict rests on the
  // broken-bond front when it was measured (it follows the zone in two dimensions where the
  // tracker's straight band loses it; docs/sweep.md), else on the tracked tip.
  if (standard) {
    const double h = standard->tip_height_fraction, fh = standard->front_height_fraction;
    const bool use_front = std::isfinite(fh);
    const bool breached = use_front ? standard->front_breached : standard->tip_breached;
    row("the fault does not propagate through the entire cover (standard)", standard->name,
        "broken-bond front at " + fixed(100 * fh, 0) + " % of the cover above the basement corner, " +
            fixed(standard->front_depth, 1) + " below the surface" +
            (standard->front_breached ? ", breached" : ", not breached") + "; tracked tip at " + fixed(100 * h, 0) +
            " %" + (standard->tip_breached ? ", breached" : ", not breached") + "; verdict on the " +
            (use_front ? "front" : "tracked tip"),
        "below the surface by more than breach_margin (" + fixed(MeasureOptions{}.breach_margin, 1) + ")",
        use_front || std::isfinite(h) ? std::optional<bool>(!breached) : std::nullopt);
  } else {
    row("fault does not cut the whole cover (standard)", missing, "n/a", "tip below the surface", std::nullopt);
  }
  // 4. Zone width against strength.
  if (weak && strong) {
    std::string measured;
    for (const CaseMeasures* m : series)
      measured += (measured.empty() ? "" : "; ") + num(m->breaking_strain) + ": " + fixed(m->zone_width * kKmPerUnit, 2) +
                  " km (1-unit threshold " + fixed(m->zone_width_threshold * kKmPerUnit, 2) + ")";
    const bool ok = std::isfinite(weak->zone_width) && std::isfinite(strong->zone_width);
    row("weaker cover gives a wider zone of deformation, stronger a narrower one", "dip 45 series",
        "surface zone width between the hinges by breaking strain: " + measured, "weakest wider than strongest",
        ok ? std::optional<bool>(weak->zone_width > strong->zone_width) : std::nullopt);
  } else {
    row("weak cover wider zone, strong narrower", missing, "n/a", "weakest wider than strongest", std::nullopt);
  }
  // 5, 6. p/s of the weakest and strongest cover. A fit with a parameter on its bound is not a
  // determined result: no verdict.
  auto determined = [](const CaseMeasures& m, double v) {
    return std::isfinite(v) && !(std::isfinite(m.history.value(fit::kPs)) && !m.history.at_bound.empty());
  };
  if (weak && strong) {
    const auto [pw, sw] = ps_of(*weak);
    const auto [ps, ss] = ps_of(*strong);
    row("weak cover: trishear-like with low p/s (~1)", weak->name,
        "p/s " + fixed(pw, 2) + " (" + sw + "); tracked tip " + fixed(weak->measured_ps, 2) + "; front " + fixed(weak->front_ps, 2), "0.5 to 1.5",
        determined(*weak, pw) ? std::optional<bool>(pw >= 0.5 && pw <= 1.5) : std::nullopt);
    row("strong cover: more rapid propagation, p/s ~2-3", strong->name,
        "p/s " + fixed(ps, 2) + " (" + ss + "); tracked tip " + fixed(strong->measured_ps, 2) + "; front " + fixed(strong->front_ps, 2), "1.5 to 3.5",
        determined(*strong, ps) ? std::optional<bool>(ps >= 1.5 && ps <= 3.5) : std::nullopt);
  } else {
    row("weak cover p/s ~1", missing, "n/a", "0.5 to 1.5", std::nullopt);
    row("strong cover p/s ~2-3", missing, "n/a", "1.5 to 3.5", std::nullopt);
  }
  // 7. Velocity transition of the strong model (Fig. 11b: window 132000-165000), measured on the
  // DEM field; the fitted trishear zone's boundary beside it.
  const VelocityWindowFit* v = strong ? first_window(*strong) : nullptr;
  if (v && (std::isfinite(v->dem_hw_boundary_dip_deg) || std::isfinite(v->hw_boundary_dip_deg))) {
    std::string measured = "DEM field: " + (std::isfinite(v->dem_hw_boundary_dip_deg)
                                                ? fixed(v->dem_hw_boundary_dip_deg, 1) + " deg " + dem_sense(*v) + " (" +
                                                      std::to_string(v->dem_boundary_rows) + " rows)"
                                                : std::string("n/a"));
    measured += "; fitted trishear zone: " + (std::isfinite(v->hw_boundary_dip_deg)
                                                  ? fixed(v->hw_boundary_dip_deg, 1) + " deg " + sense(*v) + " (apex " +
                                                        fixed(v->fit.value(fit::kApex), 1) + " deg)"
                                                  : std::string("n/a"));
    std::optional<bool> ok;
    if (std::isfinite(v->dem_hw_boundary_dip_deg))
      ok = v->dem_hw_boundary_antithetic && std::abs(v->dem_hw_boundary_dip_deg - 25) <= 10;
    row("the velocity transition zone's hanging-wall boundary dips antithetically at ~25 deg (strong model, Fig. 11b)",
        strong->name + ", window " + v->window, measured, "DEM field antithetic, 25 ± 10 deg", ok);
  } else {
    row("velocity transition hanging-wall boundary antithetic ~25 deg (strong model)",
        strong ? strong->name + (v ? ", window " + v->window : ", no displacement window") : missing,
        "n/a (no frame at the window start, no velocity fit)", "DEM field antithetic, 25 ± 10 deg", std::nullopt);
  }
  out << "\nMeasures are defined in docs/sweep.md. A symmetric trishear zone around a fault at angle f has its "
         "hanging-wall boundary at f + apex/2 from the horizontal, so with f = 45 deg an antithetic dip below "
         "45 deg needs apex > 180 deg: statement 7 cannot be met by a symmetric zone with the fault fixed at the "
         "basement dip.\n";
  return out.str();
}

}  // namespace tridem::app::study
