// `tridem plot INPUT -o fig.png|svg|pdf`: looks at what INPUT is and hands it to the matching
// plotter. DEM run files are drawn as one frame (apps/plot/dem_frame); other kinds of input
// (trishear output, fit results) add a row to kPlotters with their own predicate and drawer.
#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "common/errors.hpp"
#include "io/run_file.hpp"
#include "plot/dem_frame.hpp"
#include "plot_study.hpp"

namespace tridem::app {

namespace {

namespace fs = std::filesystem;

struct PlotOptions {
  fs::path input;
  fs::path output;
  DemFramePlot dem;  // --frame, --width-px
  StudyPlotOptions study;  // sweep folders, --figure frames|vectors (plot_study.hpp)
};

void plot_run_file(const PlotOptions& o) {
  const RunData run = read_run_file(o.input, "input");
  plot_dem_frame(run, o.dem, o.output);
}

struct Plotter {
  const char* what;
  bool (*accepts)(const fs::path&);
  void (*plot)(const PlotOptions&);
};

// First match wins.
const Plotter kPlotters[] = {
    {"a DEM run file (tridem simulate)", is_run_file, plot_run_file},
};

void run_plot(const PlotOptions& o) {
  if (plot_study(o.study, o.input, o.output)) return;
  if (o.output.empty()) throw input_error("-o", "\"\"", "an output figure (.png, .svg or .pdf) is required");
  std::error_code ec;
  if (!fs::is_regular_file(o.input, ec)) throw input_error("input", o.input.string(), "file does not exist");
  std::string kinds;
  for (const Plotter& p : kPlotters) {
    if (p.accepts(o.input)) {
      p.plot(o);
      return;
    }
    kinds += (kinds.empty() ? "" : "; ") + std::string(p.what);
  }
  throw input_error("input", o.input.string(), "not a file tridem can plot (expected " + kinds + ")");
}

}  // namespace

void add_plot_command(CLI::App& root) {
  auto options = std::make_shared<PlotOptions>();
  CLI::App* cmd = root.add_subcommand("plot", "Draw a figure of a run file (PNG, SVG or PDF by extension)");
  cmd->add_option("input", options->input, "file to plot (a DEM run file)")->required();
  cmd->add_option("-o,--output", options->output, "figure: .png, .svg or .pdf");
  cmd->add_option("--frame", options->dem.frame, "DEM run file: stored frame step, or last")->capture_default_str();
  cmd->add_option("--width-px", options->dem.width_px, "figure width in pixels at 300 dpi (SVG/PDF: width-px * 72 / 300 points)")
      ->capture_default_str();
  add_study_plot_options(*cmd, options->study);
  cmd->callback([options] { run_plot(*options); });
}

}  // namespace tridem::app
