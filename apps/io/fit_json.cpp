// The JSON form of the fit record (--json, -o fit.json), written and read by walking the field
// table (io/fit_schema.hpp): objects nest by the key's parts, every value in the shape its C++
// type gives it.
#include <fstream>

#include <nlohmann/json.hpp>

#include "common/errors.hpp"
#include "io/fit_record.hpp"
#include "io/fit_schema.hpp"

namespace tridem::app {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace fit_schema;

// ---- values ----------------------------------------------------------------------------------

// Doubles keep their type (NaN is dumped as null), integers theirs, so the text is what the
// writer before the table printed.
template <class T>
json to_value(const T& v) {
  return json(v);
}
json to_value(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index k = 0; k < m.cols(); ++k) row.push_back(m(i, k));
    rows.push_back(row);
  }
  return rows;
}
json to_value(const ParamNodes& n) {
  json nodes = json::array();
  for (const fit::Vector& v : n.nodes) {
    json node = json::object();
    for (int i = 0; i < fit::kParamCount; ++i)
      if (i != fit::kPs) node[std::string(kParamKey[i])] = v[i];
    nodes.push_back(node);
  }
  return nodes;
}

json to_value(const Minima& m) {
  json list = json::array();
  for (const FitMinimumRecord& x : m.list)
    list.push_back({{"ps", x.ps},
                    {"apex_deg", x.apex_deg},
                    {"tip_x", x.tip_x},
                    {"tip_y", x.tip_y},
                    {"slip", x.slip},
                    {"rms", x.rms},
                    {"converged", x.converged}});
  return list;
}

// A number, NaN for null.
bool number(const json& j, double& out) {
  if (!j.is_null() && !j.is_number()) return false;
  out = j.is_null() ? NAN : j.get<double>();
  return true;
}
bool from_value(const json& j, double& out) {
  return number(j, out);
}
bool from_value(const json& j, long& out) {
  if (!j.is_number_integer()) return false;
  out = j.get<long>();
  return true;
}
bool from_value(const json& j, bool& out) {
  if (!j.is_boolean()) return false;
  out = j.get<bool>();
  return true;
}
bool from_value(const json& j, std::string& out) {
  if (!j.is_string()) return false;
  out = j.get<std::string>();
  return true;
}
template <class T>
bool from_value(const json& j, std::vector<T>& out) {
  if (!j.is_array()) return false;
  out.clear();
  for (const json& e : j) {
    T v{};
    if (!from_value(e, v)) return false;
    out.push_back(v);
  }
  return true;
}
bool from_value(const json& j, std::vector<bool>& out) {
  if (!j.is_array()) return false;
  out.clear();
  for (const json& e : j) {
    if (!e.is_boolean()) return false;
    out.push_back(e.get<bool>());
  }
  return true;
}
bool from_value(const json& j, Eigen::MatrixXd& out) {
  std::vector<std::vector<double>> rows;
  if (!from_value(j, rows)) return false;
  const std::size_t cols = rows.empty() ? 0 : rows.front().size();
  out.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(cols));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].size() != cols) return false;
    for (std::size_t k = 0; k < cols; ++k)
      out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = rows[i][k];
  }
  return true;
}
bool from_value(const json& j, ParamNodes& out) {
  if (!j.is_array()) return false;
  for (const json& node : j) {
    if (!node.is_object()) return false;
    fit::Vector v;
    v.fill(NAN);
    for (int i = 0; i < fit::kParamCount; ++i)
      if (const auto it = node.find(std::string(kParamKey[i])); i != fit::kPs && it != node.end())
        if (!number(*it, v[i])) return false;
    out.nodes.push_back(v);
  }
  return true;
}
bool from_value(const json& j, Minima& out) {
  if (!j.is_array()) return false;
  for (const json& e : j) {
    if (!e.is_object()) return false;
    FitMinimumRecord x;
    for (auto [key, slot] :
         {std::pair{"ps", &x.ps}, std::pair{"apex_deg", &x.apex_deg}, std::pair{"tip_x", &x.tip_x},
          std::pair{"tip_y", &x.tip_y}, std::pair{"slip", &x.slip}, std::pair{"rms", &x.rms}})
      if (const auto it = e.find(key); it != e.end() && !number(*it, *slot)) return false;
    if (const auto it = e.find("converged"); it != e.end() && !from_value(*it, x.converged))
      return false;
    out.list.push_back(x);
  }
  return true;
}
bool from_value(const json& j, Object&) {
  return j.is_object();
}

template <class T>
constexpr const char* shape_text() {
  if constexpr (std::is_same_v<T, double>)
    return "a number";
  else if constexpr (std::is_same_v<T, long>)
    return "an integer";
  else if constexpr (std::is_same_v<T, bool>)
    return "true or false";
  else if constexpr (std::is_same_v<T, std::string>)
    return "a string";
  else if constexpr (std::is_same_v<T, Reals>)
    return "an array of numbers";
  else if constexpr (std::is_same_v<T, Integers>)
    return "an array of integers";
  else if constexpr (std::is_same_v<T, std::vector<bool>>)
    return "an array of true/false";
  else if constexpr (std::is_same_v<T, Texts>)
    return "an array of strings";
  else if constexpr (std::is_same_v<T, Eigen::MatrixXd>)
    return "an array of equal rows of numbers";
  else if constexpr (std::is_same_v<T, ParamNodes>)
    return "an array of objects of numbers";
  else if constexpr (std::is_same_v<T, Minima>)
    return "an array of objects {ps, apex_deg, tip_x, tip_y, slip, rms, converged}";
  else
    return "an object";
}

// ---- the walk --------------------------------------------------------------------------------

template <class T>
void write_field(json& root, const FitField<T>& f, const FitRecord& r) {
  if (!f.stored(r)) return;
  json* slot = &root;
  for (std::size_t k = 0; k < f.key.depth(); ++k) slot = &(*slot)[std::string(f.key.part[k])];
  if constexpr (std::is_same_v<T, Object>) {
    if (!slot->is_object()) *slot = json::object();
  } else {
    *slot = to_value(f.access.get(r));
  }
}

struct Source {
  const fs::path& path;
  const std::string& field;
  [[noreturn]] void fail(const std::string& rule) const {
    throw input_error(field, path.string(), "fit JSON " + rule);
  }
};

template <class T>
void read_field(const json& root, const FitField<T>& f, FitRecord& r, const Source& src) {
  const json* object = &root;
  for (std::size_t k = 0; k + 1 < f.key.depth(); ++k) {
    const auto it = object->find(std::string(f.key.part[k]));
    if (it == object->end() || it->is_null()) return;  // the object is absent: so is the field
    if (!it->is_object()) src.fail("\"" + f.key.path('.', k + 1) + "\" must be an object");
    object = &*it;
  }
  const std::string key = f.key.path('.');
  const auto it = object->find(std::string(f.key.leaf()));
  if (it == object->end()) {
    if (f.need == Need::required) src.fail("has no \"" + key + "\" (" + shape_text<T>() + ")");
    return;
  }
  T value{};
  if (!from_value(*it, value)) src.fail("\"" + key + "\" must be " + shape_text<T>());
  if constexpr (std::is_same_v<T, double>)
    if (f.need == Need::required && std::isnan(value)) src.fail("has no number \"" + key + "\"");
  f.access.set(r, std::move(value));
}

}  // namespace

std::string fit_json(const FitRecord& record) {
  json j = json::object();
  for_each_fit_field([&](const auto& f) { write_field(j, f, record); });
  return j.dump(2);
}

FitRecord read_fit_json(const fs::path& path, const std::string& field) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw input_error(field, path.string(), "fit JSON file does not exist");
  std::ifstream in(path);
  json j;
  try {
    in >> j;
  } catch (const json::exception& e) {
    throw input_error(field, path.string(), std::string("not JSON: ") + e.what());
  }
  if (!j.is_object())
    throw input_error(field, path.string(), "fit JSON must be an object (tridem fit --json)");
  const Source src{path, field};
  FitRecord r = empty_fit_record();
  r.source = path.string();
  for_each_fit_field([&](const auto& f) { read_field(j, f, r, src); });
  if (const std::string problem = shape_problem(r, '.'); !problem.empty()) src.fail(problem);
  return r;
}

}  // namespace tridem::app
