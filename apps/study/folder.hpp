#pragma once
// A sweep folder on disk: one directory per case (case.toml, run.h5, fit*.json, log.txt) and the
// study files written from whatever is finished: cases.csv, table.csv, table.md, velocity.csv,
// statements.md (docs/sweep.md).
#include <filesystem>
#include <string>
#include <vector>

#include "study/cases.hpp"
#include "study/measure.hpp"

namespace tridem::app::study {

// Writes `text` to `path` atomically (temporary name, then rename). InputError naming -o if the
// directory is missing or not writable.
void write_text_file(const std::filesystem::path& path, const std::string& text);

// Creates the folder and every case directory with its case.toml. InputError naming -o (before
// any run) if a case directory's case.toml says other settings than `cases`.
void prepare_folder(const std::filesystem::path& dir, const std::vector<Case>& cases);

// The folder's cases in sweep order: cases.csv if present, else the subdirectories holding a
// case.toml, sorted by name. Throws InputError naming `field` if `dir` is not a directory.
std::vector<std::string> folder_cases(const std::filesystem::path& dir, const std::string& field = "-o");

// "finished" (run file complete, every fit file present), "fits missing" (run only), "pending".
std::string case_status(const std::filesystem::path& case_dir);

// Measures of every case whose run file is complete, in `names` order (empty: folder_cases).
std::vector<CaseMeasures> measure_folder(const std::filesystem::path& dir, std::vector<std::string> names,
                                         const MeasureOptions& options);

struct FolderSummary {
  std::size_t cases = 0;
  std::size_t finished = 0;  // rows in the tables (complete run files)
};

// Writes cases.csv, table.csv, table.md, velocity.csv and statements.md (each atomically).
FolderSummary write_folder_tables(const std::filesystem::path& dir, std::vector<std::string> names,
                                  const MeasureOptions& options);

}  // namespace tridem::app::study
