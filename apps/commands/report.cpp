// `tridem report STUDY_FOLDER -o report.html`: one self-contained HTML page of a sweep folder
// (apps/report/study_report), written atomically.
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "commands/commands.hpp"
#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "report/study_report.hpp"

namespace tridem::app {

namespace {

namespace fs = std::filesystem;

struct ReportOptions {
  fs::path folder;
  fs::path output;
};

void run_report(const ReportOptions& o) {
  const std::string ext = o.output.extension().string();
  if (ext != ".html" && ext != ".htm")
    throw input_error("-o", o.output.string(), "the report must end in .html or .htm");
  AtomicOutput out(o.output, "-o");
  out.write_bytes(report::study_report_html(o.folder, "STUDY_FOLDER"));
}

}  // namespace

void add_report_command(CLI::App& root) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* cmd = root.add_subcommand("report",
                                      "Write one self-contained HTML page of a sweep folder: "
                                      "tables, statements, figures, configs, versions");
  cmd->add_option("STUDY_FOLDER", o->folder, "sweep folder (tridem sweep -o)")->required();
  cmd->add_option("-o,--output", o->output, "the page: report.html")->required();
  cmd->callback([o] { run_report(*o); });
}

}  // namespace tridem::app
