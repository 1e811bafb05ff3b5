// The HDF5 layer's datasets and attributes (io/hdf5.hpp): typed reads and writes, checksummed
// chunked storage, fixed-length strings.
#include <algorithm>
#include <cstdint>
#include <type_traits>

#include "io/hdf5.hpp"
#include "io/hdf5_internal.hpp"

namespace tridem::app::h5 {

using namespace detail;

namespace {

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

// Strings are written with a fixed length: exactly the value's bytes and a terminating NUL,
// UTF-8. A fixed-length string attribute lives in its object's header, which the 1.10 format
// checksums, where a variable-length one would live in the global heap, which has no checksum
// (and whose damaged sizes make HDF5 1.10 crash or loop). h5py reads them as bytes
// (numpy.bytes_; docs/run-file.md).
Handle fixed_string_type(const std::string& value, const std::string& where) {
  if (value.find('\0') != std::string::npos)
    throw Error("cannot store a string holding a NUL byte", where, "");
  Handle type(check_id(H5Tcopy(H5T_C_S1), "cannot create string type", where));
  check(H5Tset_size(type.get(), value.size() + 1), "cannot size string type", where);
  check(H5Tset_strpad(type.get(), H5T_STR_NULLTERM), "cannot set string padding", where);
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "cannot set string charset", where);
  return type;
}

// The memory type that reads a variable-length string (files written before tridem wrote fixed
// lengths, and other programs' files), in the charset of the file's type.
Handle variable_string_type(hid_t file_type, const std::string& where) {
  Handle type(check_id(H5Tcopy(H5T_C_S1), "cannot create string type", where));
  check(H5Tset_size(type.get(), H5T_VARIABLE), "cannot size string type", where);
  check(H5Tset_cset(type.get(), H5Tget_cset(file_type)), "cannot set string charset", where);
  return type;
}

}  // namespace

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

namespace {

// A dimension read from the file sizes no allocation unchecked (issue 27, docs/fuzzing.md): a
// dataset must store every byte its extent claims. tridem writes its datasets whole and without
// compression (Fletcher32 adds 4 bytes per chunk), so an extent damaged or made up (400 million
// rows over chunks never written: a 4 kB file asking for 6.4 GB) is refused before the vector
// that would hold it is allocated.
void check_stored(hid_t ds, hsize_t elements, std::size_t element_bytes, const std::string& w) {
  hsize_t bytes = 0;
  if (__builtin_mul_overflow(elements, static_cast<hsize_t>(element_bytes), &bytes) ||
      H5Dget_storage_size(ds) < bytes)
    fail("the dataset stores fewer bytes than its extent holds (damaged or made up)", w);
}

}  // namespace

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
  hsize_t elements = 0;
  if (__builtin_mul_overflow(extent[0], rank == 2 ? extent[1] : 1, &elements))
    fail("the dataset's extent overflows", w);
  check_stored(ds.get(), elements, H5Tget_size(type.get()), w);
  std::vector<T> out(static_cast<std::size_t>(elements));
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
  const Handle type = fixed_string_type(value, w);
  create_attr(id(), object, key, type.get(), type.get(), value.c_str(), w);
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
  const htri_t variable = H5Tis_variable_str(type.get());
  if (variable < 0) fail("cannot read attribute type", w);
  if (variable > 0) {
    // HDF5 reads it from the global heap, which no checksum covers (docs/run-file.md).
    Handle mem = variable_string_type(type.get(), w);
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
  check_stored(ds.get(), n, width, w);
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
