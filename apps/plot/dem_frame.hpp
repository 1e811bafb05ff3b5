#pragma once
// One DEM frame of a run file drawn in the paper's idiom (Finch et al. 2003, figs 4-11): discs
// coloured by marker bed in two alternating colours, basement blocks grey, broken bonds marked,
// equal scales (no vertical exaggeration), axes in length units and a km scale bar.
#include <filesystem>
#include <string>
#include <vector>

#include "io/run_file.hpp"
#include "plot/canvas.hpp"

namespace tridem::app {

// The paper's palette for DEM figures: two alternating bed colours, welded discs and the two
// basement blocks in greys, broken bonds dark red.
namespace dem_palette {
inline constexpr plot::Color bed_light{0.95, 0.80, 0.45, 1};
inline constexpr plot::Color bed_dark{0.30, 0.50, 0.75, 1};
inline constexpr plot::Color welded{0.45, 0.45, 0.45, 1};
// Growth beds (syn-kinematic strata): their own alternating pair, greens.
inline constexpr plot::Color growth_light{0.72, 0.88, 0.55, 1};
inline constexpr plot::Color growth_dark{0.20, 0.55, 0.30, 1};
inline constexpr plot::Color hanging_wall{0.66, 0.66, 0.66, 1};
inline constexpr plot::Color footwall{0.76, 0.76, 0.76, 1};
inline constexpr plot::Color crack{0.75, 0.05, 0.05, 1};
}  // namespace dem_palette

struct DemFramePlot {
  std::string frame = "last";  // a stored step or "last"
  int width_px = 2400;         // figure width at 300 dpi [pixels]
};

// The stored step `frame` names; InputError naming --frame (listing the stored steps) otherwise.
long resolve_frame(const RunData& run, const std::string& frame);

// Each disc's colour (an index into `palette`): its marker bed's (bed_light / bed_dark
// alternating), welded discs grey. In a layered run (RunData::layers) each layer shades its beds'
// colours by its breaking strain, the strongest layer darkest, the weakest lightest.
struct DiscColors {
  std::vector<int> index;
  std::vector<plot::Color> palette;
};
DiscColors disc_colors(const RunData& run);
// Legend entries for a layered run's shading (none for a homogeneous run).
std::vector<plot::Canvas::LegendEntry> layer_legend(const RunData& run);

// The frame's basement blocks (grey, from the stored outlines) and discs filled by marker bed in
// the two alternating bed colours, welded discs dark grey: the base of every DEM figure.
void draw_dem_discs(plot::Canvas& canvas, const RunData& run, const RunFrame& frame);
// The two alternating bed colours (for legends of figures drawn over draw_dem_discs).
plot::Color bed_color(int bed);

// Draws into `output` (format from its extension: .png, .svg, .pdf; InputError otherwise),
// written atomically.
void plot_dem_frame(const RunData& run, const DemFramePlot& options,
                    const std::filesystem::path& output);

}  // namespace tridem::app
