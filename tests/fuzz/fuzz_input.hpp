#pragma once
// What every fuzz target shares (docs/fuzzing.md): the input as a file on disk, since each reader
// takes a path as the CLI hands it one. A refusal (fuzz_readers.hpp read_or_refuse: what main()
// turns into exit status 2) returns to libFuzzer; everything else escapes the target, and
// libFuzzer reports it as a finding with the input: another exception (uncaught: abort), a
// crash, a sanitizer report, a leak, a hang (-timeout) or an allocation over -rss_limit_mb /
// -malloc_limit_mb.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace tridem::fuzz {

// A file of this process (per target and pid, in $TMPDIR or /tmp) rewritten with each input and
// removed at exit. A regular file, not a pipe or memfd: HDF5 opens, locks and seeks it.
class InputFile {
 public:
  InputFile(const std::string& name, const std::string& extension) {
    const char* tmp = std::getenv("TMPDIR");
    const std::filesystem::path dir = tmp != nullptr && *tmp != '\0' ? tmp : "/tmp";
    path_ = dir / ("tridem-fuzz-" + name + "-" + std::to_string(::getpid()) + extension);
  }
  ~InputFile() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
    std::filesystem::remove(path_.string() + ".traces.csv", ec);
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  // Writes the input (truncating) and returns the path.
  const std::filesystem::path& write(const std::uint8_t* data, std::size_t size) {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    out.close();
    if (!out) throw std::runtime_error("fuzz: cannot write " + path_.string());
    return path_;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace tridem::fuzz
