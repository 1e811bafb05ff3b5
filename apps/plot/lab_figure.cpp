#include "plot/lab_figure.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/format.hpp"
#include "plot/chart.hpp"

namespace tridem::app::plot {

void write_lab_figure(const std::filesystem::path& output, const std::vector<LabCurve>& curves,
                      const std::vector<double>& resolutions) {
  std::vector<double> strains;
  for (const LabCurve& c : curves)
    if (std::find(strains.begin(), strains.end(), c.breaking_strain) == strains.end())
      strains.push_back(c.breaking_strain);
  const Color palette[] = {colors::black, colors::blue, colors::red, colors::green, colors::orange};
  const double pw = 150, ph = 120, ml = 46, mt = 22, gap = 40, mb = 60;
  const double width = ml + strains.size() * pw + (strains.size() - 1) * gap + 14;
  write_chart(output, width, mt + ph + mb, [&](Page& page) {
    for (std::size_t p = 0; p < strains.size(); ++p) {
      double x_max = 0, y_max = 0;
      for (const LabCurve& c : curves)
        if (c.breaking_strain == strains[p])
          for (std::size_t i = 0; i < c.strain.size(); ++i) {
            x_max = std::max(x_max, c.strain[i]);
            y_max = std::max(y_max, c.stress[i]);
          }
      const ChartFrame f{ml + p * (pw + gap),        mt, pw, ph, 0, std::max(x_max, 1e-9), 0,
                         1.1 * std::max(y_max, 1e-9)};
      draw_frame(page, f, "eps_b = " + fmt::shortest(strains[p]), "strain / eps_b",
                 p == 0 ? "stress / (K eps_b)" : "");
      const Page::Clip clip = page.clip(f.area());
      for (const LabCurve& c : curves) {
        if (c.breaking_strain != strains[p] || c.strain.empty()) continue;
        const auto k = static_cast<std::size_t>(
            std::find(resolutions.begin(), resolutions.end(), c.resolution) - resolutions.begin());
        Path path;
        path.move_to({f.X(c.strain[0]), f.Y(c.stress[0])});
        for (std::size_t i = 1; i < c.strain.size(); ++i)
          path.line_to({f.X(c.strain[i]), f.Y(c.stress[i])});
        page.stroke(path,
                    chart_stroke(palette[k % 5], 0.8,
                                 c.tension ? std::vector<double>{} : std::vector<double>{3, 2}));
      }
    }
    double x = ml;
    for (std::size_t k = 0; k < resolutions.size(); ++k, x += 70)
      draw_legend_item(page, x, mt + ph + 48,
                       {LegendItem::Kind::band,
                        {Marker::disc, true, palette[k % 5], 0},
                        "k = " + fmt::shortest(resolutions[k])});
    draw_legend_item(page, x + 10, mt + ph + 48,
                     {LegendItem::Kind::text, {}, "solid: tension, dashed: UCS (seed 1)"});
  });
}

}  // namespace tridem::app::plot
