// `tridem plot INPUT -o fig.png|svg|pdf`: looks at what INPUT is and hands it to the matching
// plotter. DEM run files are drawn as one frame (apps/plot/dem_frame); other kinds of input
// (trishear output, fit results) add a row to kPlotters with their own predicate and drawer.
// `--figure fit|misfit` draws a run file's trishear fit (apps/plot/fit_figures, docs/fit.md
// "Figures").
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "commands/commands.hpp"
#include "common/errors.hpp"
#include "io/fit_record.hpp"
#include "io/run_file.hpp"
#include "io/run_reader.hpp"
#include "plot/canvas.hpp"
#include "plot/dem_frame.hpp"
#include "plot/fit_figures.hpp"
#include "plot/study_figures.hpp"

namespace tridem::app {

namespace {

namespace fs = std::filesystem;

struct PlotOptions {
  fs::path input;
  fs::path output;
  DemFramePlot dem;          // --frame, --width-px
  StudyPlotOptions study;    // sweep folders, --figure frames|vectors (plot/study_figures.hpp)
  bool frame_given = false;  // --frame on the command line (wins over the fit's own frame)
  bool full = false;         // --figure fit: the whole model width instead of the fold
  bool width_given = false;
};

// The fit to draw and the frame it belongs to. Looked for in this order: --fit FILE (JSON, or
// the /fit group of `tridem fit -o fit.h5`), the run file's /fit/<step> (or a multi-frame fit
// including that step), fit.json beside the run file. The fit's own `frame` is drawn unless
// --frame is given.
std::pair<FitRecord, long> find_fit(const PlotOptions& o, const RunReader& run) {
  std::optional<FitRecord> fit;
  std::string looked;
  const std::string& file = o.study.fit_file;
  if (!file.empty()) {
    const std::string ext = fs::path(file).extension().string();
    if (ext == ".h5" || ext == ".hdf5") {
      fit = read_fit_group(file, "fit", "--fit");
      if (!fit)
        throw input_error("--fit", file, "has no /fit group (write one with tridem fit -o fit.h5)");
    } else {
      fit = read_fit_json(file, "--fit");
    }
  }
  auto frame_of = [&](const std::optional<FitRecord>& f) {
    if (o.frame_given || !f || !f->frame) return run.resolve_frame(o.dem.frame);
    if (!run.has_frame(*f->frame))
      throw input_error("--fit", f->source,
                        "fitted frame " + std::to_string(*f->frame) + " is not stored in " +
                            o.input.string() + " (choose one with --frame)");
    return *f->frame;
  };
  long step = frame_of(fit);
  if (!fit) {
    fit = read_frame_fit(run.file(), step, "input");
    looked = "/fit/" + std::to_string(step) + " or /fit/frames_..._" + std::to_string(step) +
             " in the run file";
  }
  if (!fit) {
    const fs::path beside = o.input.parent_path() / "fit.json";
    looked += ", " + beside.string();
    std::error_code ec;
    if (fs::is_regular_file(beside, ec)) {
      fit = read_fit_json(beside, "fit.json");
      step = frame_of(fit);
    }
  }
  if (!fit)
    throw input_error("--fit", "(none)",
                      "no fit found (looked for " + looked +
                          "); run tridem fit on the run file or give --fit FILE");
  return {*fit, step};
}

void plot_fit_figure(const PlotOptions& o) {
  if (o.output.empty())
    throw input_error("-o", "\"\"", "an output figure (.png, .svg or .pdf) is required");
  (void)plot::Canvas::format_for(o.output, "-o");
  if (!is_run_file(o.input))
    throw input_error("input", o.input.string(),
                      "--figure " + o.study.figure + " needs a DEM run file");
  const RunReader reader(o.input, "input");
  const auto [record, step] = find_fit(o, reader);
  fit::Vector best = model_values(record);
  // A fit drawn at another frame than its own (--frame; or a frame of a multi-frame fit) gets the
  // slip of that frame: slip x (DEM slip of the frame / DEM slip of the fitted frame), as the
  // multi-frame fit itself models earlier frames (docs/fit.md).
  const auto& frames = reader.frames();
  if (record.frame && *record.frame != step && frames.count(*record.frame) != 0 &&
      frames.at(*record.frame).slip > 0)
    best[fit::kSlip] *= frames.at(step).slip / frames.at(*record.frame).slip;
  FitFigureOptions figure;
  figure.full = o.full;
  if (o.width_given) figure.width_px = o.dem.width_px;
  figure.rms_on = fitted_observations(record.n_obs, record.frames);
  if (o.study.figure == "fit") {
    if (record.mode == "velocity")
      throw input_error("--fit", record.source,
                        "is a velocity-mode fit (no bed model to draw; try --figure vectors)");
    plot_run_fit_overlay(reader.load({step}, kDrawnFrameParts), step, best, record.rms, figure,
                         o.output);
  } else {
    if (record.map.ps.empty())
      throw input_error("--figure", "misfit",
                        record.source +
                            " has no misfit map (tridem fit makes one unless --map 0, "
                            "with ps and apex free, not in velocity mode)");
    plot_misfit_map(model_map(record), best, o.output, figure, "-o");
  }
}

// The one frame drawn is the one read.
void plot_run_file(const PlotOptions& o) {
  const RunReader reader(o.input, "input");
  if (const std::string note = incomplete_note(reader.header(), o.input.string()); !note.empty())
    std::cerr << "tridem plot: note: " << note << '\n';
  plot_dem_frame(reader.load({reader.resolve_frame(o.dem.frame)}, kDrawnFrameParts), o.dem,
                 o.output);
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
  if (o.study.figure == "fit" || o.study.figure == "misfit") {
    std::error_code ec;
    if (fs::is_directory(o.input, ec))
      throw input_error("input", o.input.string(),
                        "--figure " + o.study.figure + " needs a DEM run file, not a folder");
    if (!fs::is_regular_file(o.input, ec))
      throw input_error("input", o.input.string(), "file does not exist");
    plot_fit_figure(o);
    return;
  }
  StudyPlotOptions study = o.study;
  if (o.width_given) study.width_px = o.dem.width_px;  // frames, vectors: the PNG's width
  if (plot_study(study, o.input, o.output)) return;
  if (o.output.empty())
    throw input_error("-o", "\"\"", "an output figure (.png, .svg or .pdf) is required");
  std::error_code ec;
  if (!fs::is_regular_file(o.input, ec))
    throw input_error("input", o.input.string(), "file does not exist");
  std::string kinds;
  for (const Plotter& p : kPlotters) {
    if (p.accepts(o.input)) {
      p.plot(o);
      return;
    }
    kinds += (kinds.empty() ? "" : "; ") + std::string(p.what);
  }
  // Say why it is not a run file (damaged, truncated, not HDF5, a path of the layout missing).
  std::string why;
  try {
    (void)RunReader(o.input, "input");
  } catch (const InputError& e) {
    const std::string prefix = "input = " + o.input.string() + ": ";
    why = std::string(e.what()).substr(std::string(e.what()).rfind(prefix, 0) == 0 ? prefix.size()
                                                                                   : 0);
  }
  throw input_error(
      "input", o.input.string(),
      "not a file tridem can plot (expected " + kinds + ")" + (why.empty() ? "" : ": " + why));
}

}  // namespace

void add_plot_command(CLI::App& root) {
  auto options = std::make_shared<PlotOptions>();
  CLI::App* cmd =
      root.add_subcommand("plot", "Draw a figure of a run file (PNG, SVG or PDF by extension)");
  cmd->add_option("input", options->input, "file to plot (a DEM run file)")->required();
  cmd->add_option("-o,--output", options->output, "figure: .png, .svg or .pdf");
  cmd->add_option("--frame", options->dem.frame, "DEM run file: stored frame step, or last")
      ->capture_default_str();
  cmd->add_option("--width-px", options->dem.width_px,
                  "figure width in pixels at 300 dpi (SVG/PDF: width-px * 72 / 300 points); "
                  "--figure fit|misfit default 1500 (a journal column); --figure frames|vectors: "
                  "the PNG's width, default 1600 (SVG/PDF stay 384 points wide)")
      ->capture_default_str();
  add_study_plot_options(*cmd, options->study);
  // The fit figures join the study's --figure choices (plot/study_figures owns the option).
  CLI::Option* figure = cmd->get_option("--figure");
  if (CLI::Validator* v = figure->get_validator(); v != nullptr)
    *v = CLI::IsMember({"auto", "frames", "vectors", "fit", "misfit", "calibration", "ps"});
  figure->description(
      "run file: frames (four frames stacked), vectors (a displacement window), fit (DEM beds with "
      "the "
      "best-fit trishear beds), misfit (the fit's (ps, apex) misfit map); a sweep folder: p/s "
      "charts, or "
      "calibration (ensemble measures against --x KEY)");
  cmd->get_option("--fit")->description(
      "fit/misfit: fit JSON (tridem fit --json) or fit.h5 (default: /fit/<frame> in the run file, "
      "else fit.json "
      "beside it); vectors: velocity fit JSON (default: fit-velocity-<a_b>.json beside the run)");
  cmd->add_flag("--full", options->full,
                "fit: draw the whole model width (default: zoomed on the fold)");
  cmd->callback([options, cmd] {
    options->frame_given = cmd->count("--frame") > 0;
    options->width_given = cmd->count("--width-px") > 0;
    run_plot(*options);
  });
}

}  // namespace tridem::app
