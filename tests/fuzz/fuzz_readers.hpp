#pragma once
// The readers of user input as the CLI calls them, one function per fuzz target (docs/fuzzing.md;
// the calls are described in fuzz_readers.cpp). Shared by the libFuzzer targets
// (tests/fuzz/fuzz_<target>.cpp) and the default suite's regression test
// (tests/apps/test_fuzz_corpus.cpp), which feeds every committed corpus input, the findings among
// them, to the same function. Each returns normally or throws what the CLI's code throws.
#include <filesystem>
#include <vector>

namespace tridem::fuzz {

namespace fs = std::filesystem;

void read_simulate_toml(const fs::path& path);       // tridem simulate --config FILE -o run.h5
void read_study_toml(const fs::path& path);          // tridem sweep --study FILE --list
void read_pairs_csv(const fs::path& path);           // tridem fit --pairs FILE
void read_traces_csv(const fs::path& path);          // tridem fit --traces FILE
void read_bed_elevations_csv(const fs::path& path);  // tridem fit --traces T --bed-elevations FILE
void read_growth_traces_csv(const fs::path& path);   // tridem fit --traces T --growth-traces FILE
void read_fit_json(const fs::path& path);            // tridem plot ... --fit FILE.json
void read_run_file(const fs::path& path);            // tridem fit RUN.h5, plot, sweep
void read_assembly_file(const fs::path& path);       // the assembly cache

// A valid traces file (two pre-growth beds, three points each) written next to `beside`
// (`beside`.traces.csv), for the flags that need --traces.
fs::path valid_traces_file(const fs::path& beside);

// Target name (its corpus folder, tests/fuzz/corpus/<name>) -> reader and file extension.
struct Reader {
  const char* name;
  void (*read)(const fs::path&);
  const char* extension;
};
const std::vector<Reader>& readers();

// Reads `path` with `reader`: true if read, false if refused as the CLI refuses bad input (what
// main() turns into exit status 2: std::invalid_argument, app::InputError among them, and CLI11's
// ParseError); anything else propagates.
bool read_or_refuse(const Reader& reader, const fs::path& path);

}  // namespace tridem::fuzz
