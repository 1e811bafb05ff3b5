// The two forms of the fit record (apps/io/fit_schema.hpp): a record written as JSON and as an
// HDF5 group, each read back generically (every key of the JSON tree, every attribute, dataset
// and group of the HDF5 tree, without the field table), holds the same keys with the same values
// in the same shapes; each form read back by its reader equals the original; docs/fit.md lists
// every field of the table.
#include <catch2/catch.hpp>

#include <fstream>
#include <iterator>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "fit_record_sample.hpp"
#include "io/fit_record.hpp"
#include "io/fit_schema.hpp"
#include "io/hdf5.hpp"

namespace fs = std::filesystem;
namespace h5 = tridem::app::h5;
using nlohmann::json;
using tridem::app::FitRecord;

namespace {

// One key of a form: an object (group), or a value with its shape. Numbers hold booleans as 1
// and 0 and null as NaN; an empty array has no element type in JSON, so it is `empty` in both.
struct Leaf {
  enum class Kind { object, number, text, empty } kind = Kind::object;
  std::vector<std::size_t> shape;  // {} for a scalar
  std::vector<double> numbers;
  std::vector<std::string> texts;
};
using Leaves = std::map<std::string, Leaf>;

std::string child(const std::string& key, const std::string& name) {
  return key.empty() ? name : key + "." + name;
}

double json_number(const json& j) {
  if (j.is_boolean()) return j.get<bool>() ? 1.0 : 0.0;
  return j.is_null() ? NAN : j.get<double>();
}

void flatten(const json& j, const std::string& key, Leaves& out) {
  if (j.is_object()) {
    if (!key.empty()) out[key] = Leaf{};
    for (const auto& [name, value] : j.items()) flatten(value, child(key, name), out);
    return;
  }
  Leaf leaf;
  if (j.is_array() && j.empty()) {
    leaf.kind = Leaf::Kind::empty;
    leaf.shape = {0};
  } else if (j.is_array() && j.front().is_object()) {  // an array of objects: a group of groups
    out[key] = Leaf{};
    for (std::size_t k = 0; k < j.size(); ++k) flatten(j[k], child(key, std::to_string(k)), out);
    return;
  } else if (j.is_array() && j.front().is_array()) {  // rows
    leaf.kind = Leaf::Kind::number;
    leaf.shape = {j.size(), j.front().size()};
    for (const json& row : j)
      for (const json& v : row) leaf.numbers.push_back(json_number(v));
  } else if (j.is_array()) {
    leaf.shape = {j.size()};
    leaf.kind = j.front().is_string() ? Leaf::Kind::text : Leaf::Kind::number;
    for (const json& v : j)
      if (v.is_string())
        leaf.texts.push_back(v.get<std::string>());
      else
        leaf.numbers.push_back(json_number(v));
  } else if (j.is_string()) {
    leaf.kind = Leaf::Kind::text;
    leaf.texts = {j.get<std::string>()};
  } else {
    leaf.kind = Leaf::Kind::number;
    leaf.numbers = {json_number(j)};
  }
  out[key] = leaf;
}

void flatten(const h5::Group& g, const std::string& key, Leaves& out) {
  if (!key.empty()) out[key] = Leaf{};
  for (const std::string& name : g.attr_names()) {
    Leaf leaf;
    if (g.attr_info(name).is_string) {
      leaf.kind = Leaf::Kind::text;
      leaf.texts = {g.attr_string(name)};
    } else {
      leaf.kind = Leaf::Kind::number;
      leaf.numbers = {g.attr_double(name)};
    }
    out[child(key, name)] = leaf;
  }
  for (const std::string& name : g.children()) {
    try {
      flatten(g.open_group(name), child(key, name), out);
      continue;
    } catch (const h5::Error&) {  // a dataset
    }
    Leaf leaf;
    leaf.shape = g.shape(name);
    leaf.kind = Leaf::Kind::number;
    if (leaf.shape.size() == 2) {
      const Eigen::MatrixXd m = g.read_matrix(name);
      for (Eigen::Index i = 0; i < m.rows(); ++i)
        for (Eigen::Index k = 0; k < m.cols(); ++k) leaf.numbers.push_back(m(i, k));
    } else if (leaf.shape == std::vector<std::size_t>{0}) {
      leaf.kind = Leaf::Kind::empty;
    } else {
      try {
        leaf.numbers = g.read_doubles(name);
      } catch (const h5::Error&) {
        try {
          for (std::int64_t v : g.read_int64(name)) leaf.numbers.push_back(static_cast<double>(v));
        } catch (const h5::Error&) {
          leaf.kind = Leaf::Kind::text;
          leaf.texts = g.read_strings(name);
        }
      }
    }
    out[child(key, name)] = leaf;
  }
}

Leaves json_form(const fs::path& path) {
  std::ifstream in(path);
  Leaves out;
  flatten(json::parse(in), "", out);
  return out;
}

Leaves hdf5_form(const fs::path& path) {
  const h5::File f(path.string(), h5::File::Mode::read);
  Leaves out;
  flatten(f.open_group("fit"), "", out);
  return out;
}

std::set<std::string> keys(const Leaves& leaves) {
  std::set<std::string> out;
  for (const auto& [key, leaf] : leaves) out.insert(key);
  return out;
}

// Writes `record` in both forms and compares them key by key; returns the JSON form's keys.
std::set<std::string> check_forms_agree(const FitRecord& record, const std::string& name) {
  const fs::path json_path = tridem::test::fit_temp_file(name + ".json");
  const fs::path h5_path = tridem::test::fit_temp_file(name + ".h5");
  tridem::app::write_fit_file(json_path, record);
  tridem::app::write_fit_file(h5_path, record);
  const Leaves from_json = json_form(json_path);
  const Leaves from_h5 = hdf5_form(h5_path);
  CHECK(keys(from_json) == keys(from_h5));
  // The keys are those of the table's rows written for this record (a profile node's values
  // belong to the refitted row).
  std::set<std::string> expected, written;
  tridem::app::fit_schema::for_each_fit_field([&](const auto& f) {
    if (f.stored(record)) expected.insert(f.key.path('.'));
  });
  for (const std::string& key : keys(from_json))
    if (key.rfind("ps_profile.refitted.", 0) != 0) written.insert(key);
  CHECK(written == expected);
  for (const auto& [key, a] : from_json) {
    const auto it = from_h5.find(key);
    if (it == from_h5.end()) continue;
    const Leaf& b = it->second;
    INFO(name << ": key " << key);
    CHECK(static_cast<int>(a.kind) == static_cast<int>(b.kind));
    CHECK(a.shape == b.shape);
    CHECK(tridem::test::same_numbers(a.numbers, b.numbers));
    CHECK(a.texts == b.texts);
  }
  // Each form read back by its own reader is the record.
  tridem::test::check_same_record(record, tridem::app::read_fit_json(json_path, "--fit"));
  const auto back = tridem::app::read_fit_group(h5_path, "fit");
  REQUIRE(back.has_value());
  tridem::test::check_same_record(record, *back);
  fs::remove(json_path);
  fs::remove(h5_path);
  return keys(from_json);
}

}  // namespace

TEST_CASE("fit record forms: JSON and HDF5 hold the same keys with the same values",
          "[apps][fit][record]") {
  const std::set<std::string> full = check_forms_agree(tridem::test::full_fit_record(), "full");
  const std::set<std::string> sparse =
      check_forms_agree(tridem::test::sparse_fit_record(), "sparse");
  // The comparison saw the nested keys of both kinds of record: the map's minimum, a profile
  // node's value, a free parameter's bounds; and the empty sigma object of a fit with none free.
  for (const char* key : {"misfit_map.minimum.ps", "ps_profile.refitted.2.tip_x", "bounds.ps",
                          "sigma.tip_x", "frames", "profile_improved", "robust_cost"})
    CHECK(full.count(key) == 1);
  CHECK(sparse.count("sigma") == 1);
  CHECK(sparse.count("sigma.ps") == 0);
  CHECK(sparse.count("misfit_map") == 0);
}

TEST_CASE("fit record forms: a record made by make_fit_record reads back from both forms",
          "[apps][fit][record]") {
  namespace fit = tridem::fit;
  fit::FitProblem problem;
  problem.mode = fit::Mode::traces;
  problem.parameters.spec[fit::kPs] = {1.0, 0.0, 4.0, true};
  problem.parameters.spec[fit::kApex] = {1.0, 0.2, 2.5, true};
  problem.parameters.spec[fit::kSlip] = {3.0, 1.0, 6.0, true};
  problem.parameters.spec[fit::kFaultAngle] = {0.7, 0.3, 1.4, false};
  problem.parameters.spec[fit::kConcentration] = {1.0, 0.3, 5.0, false};
  fit::FitResult r;
  r.values = {1.5, 1.1, 0.0, 0.0, 3.5, 0.7, 1.0};
  r.sigma = {0.05, 0.01, NAN, NAN, NAN, NAN, NAN};
  r.rms = 0.2;
  r.n_obs = 80;
  r.termination = "CONVERGENCE";
  r.converged = true;
  const FitRecord record =
      tridem::app::make_fit_record(problem, fit::FitOptions{}, r, "traces.csv", {});
  REQUIRE(record.param[fit::kSlip].free);
  CHECK(std::isnan(record.param[fit::kSlip].sigma));  // free, sigma unavailable: null in JSON
  check_forms_agree(record, "made");
}

TEST_CASE("docs/fit.md lists every field of the fit record", "[apps][fit][record][docs]") {
  std::ifstream in(fs::path(TRIDEM_SOURCE_DIR) / "docs/fit.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), {});
  REQUIRE_FALSE(doc.empty());
  tridem::app::fit_schema::for_each_fit_field([&](const auto& f) {
    const std::string key = f.key.path('.');
    INFO(key);
    CHECK(doc.find("| `" + key + "` |") != std::string::npos);
  });
}
