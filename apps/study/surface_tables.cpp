// table.md's "Overhangs and scarps" section (docs/sweep.md "Overhangs and scarps"): per case, how
// many runs end with an overhang, the overhangs' width, and the tallest void and the scarp with the
// 95 % t interval of their mean over the packings.
#include <cmath>
#include <functional>
#include <sstream>

#include "common/format.hpp"
#include "study/tables.hpp"

namespace tridem::app::study {

namespace {

Stats stats_over(const CaseEnsemble& e, const std::function<double(const CaseMeasures&)>& get) {
  std::vector<double> v;
  for (const CaseMeasures& m : e.runs) v.push_back(get(m));
  return stats_of(v);
}

// mean [95 % t interval of the mean, n - 1 df] (n); one run: its value (1).
std::string mean_interval(const Stats& s, int decimals) {
  if (s.n == 0) return "n/a";
  if (s.n == 1) return fmt::fixed(s.mean, decimals) + " (1)";
  const verdicts::Interval ci = verdicts::t_interval(s, 0.95);
  return fmt::fixed(s.mean, decimals) + " [" + fmt::fixed(ci.lo, decimals) + ", " +
         fmt::fixed(ci.hi, decimals) + "] (" + std::to_string(s.n) + ")";
}

}  // namespace

std::string overhang_markdown(const std::vector<CaseEnsemble>& cases) {
  std::ostringstream out;
  out << "\n## Overhangs and scarps\n\n"
         "The last frame of each run along vertical lines 0.1 r_min apart (docs/sweep.md "
         "\"Overhangs and scarps\"): `overhang`, the runs with a line where a disc of the largest "
         "radius fits in a void under the cover, of the runs measured; `overhang_width`, those "
         "lines' total extent (mean ± sd over the runs with an overhang); `max_void_height`, the "
         "tallest void between two discs on a line (pores: up to ~3 r_max); `scarp_dip_deg`, the "
         "steepest chord of the top over 6 units (a settled flat top: ~10 deg). Mean [95 % t "
         "interval of the mean] (n). Lengths in model units (1 unit = 250 m).\n\n"
         "| case | overhang | overhang_width | max_void_height | scarp_dip_deg |\n"
         "|---|---|---|---|---|\n";
  for (const CaseEnsemble& e : cases) {
    if (e.runs.empty()) continue;
    int measured = 0, with = 0;
    std::vector<double> widths;
    for (const CaseMeasures& m : e.runs) {
      if (m.voids.lines == 0) continue;
      ++measured;
      if (m.voids.overhang()) ++with, widths.push_back(m.voids.overhang_width);
    }
    const Stats w = stats_of(widths);
    out << "| " << e.name << " | " << with << " of " << measured << " | "
        << (w.n == 0 ? std::string("-") : fmt::plus_minus(w.mean, w.sd, 1)) << " | "
        << mean_interval(
               stats_over(e, [](const CaseMeasures& m) { return m.voids.max_void_height; }), 2)
        << " | "
        << mean_interval(stats_over(e, [](const CaseMeasures& m) { return m.voids.scarp_dip_deg; }),
                         1)
        << " |\n";
  }
  return out.str();
}

}  // namespace tridem::app::study
