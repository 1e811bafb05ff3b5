#pragma once
// Private to the HDF5 layer (io/hdf5.cpp: errors, handles, groups and files; io/hdf5_data.cpp:
// datasets and attributes): the HDF5 C API helpers both halves use. Nothing outside io/hdf5*.cpp
// includes this header (it includes hdf5.h).
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

#include "io/hdf5.hpp"

namespace tridem::app::h5::detail {

// Why the HDF5 call that just failed failed, from HDF5's error stack (kDamagedChecksum,
// kDamagedTruncated, kOpenForWrite, kLocked, or HDF5's own description of the innermost error).
std::string hdf5_cause();
[[noreturn]] void fail(const std::string& what, const std::string& where);
hid_t check_id(hid_t id, const std::string& what, const std::string& where);
void check(herr_t status, const std::string& what, const std::string& where);
// The answer of an H5*exists call: > 0 yes, 0 no. A failure on a damaged file is an Error; any
// other failure (a path through a dataset, say) means no.
bool exists_answer(htri_t status, const std::string& what, const std::string& where);

std::vector<std::string> split_path(const std::string& path);
// Object creation properties: none (H5P_DEFAULT, which records modification times) or a list
// that switches the times off.
Handle creation_props(hid_t kind, Times times, const std::string& where);
hid_t or_default(const Handle& props);
// Creates the missing groups above `path` (relative to loc), with the File's time setting.
void create_parents(hid_t loc, const std::string& path, Times times, const std::string& where);
// Opens `object` below loc ("" = loc itself) for attribute access.
Handle open_object(hid_t loc, const std::string& object, const std::string& where);

// The memory and file types of the element types tridem stores (standard little-endian files).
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

}  // namespace tridem::app::h5::detail
