#pragma once
// Helpers of the failure tests (test_failures*.cpp): `tridem` under a shell's limits (ulimit -f,
// ulimit -v), started in the background to receive a signal, and a small tmpfs to fill.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "simulate_test_util.hpp"

namespace failure_test {

namespace fs = std::filesystem;
using tridem_test::Result;
using tridem_test::slurp;

// `tridem <args>` in `dir` through bash after `limits` (e.g. "ulimit -f 400; trap '' XFSZ"):
// the limits apply to tridem alone, in a subshell. Its stderr is captured through a pipe (a file
// size limit would refuse tridem's own writes to a file); stdout goes to /dev/null.
inline Result run_limited(const fs::path& dir, const std::string& limits, const std::string& args) {
  const fs::path script = dir / ".limited.sh", err = dir / ".stderr.txt";
  {
    std::ofstream s(script);
    s << "cd '" << dir.string() << "' || exit 99\n"
      << "err=$( (" << limits << "\n exec '" TRIDEM_EXE "' " << args
      << " > /dev/null < /dev/null) 2>&1; printf '\\n%d' $?)\n"
      << "printf '%s' \"${err%$'\\n'*}\" > '" << err.string() << "'\n"
      << "exit \"${err##*$'\\n'}\"\n";
  }
  const int raw = std::system(("bash '" + script.string() + "'").c_str());
  Result r{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, "", slurp(err)};
  fs::remove(script);
  fs::remove(err);
  return r;
}

// `tridem <args>` started in `dir` (stderr to dir/.stderr.txt); its pid. A process of its own
// (exec'd by bash), so a signal sent to it reaches tridem itself.
inline pid_t start_tridem(const fs::path& dir, const std::string& args) {
  const std::string cmd = "cd '" + dir.string() + "' && exec '" TRIDEM_EXE "' " + args +
                          " > /dev/null 2> '" + (dir / ".stderr.txt").string() + "' < /dev/null";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/bash", "bash", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

struct Exit {
  bool exited = false;  // returned from main (false: killed by a signal)
  int status = -1;      // exit status, or the signal that killed it
  std::string err;      // its stderr
};

inline Exit wait_tridem(pid_t pid, const fs::path& dir) {
  int raw = 0;
  while (::waitpid(pid, &raw, 0) < 0) {
  }
  Exit e;
  e.exited = WIFEXITED(raw);
  e.status = e.exited ? WEXITSTATUS(raw) : WTERMSIG(raw);
  e.err = slurp(dir / ".stderr.txt");
  fs::remove(dir / ".stderr.txt");
  return e;
}

// Waits (up to `seconds`) until `file` exists; false if it never did.
inline bool wait_for(const fs::path& file, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  std::error_code ec;
  while (!fs::exists(file, ec)) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

// A tmpfs of `size` ("256k") mounted on a fresh directory, unmounted with the object; mounted()
// false where mounting is refused (no root, a container without CAP_SYS_ADMIN).
class SmallTmpfs {
 public:
  SmallTmpfs(const fs::path& dir, const std::string& size) : dir_(dir) {
    fs::create_directories(dir_);
    mounted_ = std::system(("mount -t tmpfs -o size=" + size + " tmpfs '" + dir_.string() +
                            "' > /dev/null 2>&1")
                               .c_str()) == 0;
  }
  ~SmallTmpfs() {
    if (mounted_) (void)std::system(("umount '" + dir_.string() + "' > /dev/null 2>&1").c_str());
  }
  SmallTmpfs(const SmallTmpfs&) = delete;
  SmallTmpfs& operator=(const SmallTmpfs&) = delete;
  [[nodiscard]] bool mounted() const { return mounted_; }
  // Fills what is left with one file (written until the file system refuses).
  void fill() const {
    (void)std::system(
        ("dd if=/dev/zero of='" + (dir_ / "filler").string() + "' bs=4k > /dev/null 2>&1").c_str());
  }

 private:
  fs::path dir_;
  bool mounted_ = false;
};

// Names of the entries of `dir`, sorted.
inline std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace failure_test
