#pragma once
// What the readers of tridem's HDF5 files (run files, checkpoints, assembly files: io/run_reader,
// io/run_file) check before they hand out a number. A file that does not hold the layout is the
// input's fault (truncated, foreign, incomplete): the checks phrase what is wrong ("dataset
// /frames/1000/position is missing") as a ReadFailure, and explained() turns it into an
// InputError with the file's path. A damaged file (an HDF5 checksum fails, the file is truncated)
// surfaces as an h5::Error whose damaged() is true, reported with the damaged object's path.
// Private to io/run_*.cpp.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "common/errors.hpp"
#include "common/limits.hpp"
#include "io/hdf5.hpp"

namespace tridem::app::run_checks {

struct ReadFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The in-file path of `name` below `g` ("/frames/1000/position").
std::string path_of(const h5::Group& g, const std::string& name);
// The group `name` of `parent`; a ReadFailure if it is missing.
h5::Group group(const h5::Group& parent, const std::string& name);

// Runs `read`; an HDF5 error other than damage becomes the ReadFailure `problem` (damage
// propagates as it is, to be reported as such).
template <class Read>
auto or_fail(Read read, const std::string& problem) {
  try {
    return read();
  } catch (const h5::Error& e) {
    if (e.damaged()) throw;
    throw ReadFailure(problem);
  }
}

std::vector<std::string> member_names(const h5::Group& g);

// A scalar attribute of `g` (or of its child `object`): std::string, double, std::int64_t,
// std::int32_t or std::uint64_t.
template <class T>
T attribute(const h5::Group& g, const std::string& name, const std::string& object = "") {
  const std::string where =
      "attribute " + name + " of " + (object.empty() ? g.path() : path_of(g, object));
  const h5::AttrInfo a = g.attr_info(name, object);
  if (!a.exists) throw ReadFailure(where + " is missing");
  if constexpr (std::is_same_v<T, std::string>) {
    if (!a.is_string) throw ReadFailure(where + " is not a string");
  }
  if (a.elements != 1) throw ReadFailure(where + " is not a scalar");
  return or_fail(
      [&] {
        if constexpr (std::is_same_v<T, std::string>)
          return g.attr_string(name, object);
        else if constexpr (std::is_same_v<T, double>)
          return g.attr_double(name, object);
        else if constexpr (std::is_same_v<T, std::int64_t>)
          return g.attr_int64(name, object);
        else if constexpr (std::is_same_v<T, std::int32_t>)
          return g.attr_int32(name, object);
        else
          return g.attr_uint64(name, object);
      },
      where +
          (std::is_same_v<T, std::string> ? " is unreadable" : " is unreadable or not a number"));
}

// Rules for floating-point values.
bool finite_coordinate(double v);  // finite and within +-kMaxCoordinate (common/limits.hpp)
bool finite_number(double v);
bool positive_number(double v);  // finite and > 0
inline constexpr const char* kFiniteRule = "must be finite";
inline constexpr const char* kPositiveRule = "must be a finite number > 0";
// Coordinates, lengths, masses and velocities: finite and far from overflow.
const char* bounded_rule();

// A floating-point attribute that must satisfy `rule_ok`; `rule` says what it must be.
double checked_attribute(const h5::Group& g, const std::string& name, bool (*rule_ok)(double),
                         const char* rule, const std::string& object = "");

// Checks that dataset `name` has rank 1 (cols == 0) or is rows x cols (`rows` < 0: any row
// count); returns its row count. Reads the dataset's metadata only.
long check_dataset(const h5::Group& g, const std::string& name, long rows, std::size_t cols);

// Dataset `name` checked by check_dataset, then read by `read` (a Group reader).
template <class Read>
auto dataset(const h5::Group& g, const std::string& name, long rows, std::size_t cols, Read read) {
  check_dataset(g, name, rows, cols);
  return or_fail([&] { return (g.*read)(name); }, "dataset " + path_of(g, name) + " is unreadable");
}

// Every value of a floating-point dataset must pass `ok` (finite coordinates, positive lengths).
void check_doubles(const double* values, Eigen::Index count, const h5::Group& g,
                   const std::string& name, bool (*ok)(double), const char* rule);
template <class Values>
void check_values(const Values& values, const h5::Group& g, const std::string& name,
                  bool (*ok)(double), const char* rule) {
  check_doubles(values.data(), static_cast<Eigen::Index>(values.size()), g, name, ok, rule);
}

// Integer codes that index or classify: every value in [lo, hi].
template <class Int>
void check_range(const std::vector<Int>& values, const h5::Group& g, const std::string& name,
                 long long lo, long long hi) {
  for (std::size_t k = 0; k < values.size(); ++k)
    if (values[k] < lo || values[k] > hi)
      throw ReadFailure("dataset " + path_of(g, name) + " holds " + std::to_string(values[k]) +
                        " (element " + std::to_string(k) + "): values must lie in [" +
                        std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

Eigen::VectorXd eigen_vector(const h5::Group& g, const std::string& name, long rows);
// An N x 2 dataset of coordinates (positions, displacements, outlines, profiles).
Eigen::Matrix2Xd points(const h5::Group& g, const std::string& name, long rows);
// Lengths or masses (radius, mass).
Eigen::VectorXd bounded_vector(const h5::Group& g, const std::string& name, long rows);

// A group name that must be a step number (/frames/<step>, /displacement/<a>_<b>).
long parse_step(const std::string& text, const std::string& where);

// Opens `path` read-only; an InputError naming `field` when it is missing, damaged, marked as
// open for writing or locked, or not HDF5.
h5::File open_file_for_reading(const std::filesystem::path& path, const std::string& field);

// Runs `read`; a ReadFailure or an HDF5 error becomes an InputError naming `field` and the path,
// prefixed by `what` ("not a tridem run file"), or by "damaged file" with the damaged object's
// path when a checksum failed or the file is truncated.
template <class Read>
auto explained(const std::filesystem::path& path, const std::string& field, const std::string& what,
               Read read) {
  try {
    return read();
  } catch (const ReadFailure& e) {
    throw input_error(field, path.string(), what + ": " + e.what());
  } catch (const h5::Error& e) {
    if (e.damaged()) throw input_error(field, path.string(), h5::damage_text(e, path.string()));
    throw input_error(field, path.string(), what + ": " + e.what());
  }
}

// open_file_for_reading, then `read(file)` explained.
template <class Read>
auto read_or_explain(const std::filesystem::path& path, const std::string& field,
                     const std::string& what, Read read) {
  const h5::File file = open_file_for_reading(path, field);
  return explained(path, field, what, [&] { return read(file); });
}

}  // namespace tridem::app::run_checks
