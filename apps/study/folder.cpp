#include "study/folder.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "study/runner.hpp"
#include "study/tables.hpp"

namespace tridem::app::study {

namespace fs = std::filesystem;

void write_text_file(const fs::path& path, const std::string& text) {
  AtomicOutput out(path, "-o");
  {
    std::ofstream f(out.temp_path());
    f << text;
    if (!f) throw std::runtime_error("cannot write " + out.temp_path().string());
  }
  out.commit();
}

namespace {

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

void prepare_folder(const fs::path& output, const std::vector<Case>& cases) {
  std::error_code ec;
  // The folder itself is made here, not the directories above it: a mistyped parent is an error,
  // as for every other output.
  const fs::path folder = output.has_filename() ? output : output.parent_path();  // "out/" is "out"
  const fs::path parent = folder.parent_path().empty() ? fs::path(".") : folder.parent_path();
  if (!fs::is_directory(parent, ec)) throw input_error("-o", output.string(), "its directory does not exist");
  fs::create_directory(output, ec);
  if (!fs::is_directory(output)) throw input_error("-o", output.string(), "cannot create the sweep folder");
  for (const Case& c : cases) {
    const fs::path dir = output / c.name;
    const fs::path toml = dir / "case.toml";
    const std::string text = case_config_toml(c);
    if (fs::exists(toml)) {
      if (read_text(toml) != text)
        throw input_error("-o", dir.string(),
                          "this case directory was made with other settings (" + toml.string() +
                              "); use a new output folder or remove the case");
      continue;
    }
    fs::create_directories(dir, ec);
    write_text_file(toml, text);
  }
}

std::vector<std::string> folder_cases(const fs::path& dir, const std::string& field) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw input_error(field, dir.string(), "not a sweep folder (no such directory)");
  std::vector<std::string> names;
  std::ifstream list(dir / "cases.csv");
  if (list) {
    std::string line;
    std::getline(list, line);  // header
    while (std::getline(list, line)) {
      // case names hold commas, so the name is quoted in the file
      if (line.empty()) continue;
      if (line.front() == '"') {
        const auto end = line.find('"', 1);
        names.push_back(line.substr(1, end - 1));
      } else {
        names.push_back(line.substr(0, line.find(',')));
      }
    }
    return names;
  }
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    if (e.is_directory() && fs::exists(e.path() / "case.toml")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string case_status(const fs::path& case_dir) {
  if (!run_file_complete(case_dir / "run.h5")) return "pending";
  for (const fs::path& f : required_fit_files(case_dir))
    if (!fs::exists(f)) return "fits missing";
  return "finished";
}

std::vector<CaseMeasures> measure_folder(const fs::path& dir, std::vector<std::string> names, const MeasureOptions& o) {
  if (names.empty()) names = folder_cases(dir);
  std::vector<CaseMeasures> rows;
  for (const std::string& name : names)
    if (run_file_complete(dir / name / "run.h5")) rows.push_back(measure_case(dir / name, name, o));
  return rows;
}

FolderSummary write_folder_tables(const fs::path& dir, std::vector<std::string> names, const MeasureOptions& o) {
  if (names.empty()) names = folder_cases(dir);
  std::ostringstream list;
  list << "case,status\n";
  for (const std::string& name : names) list << '"' << name << "\"," << case_status(dir / name) << '\n';
  write_text_file(dir / "cases.csv", list.str());

  const std::vector<CaseMeasures> rows = measure_folder(dir, names, o);
  write_text_file(dir / "table.csv", table_csv(rows));
  write_text_file(dir / "table.md", table_markdown(rows));
  write_text_file(dir / "velocity.csv", velocity_csv(rows));
  write_text_file(dir / "statements.md", statements_markdown(rows));
  return FolderSummary{names.size(), rows.size()};
}

}  // namespace tridem::app::study
