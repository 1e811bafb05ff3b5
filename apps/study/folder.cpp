#include "study/folder.hpp"

#include "study/estimator_tables.hpp"
#include "study/estimators.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "study/estimator_tables.hpp"
#include "study/estimators.hpp"
#include "study/runner.hpp"
#include "study/statements.hpp"
#include "study/tables.hpp"

namespace tridem::app::study {

namespace fs = std::filesystem;

void write_text_file(const fs::path& path, const std::string& text) {
  AtomicOutput(path, "-o").write_bytes(text);
}

std::string read_text_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void prepare_folder(const fs::path& output, const std::vector<Case>& cases) {
  std::error_code ec;
  // The folder itself is made here, not the directories above it: a mistyped parent is an error,
  // as for every other output.
  const fs::path folder = output.has_filename() ? output : output.parent_path();  // "out/" is "out"
  const fs::path parent = folder.parent_path().empty() ? fs::path(".") : folder.parent_path();
  if (!fs::is_directory(parent, ec))
    throw input_error("-o", output.string(), "its directory does not exist");
  fs::create_directory(output, ec);
  if (!fs::is_directory(output))
    throw input_error("-o", output.string(), "cannot create the sweep folder");
  for (const Case& c : cases) {
    const fs::path dir = output / c.name;
    const fs::path toml = dir / "case.toml";
    const std::string text = case_config_toml(c);
    if (fs::exists(toml)) {
      if (read_text_file(toml) != text)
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
  if (!fs::is_directory(dir, ec))
    throw input_error(field, dir.string(), "not a sweep folder (no such directory)");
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
    if (e.is_directory() && fs::exists(e.path() / "case.toml"))
      names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string case_status(const fs::path& case_dir) {
  if (!run_file_complete(case_dir / "run.h5"))
    return run_file_stop_reason(case_dir / "run.h5").empty() ? "pending" : "failed";
  // A folder's tables read whichever estimators' fits are there; `ls` and the study's estimator
  // are always required.
  for (const fs::path& f :
       required_fit_files(case_dir, {estimators().front(), estimator(kStudyEstimator, "case")}))
    if (!fs::exists(f)) return "fits missing";
  return "finished";
}

std::vector<CaseRuns> case_runs(const std::vector<Case>& cases, int packings) {
  std::vector<CaseRuns> out;
  for (const Case& c : cases) {
    CaseRuns r{c.name, {}};
    for (int k = 1; k <= (c.packings > 0 ? c.packings : packings); ++k)
      r.runs.push_back(packing_run_name(c.name, k));
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<CaseRuns> folder_case_runs(const fs::path& dir) {
  std::vector<CaseRuns> out;
  for (const std::string& name : folder_cases(dir)) {
    CaseRuns r{name, {name}};
    std::vector<int> packings;
    std::error_code ec;
    if (fs::is_directory(dir / name, ec))
      for (const fs::directory_entry& e : fs::directory_iterator(dir / name)) {
        const std::string f = e.path().filename().string();
        if (!e.is_directory() || f.rfind("packing-", 0) != 0 || !fs::exists(e.path() / "case.toml"))
          continue;
        const std::string k = f.substr(8);
        if (!k.empty() && k.find_first_not_of("0123456789") == std::string::npos)
          packings.push_back(std::stoi(k));
      }
    std::sort(packings.begin(), packings.end());
    for (int k : packings)
      if (k >= 2) r.runs.push_back(packing_run_name(name, k));
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<CaseEnsemble> measure_ensembles(const fs::path& dir, const std::vector<CaseRuns>& cases,
                                            const MeasureOptions& o) {
  std::vector<CaseEnsemble> out;
  for (const CaseRuns& c : cases) {
    CaseEnsemble e{c.name, static_cast<int>(c.runs.size()), {}};
    for (std::size_t k = 0; k < c.runs.size(); ++k) {
      if (!run_file_complete(dir / c.runs[k] / "run.h5")) continue;
      CaseMeasures m = measure_case(dir / c.runs[k], c.name, o);
      m.packing = static_cast<int>(k) + 1;
      e.runs.push_back(std::move(m));
    }
    out.push_back(std::move(e));
  }
  return out;
}

namespace {

// A run's case.toml settings without its first line (the comment naming the case), and without
// its `seed` line when `drop_seed`.
std::string run_settings(const fs::path& run_dir, bool drop_seed) {
  std::istringstream in(read_text_file(run_dir / "case.toml"));
  std::string line, text;
  std::getline(in, line);
  while (std::getline(in, line))
    if (!(drop_seed && line.rfind("seed = ", 0) == 0)) text += line + '\n';
  return text;
}

// A case name without its `seed=<v>` component ("seeds" if nothing else is left).
std::string name_without_seed(const std::string& name) {
  std::string out, part;
  std::istringstream in(name);
  while (std::getline(in, part, ','))
    if (part.rfind("seed=", 0) != 0) out += (out.empty() ? "" : ",") + part;
  return out.empty() ? "seeds" : out;
}

}  // namespace

std::vector<CaseRuns> group_seeds(const fs::path& dir, const std::vector<CaseRuns>& cases) {
  std::vector<CaseRuns> out;
  std::vector<std::string> keys;               // settings without the seed, per output case
  std::vector<std::vector<std::string>> seen;  // settings with the seed of its runs
  std::vector<int> members;
  for (const CaseRuns& c : cases) {
    const std::string key = run_settings(dir / c.name, true);
    const auto at = std::find(keys.begin(), keys.end(), key);
    const std::size_t g = static_cast<std::size_t>(at - keys.begin());
    if (at == keys.end())
      keys.push_back(key), out.push_back(CaseRuns{c.name, {}}), seen.emplace_back(),
          members.push_back(0);
    ++members[g];
    for (const std::string& run : c.runs) {
      const std::string settings = run_settings(dir / run, false);
      if (std::find(seen[g].begin(), seen[g].end(), settings) != seen[g].end())
        continue;  // the same run twice
      seen[g].push_back(settings);
      out[g].runs.push_back(run);
    }
  }
  for (std::size_t g = 0; g < out.size(); ++g)
    if (members[g] > 1) out[g].name = name_without_seed(out[g].name);
  return out;
}

FolderSummary write_folder_tables(const fs::path& dir, std::vector<CaseRuns> cases,
                                  const MeasureOptions& o) {
  if (cases.empty()) cases = folder_case_runs(dir);
  // cases.csv lists the case directories (what folder_cases reads back); the tables group them.
  std::ostringstream list;
  list << "case,status,packings,packings_finished\n";
  for (const CaseRuns& c : cases) {
    int finished = 0, complete = 0, failed = 0;
    for (const std::string& run : c.runs) {
      const std::string status = case_status(dir / run);
      finished += status == "finished";
      failed += status == "failed";
      complete += status == "finished" || status == "fits missing";
    }
    const int n = static_cast<int>(c.runs.size());
    // A packing that blew up fails its case: rerunning gives the same blow-up.
    const std::string status = failed > 0      ? "failed"
                               : finished == n ? "finished"
                               : complete == n ? "fits missing"
                                               : "pending";
    list << '"' << c.name << "\"," << status << ',' << n << ',' << finished << '\n';
  }
  write_text_file(dir / "cases.csv", list.str());

  const std::vector<CaseRuns> grouped = group_seeds(dir, cases);
  FolderSummary summary;
  summary.cases = grouped.size();
  for (const CaseRuns& c : grouped) summary.runs += c.runs.size();
  std::vector<CaseEnsemble> ensembles = measure_ensembles(dir, grouped, o);
  for (const CaseEnsemble& e : ensembles) {
    summary.finished += !e.runs.empty();
    summary.finished_runs += e.runs.size();
  }
  std::erase_if(ensembles, [](const CaseEnsemble& e) { return e.runs.empty(); });
  write_text_file(dir / "table.csv", table_csv(ensembles));
  write_text_file(dir / "table.md", table_markdown(ensembles));
  write_text_file(dir / "packings.csv", packings_csv(ensembles));
  write_text_file(dir / "velocity.csv", velocity_csv(ensembles));
  write_text_file(dir / "frames.csv", frames_csv(ensembles));
  write_text_file(dir / "estimators.csv", estimators_csv(ensembles));
  write_text_file(dir / "estimator-runs.csv", estimator_runs_csv(ensembles));
  write_text_file(dir / "estimators.md", estimators_markdown(ensembles));
  write_text_file(dir / "statements.md", statements_markdown(ensembles));
  write_text_file(dir / "statements.csv", statements_csv(ensembles));
  return summary;
}

}  // namespace tridem::app::study
