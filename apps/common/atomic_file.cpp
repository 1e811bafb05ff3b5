#include "common/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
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
  std::error_code ec;
  fs::rename(temp_, target_, ec);
  if (ec) throw WriteFailed(target_.string(), ec.message());
  committed_ = true;
}

void AtomicOutput::write(const std::function<void(const fs::path&)>& writer) {
  write_uncommitted(writer);
  commit();
}

void AtomicOutput::write_uncommitted(const std::function<void(const fs::path&)>& writer) {
  try {
    writer(temp_);
  } catch (const WriteFailed& e) {
    std::error_code ignored;
    fs::remove(temp_, ignored);  // frees the space at once (the destructor would, later)
    throw WriteFailed(target_.string(), e.cause);
  }
}

void AtomicOutput::write_bytes(const std::string& bytes) {
  write([&](const fs::path& temp) { write_whole_file(temp, bytes); });
}

void write_whole_file(const fs::path& path, const std::string& bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw WriteFailed(path.string(), std::strerror(errno));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : EIO;
      ::close(fd);
      throw WriteFailed(path.string(), std::strerror(error));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) throw WriteFailed(path.string(), std::strerror(errno));
}

}  // namespace tridem::app
