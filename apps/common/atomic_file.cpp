#include "common/atomic_file.hpp"

#include <unistd.h>

#include <system_error>

#include "common/errors.hpp"

namespace tridem::app {

namespace fs = std::filesystem;

namespace {

fs::path directory_of(const fs::path& target) {
  const fs::path dir = target.parent_path();
  return dir.empty() ? fs::path(".") : dir;
}

}  // namespace

void AtomicOutput::check_target(const fs::path& target, const std::string& field) {
  if (target.empty()) throw input_error(field, "\"\"", "an output path is required");
  if (fs::is_directory(target)) throw input_error(field, target.string(), "is a directory");
  const fs::path dir = directory_of(target);
  if (!fs::is_directory(dir))
    throw input_error(field, target.string(), "its directory does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    throw input_error(field, target.string(), "its directory is not writable");
}

AtomicOutput::AtomicOutput(fs::path target, const std::string& field) : target_(std::move(target)) {
  check_target(target_, field);
  std::string name = ".";
  name += target_.filename().string();
  name += ".tmp.";
  name += std::to_string(::getpid());
  temp_ = directory_of(target_) / name;
}

AtomicOutput::~AtomicOutput() {
  if (!committed_) {
    std::error_code ignored;
    fs::remove(temp_, ignored);
  }
}

void AtomicOutput::commit() {
  fs::rename(temp_, target_);
  committed_ = true;
}

}  // namespace tridem::app
