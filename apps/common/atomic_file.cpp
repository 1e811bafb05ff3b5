#include "common/atomic_file.hpp"

#include <unistd.h>

#include <system_error>

#include "common/errors.hpp"

namespace tridem::app {

namespace fs = std::filesystem;

AtomicOutput::AtomicOutput(fs::path target, const std::string& field)
    : target_(std::move(target)) {
  if (target_.empty()) throw input_error(field, "\"\"", "an output path is required");
  if (fs::is_directory(target_)) throw input_error(field, target_.string(), "is a directory");
  fs::path dir = target_.parent_path();
  if (dir.empty()) dir = ".";
  if (!fs::is_directory(dir))
    throw input_error(field, target_.string(), "its directory does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    throw input_error(field, target_.string(), "its directory is not writable");
  temp_ = dir / ("." + target_.filename().string() + ".tmp." + std::to_string(::getpid()));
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
