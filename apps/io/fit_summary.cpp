// The terminal summary of `tridem fit` (docs/fit.md "Output"); numbers through the one
// formatter (common/format.hpp).
#include <string>

#include "common/format.hpp"
#include "io/fit_record.hpp"
#include "io/fit_schema.hpp"

namespace tridem::app {

namespace {

std::string pad_right(std::string s, std::size_t width) {
  if (s.size() < width) s.append(width - s.size(), ' ');
  return s;
}
std::string pad_left(std::string s, std::size_t width) {
  if (s.size() < width) s.insert(0, width - s.size(), ' ');
  return s;
}

// "  <name> <value> <sigma>  <status>": the columns of the parameter table.
std::string table_line(const std::string& name, const std::string& value, const std::string& sigma,
                       const std::string& status) {
  return "  " + pad_right(name, 10) + " " + pad_left(value, 14) + " " + pad_left(sigma, 12) + "  " +
         status + "\n";
}

}  // namespace

void print_fit_summary(std::ostream& out, const FitRecord& r) {
  out << "tridem fit: " << r.input << " (" << r.mode << " mode, " << r.n_obs << " observations)\n";
  out << table_line("parameter", "value", "sigma", "status");
  for (int i = 0; i < fit::kParamCount; ++i) {
    const auto p = static_cast<fit::Param>(i);
    if (r.mode == "velocity" && p == fit::kPs) continue;
    const FitParameter& q = r.param[i];
    const std::string sigma = q.free && std::isfinite(q.sigma) ? fmt::general(q.sigma, 4) : "-";
    const std::string status =
        q.free ? "free [" + fmt::general(q.lower, 6) + ", " + fmt::general(q.upper, 6) + "]"
               : "fixed";
    out << table_line(fit_schema::param_key(p), fmt::general(q.value, 6), sigma, status);
  }
  out << "  rms misfit " << fmt::general(r.rms, 4) << " (length units), " << r.evaluations
      << " evaluations, " << fmt::fixed(r.seconds, 2) << " s (global stage "
      << fmt::fixed(r.global_seconds, 2) << " s)\n";
  if (r.converged)
    out << "  converged after " << r.iterations << " iterations: " << r.termination << '\n';
  else
    out << "  WARNING: not converged after " << r.iterations << " iterations (" << r.termination
        << "): not a minimum; no sigma, no p/s profile\n";
  if (r.converged && !r.covariance_ok)
    out << "  one-sigma unavailable (the Jacobian is rank-deficient at the best fit)\n";
  for (const std::string& name : r.at_bound)
    out << "  " << name << " sits on its bound: its sigma is not a confidence interval\n";
  if (r.frames.size() == 1 && r.param[fit::kPs].free &&
      (r.param[fit::kTipX].free || r.param[fit::kTipY].free))
    out << "  one frame: p/s trades against the initial tip along the fault; --frame all fits the "
           "whole history (docs/fit.md)\n";
  if (!r.profile.ps.empty()) {
    out << "  p/s profile (others re-fitted on " << r.profile.points << " observations): p/s -> rms"
        << " (* node not converged)\n   ";
    for (std::size_t k = 0; k < r.profile.ps.size(); ++k) {
      const bool unconverged = k < r.profile.converged.size() && !r.profile.converged[k];
      const double rms = k < r.profile.rms.size() ? r.profile.rms[k] : NAN;
      out << " " << fmt::general(r.profile.ps[k], 3) << ":" << fmt::general(rms, 4)
          << (unconverged ? "*" : "");
    }
    out << '\n';
    if (r.profile.improved)
      out << "  the profile found a lower misfit than the first best fit: the fit was restarted "
             "there\n";
  }
  if (!r.map.ps.empty())
    out << "  misfit map on " << r.map.points << " observations"
        << (r.map_improved ? "; it found a lower misfit: the fit was restarted there" : "") << '\n';
  if (r.minima.size() > 1) {
    out << "  " << r.minima.size() << " distinct minima (p/s:rms):";
    for (const FitMinimumRecord& m : r.minima)
      out << " " << fmt::general(m.ps, 3) << ":" << fmt::general(m.rms, 5);
    out << (r.ambiguous ? " AMBIGUOUS (second within 5 % of the best rms)" : "") << '\n';
  }
  if (r.bootstrap.resamples > 0 && !r.bootstrap.ps.ci68.empty()) {
    const FitBootstrapRecord& b = r.bootstrap;
    out << "  bootstrap (" << b.resamples << " " << b.method << " resamples of " << b.groups
        << " groups): p/s median " << fmt::general(b.ps.median, 4) << ", 68 % ["
        << fmt::general(b.ps.ci68[0], 4) << ", " << fmt::general(b.ps.ci68[1], 4) << "], 95 % ["
        << fmt::general(b.ps.ci95[0], 4) << ", " << fmt::general(b.ps.ci95[1], 4) << "]\n";
  }
}

}  // namespace tridem::app
