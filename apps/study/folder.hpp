#pragma once
// A sweep folder on disk: one directory per case (case.toml, run.h5, fit*.json, log.txt) and the
// study files written from whatever is finished: cases.csv, table.csv, table.md, packings.csv,
// velocity.csv, frames.csv, statements.md, statements.csv (docs/sweep.md). A case's packing
// k >= 2 lives in <case>/packing-<k>.
#include <filesystem>
#include <string>
#include <vector>

#include "study/cases.hpp"
#include "study/ensemble.hpp"
#include "study/measure.hpp"

namespace tridem::app::study {

// Writes `text` to `path` atomically (temporary name, then rename). InputError naming -o if the
// directory is missing or not writable.
void write_text_file(const std::filesystem::path& path, const std::string& text);
// The whole file's bytes ("" when it cannot be opened).
[[nodiscard]] std::string read_text_file(const std::filesystem::path& path);

// Creates the folder and every case directory with its case.toml. InputError naming -o (before
// any run) if a case directory's case.toml says other settings than `cases`.
void prepare_folder(const std::filesystem::path& dir, const std::vector<Case>& cases);

// The folder's cases in sweep order: cases.csv if present, else the subdirectories holding a
// case.toml, sorted by name. Throws InputError naming `field` if `dir` is not a directory.
std::vector<std::string> folder_cases(const std::filesystem::path& dir,
                                      const std::string& field = "-o");

// "finished" (run file complete, every fit file present), "fits missing" (run only), "failed"
// (the run blew up: its run file says where, run_file_stop_reason), "pending".
std::string case_status(const std::filesystem::path& case_dir);

// A case and the directories of its packings (relative to the sweep folder, packing order:
// packing_run_name).
struct CaseRuns {
  std::string name;
  std::vector<std::string> runs;
};
// The cases of a sweep with `packings` packings each.
std::vector<CaseRuns> case_runs(const std::vector<Case>& cases, int packings);
// The cases of a folder (folder_cases), each with the packings found on disk: the case directory
// and every <case>/packing-<k> holding a case.toml, by k.
std::vector<CaseRuns> folder_case_runs(const std::filesystem::path& dir);

// Cases whose runs differ only in their seed are packings of one case (a sweep over `seed`, e.g.
// a calibration's --seed 1,2,3, is an ensemble): each group becomes one case, named by its first
// member's name without the `seed=<v>` component, holding every member's runs (a run whose
// settings, seed included, repeat an earlier run's is counted once). Reads each run's case.toml.
std::vector<CaseRuns> group_seeds(const std::filesystem::path& dir,
                                  const std::vector<CaseRuns>& cases);

// The ensemble of every case: its runs with a complete run file, measured (packing k, seed).
std::vector<CaseEnsemble> measure_ensembles(const std::filesystem::path& dir,
                                            const std::vector<CaseRuns>& cases,
                                            const MeasureOptions& options);

struct FolderSummary {
  std::size_t cases = 0;     // after group_seeds
  std::size_t finished = 0;  // rows in the tables (cases with a complete run file)
  std::size_t runs = 0, finished_runs = 0;
};

// Writes cases.csv, table.csv, table.md, packings.csv, velocity.csv, frames.csv, statements.md
// and statements.csv (each atomically) of `cases` (empty: folder_case_runs): cases.csv lists
// them as given (the case directories), the tables their group_seeds ensembles.
FolderSummary write_folder_tables(const std::filesystem::path& dir, std::vector<CaseRuns> cases,
                                  const MeasureOptions& options);

}  // namespace tridem::app::study
