#pragma once
// A small RAII wrapper over the HDF5 C API. Every failure becomes a std::runtime_error naming
// the file and the object path (HDF5's own error stack printing is switched off). Data layout:
// vectors are 1-D datasets; Eigen::Matrix2Xd (one column per point) is stored as an N x 2
// dataset, one row per point, in row-major file order, so h5py reads it as an (N, 2) array.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace tridem::app::h5 {

using Hid = std::int64_t;  // hid_t without including hdf5.h here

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

 private:
  Hid id_ = -1;
};

// A file or a group: anything that holds children. Paths are relative to this object and may
// be nested ("frames/000001/position"); "/" separates levels.
class Group {
 public:
  Group(Handle h, std::string file, std::string path)
      : h_(std::move(h)), file_(std::move(file)), path_(std::move(path)) {}

  [[nodiscard]] Hid id() const { return h_.get(); }
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const std::string& file_name() const { return file_; }

  [[nodiscard]] bool exists(const std::string& path) const;  // any link along the path missing -> false
  Group create_group(const std::string& path);  // creates intermediate groups; error if it exists
  Group require_group(const std::string& path);  // opens, or creates if missing
  [[nodiscard]] Group open_group(const std::string& path) const;
  [[nodiscard]] std::vector<std::string> children() const;  // names, in name order

  // Datasets (error if `name` already exists).
  void write(const std::string& name, const std::vector<double>& v);
  void write(const std::string& name, const std::vector<std::int64_t>& v);
  void write(const std::string& name, const std::vector<std::int32_t>& v);
  void write(const std::string& name, const std::vector<std::int8_t>& v);
  void write(const std::string& name, const Eigen::Matrix2Xd& points);  // N x 2

  [[nodiscard]] std::vector<double> read_doubles(const std::string& name) const;
  [[nodiscard]] std::vector<std::int64_t> read_int64(const std::string& name) const;
  [[nodiscard]] std::vector<std::int32_t> read_int32(const std::string& name) const;
  [[nodiscard]] std::vector<std::int8_t> read_int8(const std::string& name) const;
  [[nodiscard]] Eigen::Matrix2Xd read_points(const std::string& name) const;  // N x 2 -> 2 x N
  [[nodiscard]] std::vector<std::size_t> shape(const std::string& name) const;

  // Scalar attributes on this group (object == "") or on a child object (dataset or group).
  void set_attr(const std::string& key, double value, const std::string& object = "");
  void set_attr(const std::string& key, std::int64_t value, const std::string& object = "");
  void set_attr(const std::string& key, int value, const std::string& object = "") {
    set_attr(key, static_cast<std::int64_t>(value), object);
  }
  void set_attr(const std::string& key, const std::string& value, const std::string& object = "");
  void set_attr(const std::string& key, const char* value, const std::string& object = "") {
    set_attr(key, std::string(value), object);
  }
  [[nodiscard]] bool has_attr(const std::string& key, const std::string& object = "") const;
  [[nodiscard]] double attr_double(const std::string& key, const std::string& object = "") const;
  [[nodiscard]] std::int64_t attr_int64(const std::string& key, const std::string& object = "") const;
  [[nodiscard]] std::string attr_string(const std::string& key, const std::string& object = "") const;

 protected:
  [[nodiscard]] std::string where(const std::string& child) const;  // "file:/path/child"

 private:
  Handle h_;
  std::string file_;
  std::string path_;
};

class File : public Group {
 public:
  enum class Mode { read, read_write, truncate };
  // truncate creates (or overwrites) the file; read/read_write open an existing one.
  File(const std::string& file_name, Mode mode);
  void flush();
};

}  // namespace tridem::app::h5
