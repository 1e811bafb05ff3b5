#pragma once
// The one HDF5 layer of tridem: a small RAII wrapper over the HDF5 C API, used by run files,
// checkpoints, assembly files, fit records and trishear output (no other code includes hdf5.h).
// Every failure becomes an h5::Error naming the file and the object path (HDF5's own error stack
// printing is switched off), but a write the OS refused, which is an app::WriteFailed. The code:
// io/hdf5.cpp (errors, groups, files), io/hdf5_data.cpp (datasets, attributes). Data layout:
// vectors are 1-D datasets; Eigen::Matrix2Xd (one column per point) is stored as an N x 2 dataset,
// one row per point, in row-major file order, so h5py reads it as an (N, 2) array; an
// Eigen::MatrixXd is stored row-major, rows x cols. File types are the standard little-endian ones,
// so a file reads the same on any machine. Files are written in the HDF5 1.10 format (checksummed
// metadata) and every non-empty dataset in chunks with a Fletcher32 checksum, and strings with a
// fixed length (in the checksummed object headers; no global heap), so a damaged file fails to read
// (Error::damaged) instead of giving altered numbers or text. Variable-length strings (files of
// other programs, and of tridem before it wrote fixed lengths) are read too, through the HDF5 API.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace tridem::app::h5 {

using Hid = std::int64_t;  // hid_t without including hdf5.h here

// The cause a failed read of a damaged file reports: a checksum mismatch (HDF5 verifies the
// datasets' Fletcher32 checksums and the metadata checksums of the files tridem writes) or a
// file shorter than its superblock says.
inline constexpr const char* kDamagedChecksum = "checksum mismatch";
inline constexpr const char* kDamagedTruncated = "file truncated";
// Not damage: the causes of a refused open that a user can act on. HDF5 1.10 marks a file open
// for writing in its superblock until it is closed; a program that stopped while writing leaves
// the mark (HDF5's `h5clear -s FILE` clears it). A file open for writing elsewhere is locked.
inline constexpr const char* kOpenForWrite =
    "HDF5 marks the file as open for writing (a program writing it has not closed it, or stopped "
    "before it did: `h5clear -s` clears the mark)";
inline constexpr const char* kLocked = "another program holds the file open (HDF5 file lock)";

// what() = "HDF5: <problem> (<file>:<object path>)[: <cause>]".
struct Error : std::runtime_error {
  Error(const std::string& problem, std::string object_, std::string cause_)
      : std::runtime_error("HDF5: " + problem + " (" + object_ + ")" +
                           (cause_.empty() ? "" : ": " + cause_)),
        object(std::move(object_)),
        cause(std::move(cause_)) {}
  std::string object;  // "<file>:<object path>" (the file alone when opening it failed)
  std::string cause;   // HDF5's reason, or kDamagedChecksum / kDamagedTruncated / kOpenForWrite /
                       // kLocked; may be empty
  // The file is damaged, as opposed to lacking what was asked for.
  [[nodiscard]] bool damaged() const {
    return cause == kDamagedChecksum || cause == kDamagedTruncated;
  }
};

// The HDF5 library in use, "1.10.8".
std::string library_version();

// "damaged file: <object>: <cause>" for a damaged() error on `file`, the object named as
// readers name it: "/frames/1000/position", "attribute slip of /frames/1000".
std::string damage_text(const Error& error, const std::string& file);

// Whether objects created through a File carry HDF5's modification times. Without them the same
// content gives the same bytes (run files, checkpoints and assembly files are written so).
enum class Times { recorded, omitted };

// Owns one HDF5 identifier and closes it with the matching H5*close.
class Handle {
 public:
  Handle() = default;
  explicit Handle(Hid id) : id_(id) {}
  ~Handle();
  Handle(Handle&& other) noexcept : id_(other.id_) { other.id_ = -1; }
  Handle& operator=(Handle&& other) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  [[nodiscard]] Hid get() const { return id_; }
  [[nodiscard]] bool valid() const { return id_ >= 0; }
  // Gives the identifier up without closing it (its owner closes it, checking the result).
  Hid release() {
    const Hid id = id_;
    id_ = -1;
    return id;
  }

 private:
  Hid id_ = -1;
};

// What a reader checks about an attribute before reading it.
struct AttrInfo {
  bool exists = false;
  bool is_string = false;
  std::size_t elements = 0;  // 1 for a scalar
};

// A file or a group: anything that holds children. Paths are relative to this object and may
// be nested ("frames/000001/position"); "/" separates levels.
class Group {
 public:
  Group(Handle h, std::string file, std::string path, Times times)
      : h_(std::move(h)), file_(std::move(file)), path_(std::move(path)), times_(times) {}

  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const std::string& file_name() const { return file_; }

  [[nodiscard]] bool exists(
      const std::string& path) const;            // any link along the path missing -> false
  Group create_group(const std::string& path);   // creates intermediate groups; error if it exists
  Group require_group(const std::string& path);  // opens, or creates if missing
  [[nodiscard]] Group open_group(const std::string& path) const;
  [[nodiscard]] std::vector<std::string> children() const;  // names, in name order
  void remove(const std::string& name);                     // unlinks a child (group or dataset)
  // Renames the link `from` to `to` (H5Lmove; the object itself is not copied); an error if `to`
  // exists.
  void rename(const std::string& from, const std::string& to);

  // Datasets (error if `name` already exists).
  void write(const std::string& name, const std::vector<double>& v);
  void write(const std::string& name, const std::vector<std::int64_t>& v);
  void write(const std::string& name, const std::vector<std::int32_t>& v);
  void write(const std::string& name, const std::vector<std::int8_t>& v);
  void write(const std::string& name, const std::vector<std::uint8_t>& v);
  void write(const std::string& name, const Eigen::VectorXd& v);
  void write(const std::string& name, const Eigen::Matrix2Xd& points);  // N x 2
  void write(const std::string& name, const Eigen::Matrix2Xi& pairs);   // N x 2, 32-bit integers
  void write(const std::string& name, const Eigen::MatrixXd& m);        // rows x cols

  [[nodiscard]] std::vector<double> read_doubles(const std::string& name) const;  // 1-D
  [[nodiscard]] std::vector<std::int64_t> read_int64(const std::string& name) const;
  [[nodiscard]] std::vector<std::int32_t> read_int32(const std::string& name) const;
  [[nodiscard]] std::vector<std::int8_t> read_int8(const std::string& name) const;
  [[nodiscard]] std::vector<std::uint8_t> read_uint8(const std::string& name) const;
  [[nodiscard]] Eigen::Matrix2Xd read_points(const std::string& name) const;  // N x 2 -> 2 x N
  [[nodiscard]] Eigen::Matrix2Xi read_pairs(const std::string& name) const;   // N x 2 -> 2 x N
  [[nodiscard]] Eigen::MatrixXd read_matrix(const std::string& name) const;   // any 2-D
  [[nodiscard]] std::vector<std::size_t> shape(const std::string& name) const;
  // Strings (the fit record's lists, apps/io/fit_hdf5): a 1-D dataset of fixed-length UTF-8
  // strings, null-padded to the longest.
  void write(const std::string& name, const std::vector<std::string>& v);
  [[nodiscard]] std::vector<std::string> read_strings(const std::string& name) const;
  // The attributes of this group (object == "") or of a child object, in name order.
  [[nodiscard]] std::vector<std::string> attr_names(const std::string& object = "") const;

  // Scalar attributes on this group (object == "") or on a child object (dataset or group),
  // stored with exactly the type given (a string: fixed-length UTF-8 of its bytes and a NUL;
  // one holding a NUL byte is refused); an existing attribute is replaced. attr_string reads
  // fixed- and variable-length strings.
  void set_attr(const std::string& key, double value, const std::string& object = "");
  void set_attr(const std::string& key, std::int64_t value, const std::string& object = "");
  void set_attr(const std::string& key, std::int32_t value, const std::string& object = "");
  void set_attr(const std::string& key, std::uint64_t value, const std::string& object = "");
  void set_attr(const std::string& key, const std::string& value, const std::string& object = "");
  void set_attr(const std::string& key, const char* value, const std::string& object = "") {
    set_attr(key, std::string(value), object);
  }
  [[nodiscard]] bool has_attr(const std::string& key, const std::string& object = "") const;
  [[nodiscard]] AttrInfo attr_info(const std::string& key, const std::string& object = "") const;
  [[nodiscard]] double attr_double(const std::string& key, const std::string& object = "") const;
  [[nodiscard]] std::int64_t attr_int64(const std::string& key,
                                        const std::string& object = "") const;
  [[nodiscard]] std::int32_t attr_int32(const std::string& key,
                                        const std::string& object = "") const;
  [[nodiscard]] std::uint64_t attr_uint64(const std::string& key,
                                          const std::string& object = "") const;
  [[nodiscard]] std::string attr_string(const std::string& key,
                                        const std::string& object = "") const;

 protected:
  [[nodiscard]] Hid id() const { return h_.get(); }
  Hid release() { return h_.release(); }
  [[nodiscard]] std::string where(const std::string& child) const;  // "file:/path/child"

 private:
  template <class T>
  void write_array(const std::string& name, const T* data, const std::vector<std::size_t>& dims);
  template <class T>
  [[nodiscard]] std::vector<T> read_array(const std::string& name, int rank, std::size_t columns,
                                          std::vector<std::size_t>* dims = nullptr) const;
  template <class T>
  void write_attr(const std::string& key, T value, const std::string& object);
  template <class T>
  [[nodiscard]] T read_attr(const std::string& key, const std::string& object) const;

  Handle h_;
  std::string file_;
  std::string path_;
  Times times_;
};

class File : public Group {
 public:
  enum class Mode { read, read_write, truncate };
  // truncate creates (or overwrites) the file; read/read_write open an existing one. `times`
  // applies to the objects this File creates.
  File(const std::string& file_name, Mode mode, Times times = Times::recorded);
  void flush();
  // Flushes and closes the file, checking both: a writer calls it before it commits the file
  // (the destructor closes silently). A write the OS refused (a full file system, a file size
  // limit) is an app::WriteFailed naming the file and the OS's error (common/errors.hpp), as it
  // is from any other call; nothing may be called on the File afterwards.
  void close();
};

}  // namespace tridem::app::h5
