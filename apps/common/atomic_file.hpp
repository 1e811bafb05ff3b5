#pragma once
// Output files are written under a temporary name beside the target and renamed into place
// only when complete, so an interrupted or failed run never leaves a file that looks finished.
#include <filesystem>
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
  void commit();  // rename temp -> target

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

}  // namespace tridem::app
