#include "report/study_report.hpp"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <vector>

#include "common/errors.hpp"
#include "io/hdf5.hpp"
#include "plot/study_figures.hpp"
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

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A scratch directory for the figures, removed with the object.
struct ScratchDir {
  fs::path path;
  ScratchDir() {
    path = fs::temp_directory_path() / ("tridem-report-" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
};

// Draws one figure with the plot code into an SVG file and returns it inline, or a note saying
// why it could not be drawn (missing data is not an error of the report; damaged data is).
class Figures {
 public:
  std::string draw(const StudyPlotOptions& options, const fs::path& input,
                   const std::string& caption) {
    const fs::path file = scratch_.path / ("figure-" + std::to_string(++count_) + ".svg");
    std::string body;
    try {
      plot_study(options, input, file);
      body = inline_svg(read_text(file), "f" + std::to_string(count_) + "-");
      ++drawn_;
    } catch (const std::invalid_argument& e) {
      // (the InputError of damaged data: the caller names the case)
      if (std::string(e.what()).find("damaged file: ") != std::string::npos) throw;
      body = "<p class=\"note\">not drawn: " + escape(e.what()) + "</p>";
    }
    return "<figure>" + body + "<figcaption>" + escape(caption) + "</figcaption></figure>\n";
  }
  [[nodiscard]] int drawn() const { return drawn_; }

 private:
  ScratchDir scratch_;
  int count_ = 0, drawn_ = 0;
};

std::vector<fs::path> files_with(const fs::path& folder, const std::string& extension) {
  std::vector<fs::path> out;
  for (const fs::directory_entry& e : fs::directory_iterator(folder))
    if (e.is_regular_file() && e.path().extension() == extension) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

constexpr const char* kStyle = R"(
body { font-family: sans-serif; margin: 1.5em auto; max-width: 1300px; color: #222; line-height: 1.4; }
h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #ccc; margin-top: 2em; }
.table { overflow-x: auto; margin: 0.8em 0; }
table { border-collapse: collapse; font-size: 0.85em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.5em; text-align: left; vertical-align: top; }
th { background: #eee; }
td.agrees { background: #d8f0d8; } td.differs { background: #f6d6d6; } td.na { background: #eee; color: #666; }
figure { margin: 1em 0; } figure svg { max-width: 100%; height: auto; display: block; }
figcaption { font-size: 0.9em; color: #555; }
pre { background: #f6f6f6; padding: 0.6em; overflow-x: auto; font-size: 0.85em; }
.note { color: #a40; font-style: italic; }
)";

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

  Figures figures;
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<link rel=\"icon\" href=\"data:,\">\n<title>tridem study report: "
    << escape(folder.filename().string()) << "</title>\n<style>" << kStyle
    << "</style>\n</head>\n<body>\n";
  h << "<h1>tridem study report: " << escape(fs::absolute(folder).lexically_normal().string())
    << "</h1>\n";
  h << "<p>" << cases.size() << " cases, " << std::count(complete.begin(), complete.end(), true)
    << " with a complete run file. Tables, statements and figures as <code>tridem sweep</code> and "
       "<code>tridem plot</code> make them (docs/sweep.md).</p>\n";

  h << "<h2>Tables</h2>\n";
  for (const fs::path& md : files_with(folder, ".md")) {
    if (md.filename() == "statements.md") continue;
    h << "<h3>" << escape(md.filename().string()) << "</h3>\n" << markdown_html(read_text(md), 2);
  }
  for (const fs::path& csv : files_with(folder, ".csv"))
    h << "<details><summary>" << escape(csv.filename().string()) << "</summary>\n"
      << table_html(parse_csv(read_text(csv))) << "</details>\n";

  h << "<h2>Statements</h2>\n" << statements_html(study::evaluate_statements(ensembles), 2);

  h << "<h2>Figures</h2>\n";
  h << figures.draw(StudyPlotOptions{}, folder,
                    "p/s against breaking strain and dip: fits with one-sigma bars, "
                    "tracked-tip and broken-bond-front p/s (tridem plot FOLDER)");
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string& name = cases[k];
    const fs::path dir = folder / name;
    h << "<h3>" << escape(name) << "</h3>\n<p>status: " << escape(study::case_status(dir))
      << "</p>\n";
    if (!complete[k]) {
      const std::string stop = study::run_file_stop_reason(dir / "run.h5");
      h << "<p class=\"note\">"
        << (stop.empty() ? std::string("no complete run file")
                         : "the run blew up: " + escape(stop) +
                               " (run.h5 keeps the frames before it, complete = 0)")
        << ": no figures</p>\n";
      continue;
    }
    StudyPlotOptions frames;
    frames.figure = "frames";
    StudyPlotOptions vectors;
    vectors.figure = "vectors";
    try {  // the figures read the frames: damage there fails the report, naming the case
      h << figures.draw(frames, dir / "run.h5",
                        name + ": the stored frames (tridem plot run.h5 --figure frames)");
      h << figures.draw(
          vectors, dir / "run.h5",
          name +
              ": incremental displacement of the first window with the best-fit trishear zone "
              "(tridem plot run.h5 --figure vectors)");
    } catch (const InputError& e) {
      const std::string what = e.what();
      throw input_error("case " + name, (dir / "run.h5").string(),
                        what.substr(what.find("damaged file: ")));
    }
  }

  h << "<h2>Configs</h2>\n";
  for (const std::string& name : cases) {
    const fs::path toml = folder / name / "case.toml";
    h << "<h3>" << escape(name) << "</h3>\n"
      << (fs::exists(toml) ? "<pre>" + escape(read_text(toml)) + "</pre>\n"
                           : std::string("<p class=\"note\">no case.toml</p>\n"));
  }

  h << "<h2>Versions</h2>\n<ul>\n<li>tridem " << escape(kVersion)
    << "</li>\n<li>git commit: " << escape(kGitCommit)
    << "</li>\n<li>built with: " << escape(kLibraryVersions)
    << "</li>\n<li>HDF5 library at run time: " << escape(h5::library_version()) << "</li>\n</ul>\n";
  h << "<p>" << figures.drawn() << " figures.</p>\n</body>\n</html>\n";
  return h.str();
}

}  // namespace tridem::app::report
