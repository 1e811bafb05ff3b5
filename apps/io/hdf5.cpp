#include "io/hdf5.hpp"

#include <hdf5.h>

#include <stdexcept>
#include <type_traits>

namespace tridem::app::h5 {

namespace {

[[noreturn]] void fail(const std::string& what, const std::string& where) {
  throw std::runtime_error("HDF5: " + what + " (" + where + ")");
}

hid_t check_id(hid_t id, const std::string& what, const std::string& where) {
  if (id < 0) fail(what, where);
  return id;
}

void check(herr_t status, const std::string& what, const std::string& where) {
  if (status < 0) fail(what, where);
}

// HDF5's automatic error-stack printing would write to stderr on every failed call (including
// the expected ones in exists()); errors are reported through exceptions instead.
void silence_hdf5_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

template <class T>
struct TypeOf;
template <>
struct TypeOf<double> {
  static hid_t memory() { return H5T_NATIVE_DOUBLE; }
  static hid_t file() { return H5T_IEEE_F64LE; }
  static constexpr H5T_class_t kClass = H5T_FLOAT;
};
template <>
struct TypeOf<std::int64_t> {
  static hid_t memory() { return H5T_NATIVE_INT64; }
  static hid_t file() { return H5T_STD_I64LE; }
  static constexpr H5T_class_t kClass = H5T_INTEGER;
};
template <>
struct TypeOf<std::int32_t> {
  static hid_t memory() { return H5T_NATIVE_INT32; }
  static hid_t file() { return H5T_STD_I32LE; }
  static constexpr H5T_class_t kClass = H5T_INTEGER;
};
template <>
struct TypeOf<std::int8_t> {
  static hid_t memory() { return H5T_NATIVE_INT8; }
  static hid_t file() { return H5T_STD_I8LE; }
  static constexpr H5T_class_t kClass = H5T_INTEGER;
};

void close_any(hid_t id) {
  if (id < 0) return;
  switch (H5Iget_type(id)) {
    case H5I_FILE: H5Fclose(id); break;
    case H5I_GROUP: H5Gclose(id); break;
    case H5I_DATASET: H5Dclose(id); break;
    case H5I_DATASPACE: H5Sclose(id); break;
    case H5I_DATATYPE: H5Tclose(id); break;
    case H5I_ATTR: H5Aclose(id); break;
    case H5I_GENPROP_LST: H5Pclose(id); break;
    default: H5Oclose(id); break;
  }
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

template <class T>
void write_dataset(hid_t loc, const std::string& name, const T* data, const hsize_t* dims,
                   int rank, const std::string& where) {
  Handle space(check_id(H5Screate_simple(rank, dims, nullptr), "cannot create dataspace", where));
  Handle lcpl(check_id(H5Pcreate(H5P_LINK_CREATE), "cannot create property list", where));
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle ds(check_id(H5Dcreate2(loc, name.c_str(), TypeOf<T>::file(), space.get(), lcpl.get(),
                                H5P_DEFAULT, H5P_DEFAULT),
                     "cannot create dataset (does it already exist?)", where));
  hsize_t total = 1;
  for (int i = 0; i < rank; ++i) total *= dims[i];
  if (total > 0)
    check(H5Dwrite(ds.get(), TypeOf<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
          "cannot write dataset", where);
}

// Reads a dataset of rank 1 (or N x 2 when `columns` == 2) into a flat vector.
template <class T>
std::vector<T> read_dataset(hid_t loc, const std::string& name, int columns,
                            const std::string& where) {
  Handle ds(check_id(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), "no such dataset", where));
  Handle space(check_id(H5Dget_space(ds.get()), "cannot read dataspace", where));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  hsize_t dims[2] = {0, 0};
  if (rank < 1 || rank > 2) fail("expected a 1-D or 2-D dataset", where);
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  if (columns == 1 && rank != 1) fail("expected a 1-D dataset", where);
  if (columns == 2 && (rank != 2 || dims[1] != 2)) fail("expected an N x 2 dataset", where);
  Handle type(check_id(H5Dget_type(ds.get()), "cannot read datatype", where));
  if (H5Tget_class(type.get()) != TypeOf<T>::kClass)
    fail(std::is_floating_point_v<T> ? "expected a floating-point dataset"
                                     : "expected an integer dataset",
         where);
  std::vector<T> out(static_cast<std::size_t>(dims[0] * (rank == 2 ? dims[1] : 1)));
  if (!out.empty())
    check(H5Dread(ds.get(), TypeOf<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()),
          "cannot read dataset", where);
  return out;
}

// Opens `object` below loc ("" = loc itself) for attribute access.
Handle open_object(hid_t loc, const std::string& object, const std::string& where) {
  if (object.empty()) {
    check(H5Iinc_ref(loc), "cannot reference object", where);
    return Handle(loc);
  }
  return Handle(check_id(H5Oopen(loc, object.c_str(), H5P_DEFAULT), "no such object", where));
}

void write_attr(hid_t loc, const std::string& object, const std::string& key, hid_t file_type,
                hid_t mem_type, const void* data, const std::string& where) {
  Handle obj = open_object(loc, object, where);
  if (H5Aexists(obj.get(), key.c_str()) > 0)
    check(H5Adelete(obj.get(), key.c_str()), "cannot replace attribute", where);
  Handle space(check_id(H5Screate(H5S_SCALAR), "cannot create dataspace", where));
  Handle attr(check_id(H5Acreate2(obj.get(), key.c_str(), file_type, space.get(), H5P_DEFAULT,
                                  H5P_DEFAULT),
                       "cannot create attribute", where));
  check(H5Awrite(attr.get(), mem_type, data), "cannot write attribute", where);
}

Handle open_attr(hid_t loc, const std::string& object, const std::string& key,
                 const std::string& where) {
  Handle obj = open_object(loc, object, where);
  return Handle(check_id(H5Aopen(obj.get(), key.c_str(), H5P_DEFAULT), "no such attribute", where));
}

herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->emplace_back(name);
  return 0;
}

}  // namespace

Handle::~Handle() { close_any(static_cast<hid_t>(id_)); }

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
    if (H5Lexists(id(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (H5Oexists_by_name(id(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    prefix += '/';
  }
  return true;
}

Group Group::create_group(const std::string& path) {
  const std::string w = where(path);
  Handle lcpl(check_id(H5Pcreate(H5P_LINK_CREATE), "cannot create property list", w));
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle g(check_id(H5Gcreate2(id(), path.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT),
                    "cannot create group (does it already exist?)", w));
  return Group(std::move(g), file_name(), where(path).substr(file_name().size() + 1));
}

Group Group::require_group(const std::string& path) {
  return exists(path) ? open_group(path) : create_group(path);
}

Group Group::open_group(const std::string& path) const {
  const std::string w = where(path);
  Handle g(check_id(H5Gopen2(id(), path.c_str(), H5P_DEFAULT), "no such group", w));
  return Group(std::move(g), file_name(), w.substr(file_name().size() + 1));
}

std::vector<std::string> Group::children() const {
  std::vector<std::string> names;
  hsize_t index = 0;
  check(H5Literate(id(), H5_INDEX_NAME, H5_ITER_INC, &index, collect_name, &names),
        "cannot list group", where(""));
  return names;
}

void Group::write(const std::string& name, const std::vector<double>& v) {
  const hsize_t dims[1] = {v.size()};
  write_dataset(id(), name, v.data(), dims, 1, where(name));
}
void Group::write(const std::string& name, const std::vector<std::int64_t>& v) {
  const hsize_t dims[1] = {v.size()};
  write_dataset(id(), name, v.data(), dims, 1, where(name));
}
void Group::write(const std::string& name, const std::vector<std::int32_t>& v) {
  const hsize_t dims[1] = {v.size()};
  write_dataset(id(), name, v.data(), dims, 1, where(name));
}
void Group::write(const std::string& name, const std::vector<std::int8_t>& v) {
  const hsize_t dims[1] = {v.size()};
  write_dataset(id(), name, v.data(), dims, 1, where(name));
}
void Group::write(const std::string& name, const Eigen::Matrix2Xd& points) {
  // Column-major 2 x N storage is exactly row-major N x 2: (x0, y0, x1, y1, ...).
  const hsize_t dims[2] = {static_cast<hsize_t>(points.cols()), 2};
  write_dataset(id(), name, points.data(), dims, 2, where(name));
}

std::vector<double> Group::read_doubles(const std::string& name) const {
  return read_dataset<double>(id(), name, 1, where(name));
}
std::vector<std::int64_t> Group::read_int64(const std::string& name) const {
  return read_dataset<std::int64_t>(id(), name, 1, where(name));
}
std::vector<std::int32_t> Group::read_int32(const std::string& name) const {
  return read_dataset<std::int32_t>(id(), name, 1, where(name));
}
std::vector<std::int8_t> Group::read_int8(const std::string& name) const {
  return read_dataset<std::int8_t>(id(), name, 1, where(name));
}
Eigen::Matrix2Xd Group::read_points(const std::string& name) const {
  const auto flat = read_dataset<double>(id(), name, 2, where(name));
  Eigen::Matrix2Xd out(2, static_cast<Eigen::Index>(flat.size() / 2));
  std::copy(flat.begin(), flat.end(), out.data());
  return out;
}

std::vector<std::size_t> Group::shape(const std::string& name) const {
  const std::string w = where(name);
  Handle ds(check_id(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), "no such dataset", w));
  Handle space(check_id(H5Dget_space(ds.get()), "cannot read dataspace", w));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) fail("cannot read dataspace", w);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return {dims.begin(), dims.end()};
}

void Group::set_attr(const std::string& key, double value, const std::string& object) {
  write_attr(id(), object, key, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value, where(object) + "@" + key);
}
void Group::set_attr(const std::string& key, std::int64_t value, const std::string& object) {
  write_attr(id(), object, key, H5T_STD_I64LE, H5T_NATIVE_INT64, &value, where(object) + "@" + key);
}
void Group::set_attr(const std::string& key, const std::string& value, const std::string& object) {
  // Variable-length UTF-8, which h5py returns as a Python str.
  const std::string w = where(object) + "@" + key;
  Handle type(check_id(H5Tcopy(H5T_C_S1), "cannot create string type", w));
  check(H5Tset_size(type.get(), H5T_VARIABLE), "cannot size string type", w);
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "cannot set string charset", w);
  const char* ptr = value.c_str();
  write_attr(id(), object, key, type.get(), type.get(), &ptr, w);
}

bool Group::has_attr(const std::string& key, const std::string& object) const {
  Handle obj = open_object(id(), object, where(object));
  return H5Aexists(obj.get(), key.c_str()) > 0;
}

double Group::attr_double(const std::string& key, const std::string& object) const {
  const std::string w = where(object) + "@" + key;
  Handle attr = open_attr(id(), object, key, w);
  double value = 0.0;
  check(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &value), "cannot read attribute as a number", w);
  return value;
}

std::int64_t Group::attr_int64(const std::string& key, const std::string& object) const {
  const std::string w = where(object) + "@" + key;
  Handle attr = open_attr(id(), object, key, w);
  Handle type(check_id(H5Aget_type(attr.get()), "cannot read attribute type", w));
  if (H5Tget_class(type.get()) != H5T_INTEGER) fail("expected an integer attribute", w);
  std::int64_t value = 0;
  check(H5Aread(attr.get(), H5T_NATIVE_INT64, &value), "cannot read attribute", w);
  return value;
}

std::string Group::attr_string(const std::string& key, const std::string& object) const {
  const std::string w = where(object) + "@" + key;
  Handle attr = open_attr(id(), object, key, w);
  Handle type(check_id(H5Aget_type(attr.get()), "cannot read attribute type", w));
  if (H5Tget_class(type.get()) != H5T_STRING) fail("expected a string attribute", w);
  if (H5Tis_variable_str(type.get()) > 0) {
    Handle mem(check_id(H5Tcopy(H5T_C_S1), "cannot create string type", w));
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
    char* ptr = nullptr;
    check(H5Aread(attr.get(), mem.get(), &ptr), "cannot read attribute", w);
    std::string out = ptr != nullptr ? std::string(ptr) : std::string();
    H5free_memory(ptr);
    return out;
  }
  const std::size_t size = H5Tget_size(type.get());
  std::string out(size, '\0');
  check(H5Aread(attr.get(), type.get(), out.data()), "cannot read attribute", w);
  out.resize(out.find('\0') == std::string::npos ? size : out.find('\0'));
  return out;
}

namespace {

Handle open_file(const std::string& name, File::Mode mode) {
  silence_hdf5_errors();
  hid_t id = -1;
  switch (mode) {
    case File::Mode::truncate:
      id = H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
      break;
    case File::Mode::read:
      id = H5Fopen(name.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      break;
    case File::Mode::read_write:
      id = H5Fopen(name.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
      break;
  }
  if (id < 0)
    fail(mode == File::Mode::truncate ? "cannot create file" : "cannot open file (missing or not HDF5?)",
         name);
  return Handle(id);
}

}  // namespace

File::File(const std::string& file_name, Mode mode) : Group(open_file(file_name, mode), file_name, "/") {}

void File::flush() { check(H5Fflush(id(), H5F_SCOPE_LOCAL), "cannot flush file", where("")); }

}  // namespace tridem::app::h5
