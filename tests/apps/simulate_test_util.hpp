#pragma once
// Helpers of the simulate/plot CLI tests: run the built `tridem` in a directory, read files.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace tridem_test {

struct Result {
  int status;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh directory under the system temp dir, removed with the object.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& name) {
    path = std::filesystem::temp_directory_path() /
           ("tridem-test-simulate-" + std::to_string(::getpid()) + "-" + name);
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

// Shared assembly cache for the whole test binary (small assemblies settle in well under 1 s).
inline const std::filesystem::path& cache_dir() {
  static const TempDir dir("assembly-cache");
  return dir.path;
}

// A small model that breaks bonds within a few thousand steps (large slip per step).
inline std::string small_run() {
  return "simulate --particles 300 --cover-thickness 10 --steps 4000 --slip-per-step 5e-4 "
         "--frames 1000,3000 --windows 500_2500,3000_4000 --tip-every 250 --assembly-cache '" +
         cache_dir().string() + "'";
}

// `tridem <args>` with `dir` as the working directory; stdout and stderr captured.
inline Result run_tridem(const std::filesystem::path& dir, const std::string& args) {
  const std::filesystem::path out = dir / ".stdout.txt", err = dir / ".stderr.txt";
  const std::string cmd = "cd '" + dir.string() + "' && '" TRIDEM_EXE "' " + args + " > '" +
                          out.string() + "' 2> '" + err.string() + "' < /dev/null";
  const int raw = std::system(cmd.c_str());
  Result r{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out), slurp(err)};
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

}  // namespace tridem_test
