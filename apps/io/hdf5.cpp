// The HDF5 layer's errors, handles, groups and files (io/hdf5.hpp); datasets and attributes are in
// io/hdf5_data.cpp.
#include "io/hdf5.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <new>

#include "common/errors.hpp"
#include "io/hdf5_internal.hpp"

namespace tridem::app::h5 {

namespace detail {

namespace {

herr_t collect_error(unsigned, const H5E_error2_t* e, void* out) {
  if (e->desc != nullptr) static_cast<std::vector<std::string>*>(out)->emplace_back(e->desc);
  return 0;
}

herr_t find_out_of_memory(unsigned, const H5E_error2_t* e, void* found) {
  if (e->maj_num == H5E_RESOURCE && (e->min_num == H5E_NOSPACE || e->min_num == H5E_CANTALLOC))
    *static_cast<bool*>(found) = true;
  return 0;
}

// HDF5 reports a failed malloc as an error of its call ("Resource unavailable: No space
// available for allocation"): it is the program's memory running out, not the file's fault (a
// read would otherwise say "dataset ... is missing").
void throw_if_out_of_memory() {
  bool found = false;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, find_out_of_memory, &found);
  if (found) throw std::bad_alloc();
}

}  // namespace

// In words a user can act on: a checksum mismatch (the Fletcher32 checksum of a dataset chunk, or
// a metadata checksum of the 1.10 format), a truncated file, a file left marked as open for
// writing or locked by another program, or HDF5's own description of the innermost error.
std::string hdf5_cause() {
  std::vector<std::string> messages;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect_error, &messages);
  auto any = [&](const char* word) {
    return std::any_of(messages.begin(), messages.end(),
                       [&](const std::string& m) { return m.find(word) != std::string::npos; });
  };
  if (any("checksum")) return kDamagedChecksum;
  if (any("truncated")) return kDamagedTruncated;
  if (any("already open for write")) return kOpenForWrite;
  if (any("unable to lock file")) return kLocked;
  return messages.empty() ? std::string() : messages.front();
}

// The operating system's refusal behind a failed write, from HDF5's error stack: the sec2
// driver reports "file write failed: ..., errno = 28, error message = 'No space left on
// device', ..." (ENOSPC: a full file system; EFBIG: a file size limit). "" if the failure was
// not the OS's.
std::string os_write_error() {
  std::vector<std::string> messages;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect_error, &messages);
  for (const std::string& m : messages) {
    if (m.find("write failed") == std::string::npos) continue;
    const auto at = m.find("errno = ");
    if (at == std::string::npos) continue;
    const int error = std::atoi(m.c_str() + at + 8);
    if (error > 0) return std::strerror(error);
  }
  return {};
}

// The file of a "<file>:<object path>" (or of a file name alone).
std::string file_of(const std::string& where) {
  const auto at = where.rfind(":/");
  return at == std::string::npos ? where : where.substr(0, at);
}

[[noreturn]] void fail(const std::string& what, const std::string& where) {
  throw_if_out_of_memory();
  // A write the OS refused is no HDF5 problem of the file's: the user's remedy is space.
  if (const std::string os = os_write_error(); !os.empty())
    throw WriteFailed(file_of(where), os + " (HDF5: " + what + ")");
  throw Error(what, where, hdf5_cause());
}

bool exists_answer(htri_t status, const std::string& what, const std::string& where) {
  if (status >= 0) return status > 0;
  throw_if_out_of_memory();
  Error e(what, where, hdf5_cause());
  if (e.damaged()) throw e;
  return false;
}

hid_t check_id(hid_t id, const std::string& what, const std::string& where) {
  if (id < 0) fail(what, where);
  return id;
}

void check(herr_t status, const std::string& what, const std::string& where) {
  if (status < 0) fail(what, where);
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::string part;
  for (char c : path) {
    if (c == '/') {
      if (!part.empty()) parts.push_back(part);
      part.clear();
    } else {
      part += c;
    }
  }
  if (!part.empty()) parts.push_back(part);
  return parts;
}

// Without modification times the same content gives the same bytes.
Handle creation_props(hid_t kind, Times times, const std::string& where) {
  if (times == Times::recorded) return Handle();
  Handle p(check_id(H5Pcreate(kind), "cannot create property list", where));
  check(H5Pset_obj_track_times(p.get(), 0), "cannot switch off modification times", where);
  return p;
}

hid_t or_default(const Handle& props) {
  return props.valid() ? props.get() : H5P_DEFAULT;
}

void create_parents(hid_t loc, const std::string& path, Times times, const std::string& where) {
  const auto parts = split_path(path);
  std::string prefix = path.starts_with("/") ? "/" : "";
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    prefix += parts[k];
    if (H5Lexists(loc, prefix.c_str(), H5P_DEFAULT) <= 0) {
      Handle gcpl = creation_props(H5P_GROUP_CREATE, times, where);
      Handle g(check_id(H5Gcreate2(loc, prefix.c_str(), H5P_DEFAULT, or_default(gcpl), H5P_DEFAULT),
                        "cannot create group", where));
    }
    prefix += '/';
  }
}

Handle open_object(hid_t loc, const std::string& object, const std::string& where) {
  if (object.empty()) {
    check(H5Iinc_ref(loc), "cannot reference object", where);
    return Handle(loc);
  }
  return Handle(check_id(H5Oopen(loc, object.c_str(), H5P_DEFAULT), "no such object", where));
}

}  // namespace detail

using namespace detail;

namespace {

// No HDF5 clean-up at exit. After a write the OS refused (a full file system), H5Fclose fails
// half-way: it frees the file's structure but leaves its identifier registered, and the
// library's atexit handler (H5_term_library) would close that identifier again and crash
// (SIGSEGV in H5F__close_cb, HDF5 1.10.8). Every file tridem opens is closed by its Handle, so
// the handler has nothing else to do. H5dont_atexit must precede every other HDF5 call: a static
// initialiser of this file, which any use of the layer links in.
[[maybe_unused]] const bool kNoHdf5AtExit = H5dont_atexit() >= 0;

// HDF5's automatic error-stack printing would write to stderr on every failed call (including
// the expected ones in exists()); errors are reported through exceptions instead.
void silence_hdf5_errors() {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

void close_any(hid_t id) {
  if (id < 0) return;
  switch (H5Iget_type(id)) {
    case H5I_FILE:
      H5Fclose(id);
      break;
    case H5I_GROUP:
      H5Gclose(id);
      break;
    case H5I_DATASET:
      H5Dclose(id);
      break;
    case H5I_DATASPACE:
      H5Sclose(id);
      break;
    case H5I_DATATYPE:
      H5Tclose(id);
      break;
    case H5I_ATTR:
      H5Aclose(id);
      break;
    case H5I_GENPROP_LST:
      H5Pclose(id);
      break;
    default:
      H5Oclose(id);
      break;
  }
}

herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->emplace_back(name);
  return 0;
}

}  // namespace

Handle::~Handle() {
  close_any(static_cast<hid_t>(id_));
}

Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    close_any(static_cast<hid_t>(id_));
    id_ = other.id_;
    other.id_ = -1;
  }
  return *this;
}

std::string Group::where(const std::string& child) const {
  std::string p = path_;
  if (!child.empty()) {
    if (p.empty() || p.back() != '/') p += '/';
    p += child;
  }
  return file_ + ":" + p;
}

bool Group::exists(const std::string& path) const {
  const auto parts = split_path(path);
  if (parts.empty()) return true;
  std::string prefix = path.starts_with("/") ? "/" : "";
  for (const auto& part : parts) {
    prefix += part;
    const std::string w = where(prefix);
    if (!exists_answer(H5Lexists(id(), prefix.c_str(), H5P_DEFAULT), "cannot look up link", w))
      return false;
    if (!exists_answer(H5Oexists_by_name(id(), prefix.c_str(), H5P_DEFAULT),
                       "cannot look up object", w))
      return false;
    prefix += '/';
  }
  return true;
}

Group Group::create_group(const std::string& path) {
  const std::string w = where(path);
  create_parents(id(), path, times_, w);
  Handle gcpl = creation_props(H5P_GROUP_CREATE, times_, w);
  Handle g(check_id(H5Gcreate2(id(), path.c_str(), H5P_DEFAULT, or_default(gcpl), H5P_DEFAULT),
                    "cannot create group (does it already exist?)", w));
  return Group(std::move(g), file_name(), w.substr(file_name().size() + 1), times_);
}

Group Group::require_group(const std::string& path) {
  return exists(path) ? open_group(path) : create_group(path);
}

Group Group::open_group(const std::string& path) const {
  const std::string w = where(path);
  Handle g(check_id(H5Gopen2(id(), path.c_str(), H5P_DEFAULT), "no such group", w));
  return Group(std::move(g), file_name(), w.substr(file_name().size() + 1), times_);
}

std::vector<std::string> Group::children() const {
  std::vector<std::string> names;
  hsize_t index = 0;
  check(H5Literate(id(), H5_INDEX_NAME, H5_ITER_INC, &index, collect_name, &names),
        "cannot list group", where(""));
  return names;
}

void Group::remove(const std::string& name) {
  check(H5Ldelete(id(), name.c_str(), H5P_DEFAULT), "cannot delete link", where(name));
}

void Group::rename(const std::string& from, const std::string& to) {
  check(H5Lmove(id(), from.c_str(), id(), to.c_str(), H5P_DEFAULT, H5P_DEFAULT),
        "cannot rename link to " + to + " (does it already exist?)", where(from));
}

std::string library_version() {
  unsigned major = 0, minor = 0, release = 0;
  H5get_libversion(&major, &minor, &release);
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(release);
}

std::string damage_text(const Error& e, const std::string& file) {
  std::string object;
  if (e.object.rfind(file + ":", 0) == 0) {
    object = e.object.substr(file.size() + 1);
    if (const auto at = object.find('@'); at != std::string::npos)
      object = "attribute " + object.substr(at + 1) + " of " + object.substr(0, at);
  }
  return "damaged file: " + (object.empty() ? "" : object + ": ") + e.cause;
}

// ---- files -----------------------------------------------------------------------------------

namespace {

// Objects are written in the HDF5 1.10 file format, whose metadata (superblock, object headers
// with their attributes, chunk indexes, group heaps) carry checksums that HDF5 verifies on every
// read; with the datasets' Fletcher32 checksums and strings of fixed length (held in the object
// headers, hdf5_data.cpp), every byte tridem writes is covered by a checksum. Readable by HDF5
// 1.10 and later (h5py, ParaView).
Handle writer_access_props(const std::string& name) {
  Handle fapl(check_id(H5Pcreate(H5P_FILE_ACCESS), "cannot create property list", name));
  check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_V110),
        "cannot set the file format", name);
  return fapl;
}

// HDF5 1.10.8 does not survive every failed allocation while it opens a file (a SIGSEGV in
// H5AC_create, called by H5F_open, under `ulimit -v` with a few hundred KiB left): a file is
// opened only with this much address space free, else std::bad_alloc (main: exit status 4).
constexpr std::size_t kOpenHeadroomBytes = std::size_t{4} << 20;

void require_headroom() {
  void* probe = std::malloc(kOpenHeadroomBytes);
  if (probe == nullptr) throw std::bad_alloc();
  std::free(probe);
}

Handle open_file(const std::string& name, File::Mode mode, Times times) {
  require_headroom();
  silence_hdf5_errors();
  hid_t id = -1;
  // The property lists outlive the call: closing them (a successful HDF5 call) would clear the
  // error stack that says why the call failed.
  Handle create, access;
  switch (mode) {
    case File::Mode::truncate:
      // The file creation properties are the root group's creation properties (its times).
      create = creation_props(H5P_FILE_CREATE, times, name);
      access = writer_access_props(name);
      id = H5Fcreate(name.c_str(), H5F_ACC_TRUNC, or_default(create), access.get());
      break;
    case File::Mode::read:
      id = H5Fopen(name.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      break;
    case File::Mode::read_write:
      access = writer_access_props(name);
      id = H5Fopen(name.c_str(), H5F_ACC_RDWR, access.get());
      break;
  }
  if (id < 0)
    fail(mode == File::Mode::truncate ? "cannot create file"
                                      : "cannot open file (missing or not HDF5?)",
         name);
  return Handle(id);
}

}  // namespace

File::File(const std::string& file_name, Mode mode, Times times)
    : Group(open_file(file_name, mode, times), file_name, "/", times) {}

void File::flush() {
  check(H5Fflush(id(), H5F_SCOPE_LOCAL), "cannot flush file", where(""));
}

void File::close() {
  const std::string w = where("");
  // Flushed first, while the file is still open and whole: HDF5 writes most of what it caches
  // (metadata, the last chunk of each dataset) only now, so a full file system shows here.
  flush();
  check(H5Fclose(static_cast<hid_t>(release())), "cannot close file", w);
}

}  // namespace tridem::app::h5
