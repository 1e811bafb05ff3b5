// The fuzz corpus as a regression test (issue 27 part 1, docs/fuzzing.md): every committed input
// of every fuzz target (tests/fuzz/corpus/<target>/: the seeds and each finding's input) fed to
// the reader the target calls (tests/fuzz/fuzz_readers.cpp, the CLI's own calls), in the default
// build. Each must be read or refused as the CLI refuses bad input (std::invalid_argument: exit
// status 2); the findings' inputs, named finding-*, must be refused with their rule's words.
#include <catch2/catch.hpp>

#include <filesystem>
#include <map>
#include <string>

#include <CLI/CLI.hpp>

#include "fuzz_readers.hpp"
#include "simulate_test_util.hpp"

namespace fs = std::filesystem;
using tridem_test::TempDir;

namespace {

const fs::path kCorpus = fs::path(TRIDEM_SOURCE_DIR) / "tests" / "fuzz" / "corpus";

// Each finding's input (corpus file name) -> words its refusal must hold (docs/fuzzing.md).
const std::map<std::string, std::string> kFindings = {
    // 4 axes of 10 values: listed in minutes (10^4 cases resolved), millions with 2 axes more
    {"finding-10000-cases.toml",
     "[big] = 10000 cases: a study expands to at most 1000 cases (duplicates included); split it"},
    // /position of 400 million rows (and /radius) over chunks never written, in a 4 kB file: read
    // as it was, a 6.4 GB allocation, refused before it now (h5: "the dataset stores fewer
    // bytes than its extent holds", which the assembly reader words as below)
    {"finding-unstored-extent.h5", "not a tridem assembly file: dataset /position is unreadable"},
};

// Copies `input` into `dir` (the readers may write beside their input) and reads it; "" when it
// is read, the refusal's message otherwise. Another exception or a crash fails the test.
std::string read_or_refusal(const tridem::fuzz::Reader& reader, const fs::path& input,
                            const fs::path& dir) {
  const fs::path copy = dir / (input.stem().string() + reader.extension);
  fs::copy_file(input, copy, fs::copy_options::overwrite_existing);
  try {
    reader.read(copy);
  } catch (const std::invalid_argument& e) {
    return e.what();
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("every fuzz corpus input is read or refused as bad input, never anything else") {
  const TempDir dir("fuzz-corpus");
  std::size_t inputs = 0;
  for (const tridem::fuzz::Reader& reader : tridem::fuzz::readers()) {
    const fs::path folder = kCorpus / reader.name;
    REQUIRE(fs::is_directory(folder));
    std::size_t files = 0;
    for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
      INFO(reader.name << ": " << entry.path().filename().string());
      const std::string refusal = read_or_refusal(reader, entry.path(), dir.path);
      const auto finding = kFindings.find(entry.path().filename().string());
      if (finding != kFindings.end()) {
        INFO("refusal: " << refusal);
        CHECK(refusal.find(finding->second) != std::string::npos);
      }
      ++files;
    }
    CHECK(files > 0);  // every target has seeds
    inputs += files;
  }
  CHECK(inputs >= tridem::fuzz::readers().size());
}

TEST_CASE("every finding of the fuzzers is an input of the corpus") {
  for (const auto& [name, words] : kFindings) {
    bool found = false;
    for (const tridem::fuzz::Reader& reader : tridem::fuzz::readers())
      found = found || fs::exists(kCorpus / reader.name / name);
    INFO(name);
    CHECK(found);
  }
}
