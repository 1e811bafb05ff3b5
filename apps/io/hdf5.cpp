#include "io/hdf5.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <type_traits>

namespace tridem::app::h5 {

namespace {

herr_t collect_error(unsigned, const H5E_error2_t* e, void* out) {
  if (e->desc != nullptr) static_cast<std::vector<std::string>*>(out)->emplace_back(e->desc);
  return 0;
}

// Why the HDF5 call that just failed failed, from its error stack (innermost first), in words a
// user can act on: a checksum mismatch (the Fletcher32 checksum of a dataset chunk, or a metadata
// checksum of the 1.10 format), a truncated file, or HDF5's own description of the innermost
// error.
std::string hdf5_cause() {
  std::vector<std::string> messages;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect_error, &messages);
  auto any = [&](const char* word) {
    return std::any_of(messages.begin(), messages.end(),
                       [&](const std::string& m) { return m.find(word) != std::string::npos; });
  };
  if (any("checksum")) return kDamagedChecksum;
  if (any("truncated")) return kDamagedTruncated;
  return messages.empty() ? std::string() : messages.front();
}

[[noreturn]] void fail(const std::string& what, const std::string& where) {
  throw Error(what, where, hdf5_cause());
}

// The answer of an H5*exists call: > 0 yes, 0 no. A failure (< 0) on a damaged file is an Error;
// any other failure (a path through a dataset, say) means no.
bool exists_answer(htri_t status, const std::string& what, const std::string& where) {
  if (status >= 0) return status > 0;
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

// HDF5's automatic error-stack printing would write to stderr on every failed call (including
// the expected ones in exists()); errors are reported through exceptions instead.
void silence_hdf5_errors() {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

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
struct TypeOf<std::uint64_t> {
  static hid_t memory() { return H5T_NATIVE_UINT64; }
  static hid_t file() { return H5T_STD_U64LE; }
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
template <>
struct TypeOf<std::uint8_t> {
  static hid_t memory() { return H5T_NATIVE_UINT8; }
  static hid_t file() { return H5T_STD_U8LE; }
  static constexpr H5T_class_t kClass = H5T_INTEGER;
};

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

// Object creation properties: H5P_DEFAULT records modification times; without them the same
// content gives the same bytes.
Handle creation_props(hid_t kind, Times times, const std::string& where) {
  if (times == Times::recorded) return Handle();
  Handle p(check_id(H5Pcreate(kind), "cannot create property list", where));
  check(H5Pset_obj_track_times(p.get(), 0), "cannot switch off modification times", where);
  return p;
}
hid_t or_default(const Handle& props) {
  return props.valid() ? props.get() : H5P_DEFAULT;
}

// Every non-empty dataset is stored in chunks of whole rows, at most kChunkBytes each (one chunk
// for all but checkpoint states), each with its Fletcher32 checksum, which H5Dread verifies: a
// damaged chunk fails to read instead of returning altered numbers. (An empty dataset has no
// storage to check and cannot be chunked.)
constexpr hsize_t kChunkBytes = hsize_t{1} << 20;
void checksummed_chunks(hid_t dcpl, const std::vector<hsize_t>& extent, std::size_t element_bytes,
                        const std::string& where) {
  std::vector<hsize_t> chunk = extent;
  hsize_t row_bytes = element_bytes;
  for (std::size_t k = 1; k < extent.size(); ++k) row_bytes *= extent[k];
  chunk[0] = std::clamp<hsize_t>(kChunkBytes / row_bytes, 1, extent[0]);
  check(H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()),
        "cannot set chunked layout", where);
  check(H5Pset_fletcher32(dcpl), "cannot set the Fletcher32 checksum filter", where);
}

// Creates the missing groups above `path` (relative to loc), with the File's time setting.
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

// Opens `object` below loc ("" = loc itself) for attribute access.
Handle open_object(hid_t loc, const std::string& object, const std::string& where) {
  if (object.empty()) {
    check(H5Iinc_ref(loc), "cannot reference object", where);
    return Handle(loc);
  }
  return Handle(check_id(H5Oopen(loc, object.c_str(), H5P_DEFAULT), "no such object", where));
}

void create_attr(hid_t loc, const std::string& object, const std::string& key, hid_t file_type,
                 hid_t mem_type, const void* data, const std::string& where) {
  Handle obj = open_object(loc, object, where);
  if (exists_answer(H5Aexists(obj.get(), key.c_str()), "cannot look up attribute", where))
    check(H5Adelete(obj.get(), key.c_str()), "cannot replace attribute", where);
  Handle space(check_id(H5Screate(H5S_SCALAR), "cannot create dataspace", where));
  Handle attr(
      check_id(H5Acreate2(obj.get(), key.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
               "cannot create attribute", where));
  check(H5Awrite(attr.get(), mem_type, data), "cannot write attribute", where);
}

// A single-element attribute, opened for reading.
Handle open_attr(hid_t loc, const std::string& object, const std::string& key,
                 const std::string& where) {
  Handle obj = open_object(loc, object, where);
  Handle attr(check_id(H5Aopen(obj.get(), key.c_str(), H5P_DEFAULT), "no such attribute", where));
  Handle space(check_id(H5Aget_space(attr.get()), "cannot read attribute dataspace", where));
  if (H5Sget_simple_extent_npoints(space.get()) != 1) fail("expected a scalar attribute", where);
  return attr;
}

// Variable-length UTF-8, which h5py returns as a Python str.
Handle string_type(const std::string& where) {
  Handle type(check_id(H5Tcopy(H5T_C_S1), "cannot create string type", where));
  check(H5Tset_size(type.get(), H5T_VARIABLE), "cannot size string type", where);
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "cannot set string charset", where);
  return type;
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

// ---- datasets --------------------------------------------------------------------------------

template <class T>
void Group::write_array(const std::string& name, const T* data,
                        const std::vector<std::size_t>& dims) {
  const std::string w = where(name);
  const std::vector<hsize_t> extent(dims.begin(), dims.end());
  create_parents(id(), name, times_, w);
  Handle space(check_id(H5Screate_simple(static_cast<int>(extent.size()), extent.data(), nullptr),
                        "cannot create dataspace", w));
  hsize_t total = 1;
  for (hsize_t d : extent) total *= d;
  Handle dcpl = creation_props(H5P_DATASET_CREATE, times_, w);
  if (total > 0) {
    if (!dcpl.valid())
      dcpl = Handle(check_id(H5Pcreate(H5P_DATASET_CREATE), "cannot create property list", w));
    checksummed_chunks(dcpl.get(), extent, sizeof(T), w);
  }
  Handle ds(check_id(H5Dcreate2(id(), name.c_str(), TypeOf<T>::file(), space.get(), H5P_DEFAULT,
                                or_default(dcpl), H5P_DEFAULT),
                     "cannot create dataset (does it already exist?)", w));
  if (total > 0)
    check(H5Dwrite(ds.get(), TypeOf<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
          "cannot write dataset", w);
}

// A dataset of rank `rank` (rank 2: `columns` columns, any number if 0) as a flat row-major
// vector; its dimensions into *dims.
template <class T>
std::vector<T> Group::read_array(const std::string& name, int rank, std::size_t columns,
                                 std::vector<std::size_t>* dims) const {
  const std::string w = where(name);
  Handle ds(check_id(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), "no such dataset", w));
  Handle space(check_id(H5Dget_space(ds.get()), "cannot read dataspace", w));
  hsize_t extent[2] = {0, 0};
  const std::string wanted = rank == 1 ? "expected a 1-D dataset"
                             : columns == 0
                                 ? "expected a 2-D dataset"
                                 : "expected an N x " + std::to_string(columns) + " dataset";
  if (H5Sget_simple_extent_ndims(space.get()) != rank) fail(wanted, w);
  H5Sget_simple_extent_dims(space.get(), extent, nullptr);
  if (columns != 0 && extent[1] != columns) fail(wanted, w);
  Handle type(check_id(H5Dget_type(ds.get()), "cannot read datatype", w));
  if (H5Tget_class(type.get()) != TypeOf<T>::kClass)
    fail(std::is_floating_point_v<T> ? "expected a floating-point dataset"
                                     : "expected an integer dataset",
         w);
  std::vector<T> out(static_cast<std::size_t>(extent[0] * (rank == 2 ? extent[1] : 1)));
  if (!out.empty())
    check(H5Dread(ds.get(), TypeOf<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()),
          "cannot read dataset", w);
  if (dims) dims->assign(extent, extent + rank);
  return out;
}

void Group::write(const std::string& name, const std::vector<double>& v) {
  write_array(name, v.data(), {v.size()});
}
void Group::write(const std::string& name, const std::vector<std::int64_t>& v) {
  write_array(name, v.data(), {v.size()});
}
void Group::write(const std::string& name, const std::vector<std::int32_t>& v) {
  write_array(name, v.data(), {v.size()});
}
void Group::write(const std::string& name, const std::vector<std::int8_t>& v) {
  write_array(name, v.data(), {v.size()});
}
void Group::write(const std::string& name, const std::vector<std::uint8_t>& v) {
  write_array(name, v.data(), {v.size()});
}
void Group::write(const std::string& name, const Eigen::VectorXd& v) {
  write_array(name, v.data(), {static_cast<std::size_t>(v.size())});
}
// Column-major 2 x N storage is exactly row-major N x 2: (x0, y0, x1, y1, ...).
void Group::write(const std::string& name, const Eigen::Matrix2Xd& points) {
  write_array(name, points.data(), {static_cast<std::size_t>(points.cols()), 2});
}
void Group::write(const std::string& name, const Eigen::Matrix2Xi& pairs) {
  static_assert(std::is_same_v<Eigen::Matrix2Xi::Scalar, std::int32_t>);
  write_array(name, pairs.data(), {static_cast<std::size_t>(pairs.cols()), 2});
}
void Group::write(const std::string& name, const Eigen::MatrixXd& m) {
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> row_major = m;
  write_array(name, row_major.data(),
              {static_cast<std::size_t>(m.rows()), static_cast<std::size_t>(m.cols())});
}

std::vector<double> Group::read_doubles(const std::string& name) const {
  return read_array<double>(name, 1, 0);
}
std::vector<std::int64_t> Group::read_int64(const std::string& name) const {
  return read_array<std::int64_t>(name, 1, 0);
}
std::vector<std::int32_t> Group::read_int32(const std::string& name) const {
  return read_array<std::int32_t>(name, 1, 0);
}
std::vector<std::int8_t> Group::read_int8(const std::string& name) const {
  return read_array<std::int8_t>(name, 1, 0);
}
std::vector<std::uint8_t> Group::read_uint8(const std::string& name) const {
  return read_array<std::uint8_t>(name, 1, 0);
}

Eigen::Matrix2Xd Group::read_points(const std::string& name) const {
  const auto flat = read_array<double>(name, 2, 2);
  Eigen::Matrix2Xd out(2, static_cast<Eigen::Index>(flat.size() / 2));
  std::copy(flat.begin(), flat.end(), out.data());
  return out;
}

Eigen::Matrix2Xi Group::read_pairs(const std::string& name) const {
  const auto flat = read_array<std::int32_t>(name, 2, 2);
  Eigen::Matrix2Xi out(2, static_cast<Eigen::Index>(flat.size() / 2));
  std::copy(flat.begin(), flat.end(), out.data());
  return out;
}

Eigen::MatrixXd Group::read_matrix(const std::string& name) const {
  std::vector<std::size_t> dims;
  const auto flat = read_array<double>(name, 2, 0, &dims);
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      flat.data(), static_cast<Eigen::Index>(dims[0]), static_cast<Eigen::Index>(dims[1]));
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

// ---- attributes ------------------------------------------------------------------------------

template <class T>
void Group::write_attr(const std::string& key, T value, const std::string& object) {
  create_attr(id(), object, key, TypeOf<T>::file(), TypeOf<T>::memory(), &value,
              where(object) + "@" + key);
}

template <class T>
T Group::read_attr(const std::string& key, const std::string& object) const {
  const std::string w = where(object) + "@" + key;
  Handle attr = open_attr(id(), object, key, w);
  if constexpr (std::is_integral_v<T>) {
    Handle type(check_id(H5Aget_type(attr.get()), "cannot read attribute type", w));
    if (H5Tget_class(type.get()) != H5T_INTEGER) fail("expected an integer attribute", w);
  }
  T value{};
  check(H5Aread(attr.get(), TypeOf<T>::memory(), &value),
        std::is_integral_v<T> ? "cannot read attribute" : "cannot read attribute as a number", w);
  return value;
}

void Group::set_attr(const std::string& key, double value, const std::string& object) {
  write_attr(key, value, object);
}
void Group::set_attr(const std::string& key, std::int64_t value, const std::string& object) {
  write_attr(key, value, object);
}
void Group::set_attr(const std::string& key, std::int32_t value, const std::string& object) {
  write_attr(key, value, object);
}
void Group::set_attr(const std::string& key, std::uint64_t value, const std::string& object) {
  write_attr(key, value, object);
}
void Group::set_attr(const std::string& key, const std::string& value, const std::string& object) {
  const std::string w = where(object) + "@" + key;
  const Handle type = string_type(w);
  const char* ptr = value.c_str();
  create_attr(id(), object, key, type.get(), type.get(), &ptr, w);
}

bool Group::has_attr(const std::string& key, const std::string& object) const {
  const std::string w = where(object) + "@" + key;
  Handle obj = open_object(id(), object, w);
  return exists_answer(H5Aexists(obj.get(), key.c_str()), "cannot look up attribute", w);
}

AttrInfo Group::attr_info(const std::string& key, const std::string& object) const {
  const std::string w = where(object) + "@" + key;
  AttrInfo info;
  Handle obj = open_object(id(), object, w);
  if (!exists_answer(H5Aexists(obj.get(), key.c_str()), "cannot look up attribute", w)) return info;
  info.exists = true;
  Handle attr(check_id(H5Aopen(obj.get(), key.c_str(), H5P_DEFAULT), "cannot open attribute", w));
  Handle type(H5Aget_type(attr.get()));
  info.is_string = type.valid() && H5Tget_class(type.get()) == H5T_STRING;
  Handle space(H5Aget_space(attr.get()));
  const hssize_t n = space.valid() ? H5Sget_simple_extent_npoints(space.get()) : -1;
  info.elements = n > 0 ? static_cast<std::size_t>(n) : 0;
  return info;
}

double Group::attr_double(const std::string& key, const std::string& object) const {
  return read_attr<double>(key, object);
}
std::int64_t Group::attr_int64(const std::string& key, const std::string& object) const {
  return read_attr<std::int64_t>(key, object);
}
std::int32_t Group::attr_int32(const std::string& key, const std::string& object) const {
  return read_attr<std::int32_t>(key, object);
}
std::uint64_t Group::attr_uint64(const std::string& key, const std::string& object) const {
  return read_attr<std::uint64_t>(key, object);
}

std::string Group::attr_string(const std::string& key, const std::string& object) const {
  const std::string w = where(object) + "@" + key;
  Handle attr = open_attr(id(), object, key, w);
  Handle type(check_id(H5Aget_type(attr.get()), "cannot read attribute type", w));
  if (H5Tget_class(type.get()) != H5T_STRING) fail("expected a string attribute", w);
  if (H5Tis_variable_str(type.get()) > 0) {
    Handle mem = string_type(w);
    check(H5Tset_cset(mem.get(), H5Tget_cset(type.get())), "cannot set string charset", w);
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
// read; with the datasets' Fletcher32 checksums nearly every damaged byte is detected. (Not
// checked by HDF5: the global heap that holds variable-length strings such as `config`.) Readable
// by HDF5 1.10 and later (h5py, ParaView).
Handle writer_access_props(const std::string& name) {
  Handle fapl(check_id(H5Pcreate(H5P_FILE_ACCESS), "cannot create property list", name));
  check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_V110),
        "cannot set the file format", name);
  return fapl;
}

// HDF5 keeps variable-length strings (the config, version and units attributes) in global heap
// collections, the one structure of the file without a checksum, and HDF5 1.10 trusts the sizes
// it finds there: a damaged object size makes H5HG_read copy past its buffer (a crash), a zero
// size makes the collection's parser loop for ever. So before HDF5 opens a file for reading,
// every collection in it is checked against the file format specification (HDF5 File Format
// Specification 3.0, III.E "Global Heap"): header "GCOL", version 1, 3 reserved bytes, the
// collection size (8 bytes, header included, at least 4096); then objects of a 16-byte header
// (index 2, reference count 2, reserved 4, size 8) and their data padded to 8 bytes, up to the
// free-space object (index 0) whose size is the rest; the objects must fill the collection
// exactly, with no index twice. A single damaged byte of a size or an index breaks that.
// Returns "" or what is wrong, naming the collection's byte offset.
std::string damaged_global_heap(const std::string& name) {
  std::ifstream in(name, std::ios::binary);
  if (!in) return {};
  in.seekg(0, std::ios::end);
  const auto file_size = static_cast<std::uint64_t>(in.tellg());
  auto u64 = [](const unsigned char* p) {
    std::uint64_t v = 0;
    for (int k = 7; k >= 0; --k) v = (v << 8) | p[k];
    return v;
  };
  constexpr std::size_t kBlock = std::size_t{1} << 20;
  constexpr unsigned char kHeader[8] = {'G', 'C', 'O', 'L', 1, 0, 0, 0};
  std::vector<unsigned char> block(kBlock + sizeof kHeader);
  for (std::uint64_t base = 0; base < file_size; base += kBlock) {
    in.clear();
    in.seekg(static_cast<std::streamoff>(base));
    in.read(reinterpret_cast<char*>(block.data()), static_cast<std::streamsize>(block.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    for (std::size_t k = 0; k + sizeof kHeader <= got && k < kBlock; ++k) {
      if (std::memcmp(block.data() + k, kHeader, sizeof kHeader) != 0) continue;
      const std::uint64_t start = base + k;
      const std::string where = "global heap collection at byte " + std::to_string(start) + " ";
      std::vector<unsigned char> c(16);
      in.clear();
      in.seekg(static_cast<std::streamoff>(start));
      in.read(reinterpret_cast<char*>(c.data()), 16);
      const std::uint64_t size = u64(c.data() + 8);
      if (size < 4096 || size > file_size - start) return where + "has an impossible size";
      c.resize(size);
      in.read(reinterpret_cast<char*>(c.data() + 16), static_cast<std::streamsize>(size - 16));
      if (static_cast<std::uint64_t>(in.gcount()) != size - 16) return where + "is cut short";
      std::vector<bool> seen(65536, false);
      std::uint64_t at = 16;
      while (at < size) {
        if (size - at < 16) break;  // a tail too short for an object header is free space
        const unsigned idx = c[at] | (c[at + 1] << 8);
        const std::uint64_t object = u64(c.data() + at + 8);
        const std::uint64_t need = idx > 0 ? 16 + (object + 7) / 8 * 8 : object;
        if (idx > 0 && seen[idx]) return where + "holds object " + std::to_string(idx) + " twice";
        if (idx > 0) seen[idx] = true;
        if (need == 0 || object > size || need > size - at)
          return where + "has objects that overrun it";
        at += need;
      }
      in.clear();
    }
  }
  return {};
}

Handle open_file(const std::string& name, File::Mode mode, Times times) {
  silence_hdf5_errors();
  if (mode != File::Mode::truncate)
    if (const std::string heap = damaged_global_heap(name); !heap.empty())
      throw Error("cannot open file", name, std::string(kDamagedHeap) + ": " + heap);
  hid_t id = -1;
  switch (mode) {
    case File::Mode::truncate:
      // The file creation properties are the root group's creation properties (its times).
      id = H5Fcreate(name.c_str(), H5F_ACC_TRUNC,
                     or_default(creation_props(H5P_FILE_CREATE, times, name)),
                     writer_access_props(name).get());
      break;
    case File::Mode::read:
      id = H5Fopen(name.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      break;
    case File::Mode::read_write:
      id = H5Fopen(name.c_str(), H5F_ACC_RDWR, writer_access_props(name).get());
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

// ---- strings and attribute names (the fit record, apps/io/fit_hdf5) ---------------------------

namespace {

herr_t collect_attr_name(hid_t, const char* name, const H5A_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->emplace_back(name);
  return 0;
}

}  // namespace

void Group::write(const std::string& name, const std::vector<std::string>& v) {
  const std::string w = where(name);
  std::size_t width = 1;  // HDF5 has no zero-length string type
  for (const std::string& s : v) width = std::max(width, s.size());
  std::string flat(v.size() * width, '\0');
  for (std::size_t k = 0; k < v.size(); ++k) std::copy(v[k].begin(), v[k].end(), &flat[k * width]);
  Handle type(check_id(H5Tcopy(H5T_C_S1), "cannot create string type", w));
  check(H5Tset_size(type.get(), width), "cannot size string type", w);
  check(H5Tset_strpad(type.get(), H5T_STR_NULLPAD), "cannot set string padding", w);
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "cannot set string charset", w);
  create_parents(id(), name, times_, w);
  const std::vector<hsize_t> extent = {v.size()};
  Handle space(check_id(H5Screate_simple(1, extent.data(), nullptr), "cannot create dataspace", w));
  Handle dcpl = creation_props(H5P_DATASET_CREATE, times_, w);
  if (!v.empty()) {
    if (!dcpl.valid())
      dcpl = Handle(check_id(H5Pcreate(H5P_DATASET_CREATE), "cannot create property list", w));
    checksummed_chunks(dcpl.get(), extent, width, w);
  }
  Handle ds(check_id(H5Dcreate2(id(), name.c_str(), type.get(), space.get(), H5P_DEFAULT,
                                or_default(dcpl), H5P_DEFAULT),
                     "cannot create dataset (does it already exist?)", w));
  if (!v.empty())
    check(H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, flat.data()),
          "cannot write dataset", w);
}

std::vector<std::string> Group::read_strings(const std::string& name) const {
  const std::string w = where(name);
  Handle ds(check_id(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), "no such dataset", w));
  Handle space(check_id(H5Dget_space(ds.get()), "cannot read dataspace", w));
  if (H5Sget_simple_extent_ndims(space.get()) != 1) fail("expected a 1-D dataset", w);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space.get(), &n, nullptr);
  Handle type(check_id(H5Dget_type(ds.get()), "cannot read datatype", w));
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) > 0)
    fail("expected a dataset of fixed-length strings", w);
  std::vector<std::string> out;
  if (n == 0) return out;
  const std::size_t width = H5Tget_size(type.get());
  Handle mem(check_id(H5Tcopy(type.get()), "cannot copy string type", w));
  std::string flat(n * width, '\0');
  check(H5Dread(ds.get(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, flat.data()),
        "cannot read dataset", w);
  for (std::size_t k = 0; k < n; ++k) {
    std::string s = flat.substr(k * width, width);
    out.push_back(s.substr(0, s.find('\0')));
  }
  return out;
}

std::vector<std::string> Group::attr_names(const std::string& object) const {
  const std::string w = where(object);
  Handle obj = open_object(id(), object, w);
  std::vector<std::string> names;
  hsize_t index = 0;
  check(H5Aiterate2(obj.get(), H5_INDEX_NAME, H5_ITER_INC, &index, collect_attr_name, &names),
        "cannot list attributes", w);
  return names;
}

}  // namespace tridem::app::h5
