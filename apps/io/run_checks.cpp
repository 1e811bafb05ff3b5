#include "io/run_checks.hpp"

#include <charconv>
#include <optional>
#include <sstream>

#include "common/steps.hpp"

namespace tridem::app::run_checks {

std::string path_of(const h5::Group& g, const std::string& name) {
  return g.path() == "/" ? "/" + name : g.path() + "/" + name;
}

h5::Group group(const h5::Group& parent, const std::string& name) {
  if (!parent.exists(name)) throw ReadFailure("group " + path_of(parent, name) + " is missing");
  return parent.open_group(name);
}

std::vector<std::string> member_names(const h5::Group& g) {
  return or_fail([&] { return g.children(); }, "group " + g.path() + " cannot be listed");
}

bool finite_coordinate(double v) {
  return std::isfinite(v) && std::abs(v) <= kMaxCoordinate;
}
bool finite_number(double v) {
  return std::isfinite(v);
}
bool positive_number(double v) {
  return std::isfinite(v) && v > 0;
}

const char* bounded_rule() {
  static const std::string rule = [] {
    std::ostringstream s;
    s << "must be finite and within +-" << kMaxCoordinate;
    return s.str();
  }();
  return rule.c_str();
}

double checked_attribute(const h5::Group& g, const std::string& name, bool (*rule_ok)(double),
                         const char* rule, const std::string& object) {
  const double v = attribute<double>(g, name, object);
  if (!rule_ok(v)) {
    std::ostringstream msg;
    msg << "attribute " << name << " of " << (object.empty() ? g.path() : path_of(g, object))
        << " = " << v << ": " << rule;
    throw ReadFailure(msg.str());
  }
  return v;
}

long check_dataset(const h5::Group& g, const std::string& name, long rows, std::size_t cols) {
  const std::string where = "dataset " + path_of(g, name);
  const std::vector<std::size_t> dims =
      or_fail([&] { return g.shape(name); }, where + " is missing");
  const std::size_t want_rank = cols == 0 ? 1 : 2;
  if (dims.size() != want_rank)
    throw ReadFailure(where + " has rank " + std::to_string(dims.size()) + ", expected " +
                      std::to_string(want_rank));
  if (cols != 0 && dims[1] != cols)
    throw ReadFailure(where + " has " + std::to_string(dims[1]) + " columns, expected " +
                      std::to_string(cols));
  if (rows >= 0 && dims[0] != static_cast<std::size_t>(rows))
    throw ReadFailure(where + " has " + std::to_string(dims[0]) + " rows, expected " +
                      std::to_string(rows));
  return static_cast<long>(dims[0]);
}

void check_doubles(const double* v, Eigen::Index count, const h5::Group& g, const std::string& name,
                   bool (*ok)(double), const char* rule) {
  for (Eigen::Index k = 0; k < count; ++k)
    if (!ok(v[k])) {
      std::ostringstream msg;
      msg << "dataset " << path_of(g, name) << " holds " << v[k] << " (element " << k
          << "): " << rule;
      throw ReadFailure(msg.str());
    }
}

Eigen::VectorXd eigen_vector(const h5::Group& g, const std::string& name, long rows) {
  std::vector<double> v = dataset(g, name, rows, 0, &h5::Group::read_doubles);
  return Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

Eigen::Matrix2Xd points(const h5::Group& g, const std::string& name, long rows) {
  Eigen::Matrix2Xd p = dataset(g, name, rows, 2, &h5::Group::read_points);
  check_values(p, g, name, finite_coordinate, bounded_rule());
  return p;
}

Eigen::VectorXd bounded_vector(const h5::Group& g, const std::string& name, long rows) {
  Eigen::VectorXd v = eigen_vector(g, name, rows);
  check_values(v, g, name, finite_coordinate, bounded_rule());
  return v;
}

long parse_step(const std::string& text, const std::string& where) {
  if (const std::optional<long> step = step_number(text)) return *step;
  throw ReadFailure(where + "/" + text + " is not named by a step number");
}

h5::File open_file_for_reading(const std::filesystem::path& path, const std::string& field) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw input_error(field, path.string(), "file does not exist");
  try {
    return h5::File(path.string(), h5::File::Mode::read);
  } catch (const h5::Error& e) {
    if (e.damaged()) throw input_error(field, path.string(), h5::damage_text(e, path.string()));
    if (e.cause == h5::kOpenForWrite || e.cause == h5::kLocked)
      throw input_error(field, path.string(), e.cause);
    throw input_error(field, path.string(),
                      "not a readable HDF5 file (truncated or another format)");
  }
}

}  // namespace tridem::app::run_checks
