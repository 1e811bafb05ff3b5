#include "report/study_report.hpp"

#include <algorithm>
#include <sstream>
#include <vector>

#include "common/errors.hpp"
#include "io/fit_record.hpp"
#include "io/hdf5.hpp"
#include "io/run_reader.hpp"
#include "plot/fit_figures.hpp"
#include "plot/study_figures.hpp"
#include "plot/sweep_ps.hpp"
#include "report/answer.hpp"
#include "report/figures.hpp"
#include "report/html.hpp"
#include "report/statements_html.hpp"
#include "study/folder.hpp"
#include "study/runner.hpp"
#include "study/statements/evaluate.hpp"
#include "version.hpp"
#include "version_commit.hpp"

namespace tridem::app::report {

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> files_with(const fs::path& folder, const std::string& extension) {
  std::vector<fs::path> out;
  for (const fs::directory_entry& e : fs::directory_iterator(folder))
    if (e.is_regular_file() && e.path().extension() == extension) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// Wide tables and preformatted text scroll inside their boxes (.table, .scroll, pre), so the
// page itself never scrolls sideways, at 1400 px as at 390 px.
constexpr const char* kStyle = R"(
body { font-family: sans-serif; margin: 1.5em auto; padding: 0 0.8em; max-width: 1300px; color: #222; line-height: 1.4; overflow-wrap: anywhere; }
h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #ccc; margin-top: 2em; }
.question { font-size: 1.15em; }
.table { overflow-x: auto; margin: 0.8em 0; }
.scroll { max-height: 36em; overflow: auto; border: 1px solid #ddd; padding: 0 0.6em; margin: 0.8em 0; }
table { border-collapse: collapse; font-size: 0.85em; overflow-wrap: normal; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.5em; text-align: left; vertical-align: top; }
th { background: #eee; }
td.num { white-space: nowrap; }
.answer h2 { margin-top: 0.6em; font-size: 1.25em; }
td.agrees { background: #d8f0d8; } td.differs { background: #f6d6d6; } td.na { background: #eee; color: #666; }
.badge { display: inline-block; padding: 0 0.4em; border-radius: 0.3em; font-weight: bold; }
.badge.agrees { background: #d8f0d8; } .badge.differs { background: #f6d6d6; }
.badge.undetermined { background: #f3ecc8; } .badge.na { background: #eee; color: #666; }
.verdicts { list-style: none; padding-left: 0; } .verdicts li { margin: 0.2em 0; }
.counts-head { margin-bottom: 0; font-weight: bold; }
.answer { display: grid; grid-template-columns: repeat(auto-fit, minmax(min(100%, 480px), 1fr)); gap: 0 1.5em; }
.figures { display: grid; grid-template-columns: repeat(auto-fit, minmax(min(100%, 420px), 1fr)); gap: 0 1.5em; align-items: start; }
figure { margin: 1em 0; } figure svg, figure img { max-width: 100%; height: auto; display: block; }
figcaption { font-size: 0.9em; color: #555; }
pre { background: #f6f6f6; padding: 0.6em; overflow-x: auto; font-size: 0.85em; }
nav ol { columns: 2 16em; }
.note { color: #a40; font-style: italic; }
)";

// The case's row of table.md (first column "case"), as measure / value pairs.
PipeTable case_measures(const fs::path& folder, const std::string& name) {
  PipeTable out;
  out.header = {"measure", "value"};
  const fs::path md = folder / "table.md";
  if (!fs::exists(md)) return out;
  std::vector<std::string> lines;
  std::istringstream in(study::read_text_file(md));
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  for (std::size_t k = 0; k < lines.size();) {
    PipeTable t;
    if (!parse_pipe_table(lines, k, t)) {
      ++k;
      continue;
    }
    if (t.header.empty() || t.header[0] != "case") continue;
    for (const auto& row : t.rows)
      if (!row.empty() && row[0] == name)
        for (std::size_t c = 1; c < t.header.size() && c < row.size(); ++c)
          out.rows.push_back({t.header[c], row[c]});
    if (!out.rows.empty()) break;
  }
  return out;
}

std::string case_id(std::size_t k) {
  return "case-" + std::to_string(k + 1);
}

// A finished case's figures: its frames, the fit overlay and misfit map of its last-frame fit
// (fit.json), the displacement vectors with the velocity fit.
std::string case_figures(ReportFigures& figures, const fs::path& dir, const std::string& name) {
  using Kind = ReportFigures::Kind;
  const fs::path run = dir / "run.h5";
  std::ostringstream h;
  h << "<div class=\"figures\">\n";
  StudyPlotOptions frames;
  frames.figure = "frames";
  h << figures.draw(Kind::raster, name + ": the stored frames (tridem plot run.h5 --figure frames)",
                    [&](const fs::path& file, double dpi) {
                      frames.png_dpi = dpi;
                      plot_study(frames, run, file);
                    });
  const fs::path fit_json = dir / "fit.json";
  if (fs::exists(fit_json)) {
    const FitRecord record = read_fit_json(fit_json, "fit file");
    const fit::Vector best = model_values(record);
    FitFigureOptions options;
    options.rms_on = fitted_observations(record.n_obs, record.frames);
    h << figures.draw(
        Kind::raster,
        name + ": the last-frame fit (fit.json) over its frame (tridem plot run.h5 --figure fit)",
        [&](const fs::path& file, double dpi) {
          if (record.mode == "velocity")
            throw input_error("fit file", fit_json.string(), "is a velocity-mode fit");
          const RunReader reader(run, "run file");
          const long step = record.frame ? *record.frame : reader.frame_steps().back();
          options.png_dpi = dpi;
          plot_run_fit_overlay(reader.load({step}, kDrawnFrameParts), step, best, record.rms,
                               options, file);
        });
    h << figures.draw(Kind::vector,
                      name + ": the fit's misfit map (tridem plot run.h5 --figure misfit)",
                      [&](const fs::path& file, double dpi) {
                        if (record.map.ps.empty())
                          throw input_error("fit file", fit_json.string(),
                                            "has no misfit map (the sweep ran tridem fit --map 0)");
                        options.png_dpi = dpi;
                        plot_misfit_map(model_map(record), best, file, options, "-o");
                      });
  } else {
    h << "<p class=\"note\">no fit.json: no fit overlay, no misfit map</p>\n";
  }
  StudyPlotOptions vectors;
  vectors.figure = "vectors";
  h << figures.draw(Kind::raster,
                    name +
                        ": incremental displacement of the first window with the best-fit "
                        "trishear zone (tridem plot run.h5 --figure vectors)",
                    [&](const fs::path& file, double dpi) {
                      vectors.png_dpi = dpi;
                      plot_study(vectors, run, file);
                    });
  h << "</div>\n";
  return h.str();
}

}  // namespace

std::string study_report_html(const fs::path& folder, const std::string& field) {
  const std::vector<std::string> cases = study::folder_cases(folder, field);
  if (cases.empty())
    throw input_error(field, folder.string(),
                      "holds no case (no cases.csv, no case directory with a case.toml)");
  std::vector<bool> complete;
  for (const std::string& name : cases)
    complete.push_back(study::run_file_complete(folder / name / "run.h5"));
  // The statements' model, from the measures of every complete run file as the sweep takes them
  // (seeds grouped as packings; the default measure options). Each run file is read here, so a
  // damaged one fails the report (exit 2) instead of turning into a note.
  std::vector<study::CaseEnsemble> ensembles = study::measure_ensembles(
      folder, study::group_seeds(folder, study::folder_case_runs(folder)), study::MeasureOptions{});
  std::erase_if(ensembles, [](const study::CaseEnsemble& e) { return e.runs.empty(); });
  const verdicts::StatementsModel statements = study::evaluate_statements(ensembles);

  ReportFigures figures;
  std::ostringstream h;
  const std::string title = folder.filename().string();
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
    << "<link rel=\"icon\" href=\"data:,\">\n<title>tridem study report: " << escape(title)
    << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n";
  h << "<h1>tridem study report: " << escape(title) << "</h1>\n";
  h << "<p class=\"question\"><strong>Question.</strong> " << escape(study_question(cases))
    << "</p>\n";
  h << "<p>" << cases.size() << " cases, " << std::count(complete.begin(), complete.end(), true)
    << " with a complete run file, in <code>"
    << escape(fs::absolute(folder).lexically_normal().string()) << "</code>.</p>\n";

  // The answer: p/s against strength and dip (figure and table), the verdict counts.
  h << "<section id=\"answer\" class=\"answer\">\n<div>\n";
  if (ensembles.empty()) {
    h << "<p class=\"note\">no finished case: no p/s, no verdicts</p>\n";
  } else {
    const SweepPs ps = sweep_ps(ensembles, folder.string());
    h << figures.draw(ReportFigures::Kind::vector,
                      "p/s against breaking strain and dip: each case the mean over its packings "
                      "with its 95 % t interval (tridem plot FOLDER)",
                      [&](const fs::path& file, double) { write_sweep_ps_figure(ps, file); });
  }
  h << "<h2 id=\"verdicts\">The paper's statements</h2>\n"
    << verdict_counts_html(statements)
    << "<p>Each link leads to the statement's row in <a href=\"#statements\">Statements</a>.</p>\n"
    << "</div>\n<div>\n";
  if (!ensembles.empty())
    h << "<h2 id=\"ps\">p/s: mean over the packings [95 % t interval]</h2>\n"
      << ps_table_html(sweep_ps(ensembles, folder.string()));
  h << "</div>\n</section>\n";

  h << "<nav><h2>Contents</h2>\n<ol>\n<li><a href=\"#cases\">Cases</a><ol>\n";
  for (std::size_t k = 0; k < cases.size(); ++k)
    h << "<li><a href=\"#" << case_id(k) << "\">" << escape(cases[k]) << "</a></li>\n";
  h << "</ol></li>\n<li><a href=\"#statements\">Statements</a></li>\n"
    << "<li><a href=\"#tables\">Tables</a></li>\n<li><a href=\"#configs\">Configs</a></li>\n"
    << "<li><a href=\"#versions\">Versions</a></li>\n</ol>\n</nav>\n";

  h << "<h2 id=\"cases\">Cases</h2>\n<p>Raster figures are PNG at " << fmt::integer(kReportDpi)
    << " dpi; charts and maps are vector (SVG) where small.</p>\n";
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string& name = cases[k];
    const fs::path dir = folder / name;
    h << "<section id=\"" << case_id(k) << "\">\n<h3>" << escape(name)
      << "</h3>\n<p>status: " << escape(study::case_status(dir)) << "</p>\n";
    if (!complete[k]) {
      const std::string stop = study::run_file_stop_reason(dir / "run.h5");
      h << "<p class=\"note\">"
        << (stop.empty() ? std::string("no complete run file")
                         : "the run blew up: " + escape(stop) +
                               " (run.h5 keeps the frames before it, complete = 0)")
        << ": no figures</p>\n</section>\n";
      continue;
    }
    try {  // the figures read the frames: damage there fails the report, naming the case
      h << case_figures(figures, dir, name);
    } catch (const InputError& e) {
      const std::string what = e.what();
      if (what.find("damaged file: ") == std::string::npos) throw;
      throw input_error("case " + name, (dir / "run.h5").string(),
                        what.substr(what.find("damaged file: ")));
    }
    const PipeTable measures = case_measures(folder, name);
    if (!measures.rows.empty())
      h << "<details><summary>measures (table.md, mean ± sd (n) over the packings)</summary>\n"
        << table_html(measures) << "</details>\n";
    h << "</section>\n";
  }

  h << "<h2 id=\"statements\">Statements</h2>\n<div class=\"scroll\">\n"
    << statements_html(statements, 2) << "</div>\n";

  h << "<h2 id=\"tables\">Tables</h2>\n";
  for (const fs::path& md : files_with(folder, ".md")) {
    if (md.filename() == "statements.md") continue;
    h << "<h3>" << escape(md.filename().string()) << "</h3>\n<div class=\"scroll\">\n"
      << markdown_html(study::read_text_file(md), 3) << "</div>\n";
  }
  for (const fs::path& csv : files_with(folder, ".csv"))
    h << "<details><summary>" << escape(csv.filename().string()) << "</summary>\n"
      << "<div class=\"scroll\">\n"
      << table_html(parse_csv(study::read_text_file(csv))) << "</div></details>\n";

  h << "<h2 id=\"configs\">Configs</h2>\n";
  for (const std::string& name : cases) {
    const fs::path toml = folder / name / "case.toml";
    h << "<details><summary>" << escape(name) << "</summary>\n"
      << (fs::exists(toml) ? "<pre>" + escape(study::read_text_file(toml)) + "</pre>\n"
                           : std::string("<p class=\"note\">no case.toml</p>\n"))
      << "</details>\n";
  }

  h << "<h2 id=\"versions\">Versions</h2>\n<ul>\n<li>tridem " << escape(kVersion)
    << "</li>\n<li>git commit: " << escape(kGitCommit)
    << "</li>\n<li>built with: " << escape(kLibraryVersions)
    << "</li>\n<li>HDF5 library at run time: " << escape(h5::library_version()) << "</li>\n</ul>\n";
  h << "<p>" << figures.drawn() << " figures (" << figures.rasters() << " PNG at "
    << fmt::integer(kReportDpi) << " dpi).</p>\n</body>\n</html>\n";
  return h.str();
}

}  // namespace tridem::app::report
