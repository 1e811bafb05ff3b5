#pragma once
// Output files are written under a temporary name beside the target and renamed into place
// only when complete, so an interrupted or failed run never leaves a file that looks finished.
#include <filesystem>
#include <functional>
#include <string>

namespace tridem::app {

class AtomicOutput {
 public:
  // Checks that the target's directory exists and is writable; throws InputError naming
  // `field` otherwise.
  AtomicOutput(std::filesystem::path target, const std::string& field);
  // The same check alone, for commands that check every output before any work.
  static void check_target(const std::filesystem::path& target, const std::string& field);
  ~AtomicOutput();  // removes the temporary file unless commit() succeeded
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  [[nodiscard]] const std::filesystem::path& temp_path() const { return temp_; }
  [[nodiscard]] const std::filesystem::path& target() const { return target_; }
  // rename temp -> target; WriteFailed (common/errors.hpp) naming the target if the OS refuses
  void commit();

  // Runs `writer(temp_path())` and commits. A WriteFailed of the writer (it names the temporary)
  // is rethrown naming the target: the user never sees the temporary's name, and the temporary
  // is removed, so nothing is left under either name.
  void write(const std::function<void(const std::filesystem::path&)>& writer);
  // The same without the commit, for outputs committed together (a run file and its sidecar).
  void write_uncommitted(const std::function<void(const std::filesystem::path&)>& writer);
  // Writes `bytes` as the whole file (write(2) and close(2), each checked: a full file system
  // or a file size limit is a WriteFailed with the OS's error) and commits.
  void write_bytes(const std::string& bytes);

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

// `bytes` as the whole file at `path`, through write(2) and close(2), each checked; WriteFailed
// naming `path` with strerror(errno) otherwise. The writer of AtomicOutput::write_bytes.
void write_whole_file(const std::filesystem::path& path, const std::string& bytes);

}  // namespace tridem::app
