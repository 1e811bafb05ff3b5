// Fit records in files (io/fit_record.hpp): -o fit.json | fit.h5, and a run file's /fit/<name>,
// stored in place. What a record's group holds is io/fit_record.cpp's.
#include <fcntl.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <thread>

#include "common/atomic_file.hpp"
#include "common/errors.hpp"
#include "io/fit_hdf5.hpp"
#include "io/fit_record.hpp"
#include "io/hdf5.hpp"

namespace tridem::app {

namespace fs = std::filesystem;

namespace {

// Runs `read`; HDF5 errors (damaged, a group or attribute of the wrong kind) become an InputError
// naming `field` and the file.
template <class Read>
auto explain_fit_errors(const std::string& file, const std::string& field, Read read) {
  try {
    return read();
  } catch (const h5::Error& e) {
    if (e.damaged()) throw input_error(field, file, h5::damage_text(e, file));
    throw input_error(field, file, std::string("cannot read its fit records: ") + e.what());
  }
}

// Runs `read` on `file` opened for reading; HDF5 errors as explain_fit_errors, and a file that
// is missing or not HDF5.
template <class Read>
auto read_fit_hdf5(const fs::path& file, const std::string& field, Read read) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw input_error(field, file.string(), "file does not exist");
  return explain_fit_errors(file.string(), field, [&] {
    const h5::File f(file.string(), h5::File::Mode::read);
    return read(f);
  });
}

std::optional<FitRecord> stored_fit(const h5::Group& f, const std::string& group,
                                    const std::string& field) {
  if (!f.exists(group)) return std::nullopt;
  return read_group(f.open_group(group), f.file_name() + ":/" + group, field);
}

// A store's staging name: readers look for /fit/<step> and /fit/frames_..., never for these.
constexpr const char* kStagingPrefix = ".incomplete-";

// The run file opened for writing. HDF5 locks a file while any program has it open; a store
// waits up to ~5 s for another one's store (milliseconds) to end.
h5::File open_for_store(const fs::path& run_file) {
  for (int attempt = 0;; ++attempt) {
    try {
      return h5::File(run_file.string(), h5::File::Mode::read_write);
    } catch (const h5::Error& e) {
      if (e.cause == h5::kLocked && attempt < 50) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        continue;
      }
      const std::string why = e.damaged() ? h5::damage_text(e, run_file.string())
                              : e.cause == h5::kLocked || e.cause == h5::kOpenForWrite
                                  ? e.cause
                                  : std::string(e.what());
      throw input_error("RUN", run_file.string(),
                        "cannot store the fit in the run file: " + why +
                            " (--no-store fits without storing; -o keeps the result in a file)");
    }
  }
}

}  // namespace

std::optional<FitRecord> read_fit_group(const fs::path& file, const std::string& group,
                                        const std::string& field) {
  return read_fit_hdf5(file, field, [&](const h5::File& f) { return stored_fit(f, group, field); });
}

std::optional<FitRecord> read_frame_fit(const h5::Group& f, long step, const std::string& field) {
  return explain_fit_errors(f.file_name(), field, [&]() -> std::optional<FitRecord> {
    if (auto single = stored_fit(f, "fit/" + std::to_string(step), field)) return single;
    const std::vector<std::string> names =
        f.exists("fit") ? f.open_group("fit").children() : std::vector<std::string>{};
    for (const std::string& name : names) {
      if (name.rfind("frames_", 0) != 0) continue;
      std::optional<FitRecord> multi = stored_fit(f, "fit/" + name, field);
      if (multi && (multi->frame == step || std::find(multi->frames.begin(), multi->frames.end(),
                                                      step) != multi->frames.end()))
        return multi;
    }
    return std::nullopt;
  });
}

std::optional<FitRecord> read_frame_fit(const fs::path& run_file, long step,
                                        const std::string& field) {
  return read_fit_hdf5(run_file, field,
                       [&](const h5::File& f) { return read_frame_fit(f, step, field); });
}

void write_fit_file(const fs::path& path, const FitRecord& record) {
  AtomicOutput out(path, "-o");
  if (path.extension() == ".json") {
    out.write_bytes(fit_json(record) + '\n');
    return;
  }
  out.write([&](const fs::path& temp) {
    h5::File file(temp.string(), h5::File::Mode::truncate);
    {
      h5::Group g = file.create_group("fit");
      write_fit_group(g, record);
    }
    file.close();  // a full file system shows here, when HDF5 writes what it cached
  });
}

void check_fit_store_target(const fs::path& run_file, const std::string& field) {
  std::error_code ec;
  if (!fs::exists(run_file, ec)) return;  // the reader says so
  if (::access(run_file.c_str(), W_OK) != 0)
    throw input_error(field, run_file.string(),
                      "the run file is not writable, and the fit is stored in it (--no-store fits "
                      "without storing)");
  // HDF5 locks a file it has open (flock: shared to read, exclusive to write). A file another
  // program holds open could not take the record after the fit: say so before it.
  const int fd = ::open(run_file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;
  const bool held = ::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);
  if (held)
    throw input_error(
        field, run_file.string(),
        std::string(h5::kLocked) + ", and the fit is stored in it (close it there, or --no-store)");
}

namespace {

// A store writes into the finished run file in place, and HDF5 marks a file open for writing
// until it closes it: a write the OS refuses half-way (a full file system, a file size limit)
// would leave the run file marked, unreadable until `h5clear -s`. So the room is made sure of
// first: 4 MiB (HDF5's metadata, the group's object headers) and four times the record's JSON
// text, written once beside the run file and removed, and within any file size limit.
void require_room_for_store(const fs::path& run_file, const FitRecord& record) {
  const std::size_t room = (std::size_t{4} << 20) + 4 * fit_json(record).size();
  const std::string why =
      " (storing the fit needs " + std::to_string(room >> 10) +
      " KiB; the run file is unchanged; --no-store fits without storing, -o keeps the result)";
  rlimit limit{};
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(run_file, ec);
  if (!ec && ::getrlimit(RLIMIT_FSIZE, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY &&
      size + room > limit.rlim_cur)
    throw WriteFailed(run_file.string(), std::strerror(EFBIG) + why);
  const fs::path dir = run_file.parent_path().empty() ? fs::path(".") : run_file.parent_path();
  const fs::path probe =
      dir / ("." + run_file.filename().string() + ".room." + std::to_string(::getpid()));
  // A directory that takes no new file (the run file alone writable) is not probed; a full one
  // refuses the store.
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0 && (errno == ENOSPC || errno == EDQUOT))
    throw WriteFailed(run_file.string(), std::strerror(errno) + why);
  if (fd < 0) return;
  ::close(fd);
  try {
    write_whole_file(probe, std::string(room, '\0'));
  } catch (const WriteFailed& e) {
    fs::remove(probe, ec);
    throw WriteFailed(run_file.string(), e.cause + why);
  }
  fs::remove(probe, ec);
}

}  // namespace

void store_fit_in_run_file(const fs::path& run_file, const std::string& name,
                           const FitRecord& record, const std::function<void()>& before_rename) {
  require_room_for_store(run_file, record);
  h5::File file = open_for_store(run_file);
  h5::Group fits = file.require_group("fit");
  for (const std::string& child : fits.children())
    if (child.rfind(kStagingPrefix, 0) == 0) fits.remove(child);  // an interrupted store's
  const std::string staging = kStagingPrefix + name;
  {
    h5::Group g = fits.create_group(staging);
    write_fit_group(g, record);
  }
  file.flush();  // the complete record is in the file, under its staging name
  if (before_rename) before_rename();
  if (fits.exists(name)) fits.remove(name);
  fits.rename(staging, name);
  file.close();
}

}  // namespace tridem::app
