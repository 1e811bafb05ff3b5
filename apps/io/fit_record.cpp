#include "io/fit_record.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "common/errors.hpp"
#include "io/fit_group.hpp"
#include "io/hdf5.hpp"
#include "version.hpp"

namespace tridem::app {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// Key of a parameter in the files: the CLI name, with the unit for the angles.
std::string reported_name(fit::Param p) {
  if (p == fit::kApex) return "apex_deg";
  if (p == fit::kFaultAngle) return "fault_deg";
  return std::string(fit::param_name(p));
}

// Physical value as reported at this interface (degrees for angles).
double shown(fit::Param p, double v) {
  return fit::is_angle(p) ? v / kRadPerDeg : v;
}

std::optional<fit::Param> param_named(const std::string& name) {
  for (int i = 0; i < fit::kParamCount; ++i)
    if (fit::param_name(static_cast<fit::Param>(i)) == name) return static_cast<fit::Param>(i);
  return std::nullopt;
}

// Free parameters whose best-fit value sits on a bound (within 1e-6 of the range): their sigma
// is not a confidence interval and the fit is not determined by the data inside the box.
std::vector<std::string> at_bound(const fit::ParameterSet& set, const fit::Vector& values) {
  std::vector<std::string> names;
  for (int i = 0; i < fit::kParamCount; ++i) {
    const auto p = static_cast<fit::Param>(i);
    const auto& spec = set.spec[p];
    const double tol = 1e-6 * (spec.upper - spec.lower);
    if (spec.free && (values[p] <= spec.lower + tol || values[p] >= spec.upper - tol))
      names.emplace_back(fit::param_name(p));
  }
  return names;
}

std::string comma_list(const std::vector<std::string>& items) {
  std::string s;
  for (const std::string& item : items) s += (s.empty() ? "" : ",") + item;
  return s;
}

std::vector<std::string> split_commas(const std::string& list) {
  std::vector<std::string> out;
  for (std::size_t at = 0; at < list.size();) {
    const std::size_t end = std::min(list.find(',', at), list.size());
    out.push_back(list.substr(at, end - at));
    at = end + 1;
  }
  return out;
}

std::vector<std::string> free_names(const FitRecord& r) {
  std::vector<std::string> names;
  for (int i = 0; i < fit::kParamCount; ++i)
    if (r.param[i].free) names.emplace_back(fit::param_name(static_cast<fit::Param>(i)));
  return names;
}

// ---- JSON ------------------------------------------------------------------------------------

json to_json(const FitRecord& r) {
  json j;
  for (int i = 0; i < fit::kParamCount; ++i)
    j[reported_name(static_cast<fit::Param>(i))] = r.param[i].value;
  json sigma = json::object();
  json bounds = json::object();
  for (int i = 0; i < fit::kParamCount; ++i) {
    const FitParameter& q = r.param[i];
    if (!q.free) continue;
    const std::string name = reported_name(static_cast<fit::Param>(i));
    bounds[name] = {q.lower, q.upper};
    sigma[name] = std::isfinite(q.sigma) ? json(q.sigma) : json(nullptr);
  }
  j["sigma"] = sigma;
  j["at_bound"] = r.at_bound;
  j["rms"] = r.rms;
  j["rms_plain"] = r.rms_plain;
  j["n_obs"] = r.n_obs;
  j["evaluations"] = r.evaluations;
  j["seconds"] = r.seconds;
  j["mode"] = r.mode;
  j["input"] = r.input;
  j["free"] = free_names(r);
  j["bounds"] = bounds;
  j["robust"] = r.robust;
  j["robust_cost"] = r.robust_cost;
  j["covariance_ok"] = r.covariance_ok;
  j["global_seconds"] = r.global_seconds;
  j["polish_seconds"] = r.polish_seconds;
  j["map_seconds"] = r.map_seconds;
  j["starts_polished"] = r.starts_polished;
  j["converged"] = r.converged;
  j["termination"] = r.termination;
  j["iterations"] = r.iterations;
  j["version"] = r.version;
  if (!r.map.ps.empty()) {
    json rows = json::array();
    for (Eigen::Index i = 0; i < r.map.rms.rows(); ++i) {
      json row = json::array();
      for (Eigen::Index k = 0; k < r.map.rms.cols(); ++k) row.push_back(r.map.rms(i, k));
      rows.push_back(row);
    }
    j["misfit_map"] = {{"ps", r.map.ps},
                       {"apex_deg", r.map.apex_deg},
                       {"rms", rows},
                       {"points", r.map.points},
                       {"stride", r.map.stride},
                       {"minimum",
                        {{"ps", r.map.minimum_ps},
                         {"apex_deg", r.map.minimum_apex_deg},
                         {"rms", r.map.minimum_rms},
                         {"converged", r.map.minimum_converged}}},
                       {"best_fit_rms", r.map.best_fit_rms}};
  }
  if (r.frame) j["frame"] = *r.frame;
  if (!r.frames.empty()) j["frames"] = r.frames;
  if (!r.profile.ps.empty()) {
    json nodes = json::array();
    for (const fit::Vector& v : r.profile.refitted) {
      json node = json::object();
      for (int i = 0; i < fit::kParamCount; ++i)
        if (i != fit::kPs) node[reported_name(static_cast<fit::Param>(i))] = v[i];
      nodes.push_back(node);
    }
    const FitProfileRecord& p = r.profile;
    j["ps_profile"] = {{"ps", p.ps},
                       {"rms", p.rms},
                       {"cost", p.cost},
                       {"points", p.points},
                       {"stride", p.stride},
                       {"refitted", nodes},
                       {"converged", p.converged},
                       {"iterations", p.iterations}};
    j["profile_seconds"] = p.seconds;
    j["profile_restarted"] = p.restarted;
    j["profile_improved"] = p.improved;
  }
  return j;
}

double json_number(const json& j, const std::string& key, const fs::path& path,
                   const std::string& field, std::optional<double> fallback = std::nullopt) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) {
    if (fallback) return *fallback;
    throw input_error(field, path.string(), "fit JSON has no number \"" + key + "\"");
  }
  if (!it->is_number())
    throw input_error(field, path.string(), "fit JSON \"" + key + "\" is not a number");
  return it->get<double>();
}

// An optional entry: absent or of another type leaves `out` at its default (numbers: NaN).
template <class T>
void read_if(const json& j, const std::string& key, T& out) {
  const auto it = j.find(key);
  if (it == j.end()) return;
  if constexpr (std::is_same_v<T, bool>) {
    if (it->is_boolean()) out = it->get<bool>();
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (it->is_string()) out = it->get<std::string>();
  } else if constexpr (std::is_floating_point_v<T>) {
    if (it->is_number()) out = it->get<T>();
  } else {
    if (it->is_number_integer()) out = it->get<T>();
  }
}
std::vector<double> numbers_or_nan(const json& j, const std::string& key) {
  std::vector<double> out;
  const auto it = j.find(key);
  if (it != j.end() && it->is_array())
    for (const auto& v : *it) out.push_back(v.is_number() ? v.get<double>() : NAN);
  return out;
}

// The map from {ps, apex_deg, rms (rows = ps), points}; InputError on a ragged table.
FitMapRecord map_from_json(const json& m, const fs::path& path, const std::string& field) {
  FitMapRecord map;
  try {
    map.ps = m.at("ps").get<std::vector<double>>();
    map.apex_deg = m.at("apex_deg").get<std::vector<double>>();
    const auto rows = m.at("rms").get<std::vector<std::vector<double>>>();
    if (rows.size() != map.ps.size()) throw std::invalid_argument("rms rows");
    map.rms.resize(static_cast<Eigen::Index>(map.ps.size()),
                   static_cast<Eigen::Index>(map.apex_deg.size()));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (rows[i].size() != map.apex_deg.size()) throw std::invalid_argument("rms columns");
      for (std::size_t k = 0; k < rows[i].size(); ++k)
        map.rms(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = rows[i][k];
    }
    map.points = m.value("points", 0);
    map.stride = m.value("stride", 1);
    if (const auto low = m.find("minimum"); low != m.end() && low->is_object()) {
      read_if(*low, "ps", map.minimum_ps);
      read_if(*low, "apex_deg", map.minimum_apex_deg);
      read_if(*low, "rms", map.minimum_rms);
      read_if(*low, "converged", map.minimum_converged);
    }
    read_if(m, "best_fit_rms", map.best_fit_rms);
  } catch (const std::exception&) {
    throw input_error(
        field, path.string(),
        "fit JSON \"misfit_map\" must hold ps (P), apex_deg (A) and rms (P rows of A numbers)");
  }
  return map;
}

FitProfileRecord profile_from_json(const json& p) {
  FitProfileRecord profile;
  profile.ps = numbers_or_nan(p, "ps");
  profile.rms = numbers_or_nan(p, "rms");
  profile.cost = numbers_or_nan(p, "cost");
  read_if(p, "points", profile.points);
  read_if(p, "stride", profile.stride);
  if (const auto c = p.find("converged"); c != p.end() && c->is_array())
    for (const auto& v : *c) profile.converged.push_back(v.is_boolean() && v.get<bool>());
  if (const auto c = p.find("iterations"); c != p.end() && c->is_array())
    for (const auto& v : *c) profile.iterations.push_back(v.is_number_integer() ? v.get<int>() : 0);
  if (const auto nodes = p.find("refitted"); nodes != p.end() && nodes->is_array())
    for (const auto& node : *nodes) {
      fit::Vector v;
      v.fill(NAN);
      for (int i = 0; i < fit::kParamCount && node.is_object(); ++i)
        read_if(node, reported_name(static_cast<fit::Param>(i)), v[i]);
      profile.refitted.push_back(v);
    }
  return profile;
}

}  // namespace

// ---- HDF5 ------------------------------------------------------------------------------------
// The group's writer and reader, also used by io/fit_files.cpp (io/fit_group.hpp).
namespace fit_group {

void write_fit_group(h5::Group& g, const FitRecord& r) {
  for (int i = 0; i < fit::kParamCount; ++i) {
    const FitParameter& q = r.param[i];
    const std::string name = reported_name(static_cast<fit::Param>(i));
    g.set_attr(name, q.value);
    if (q.free) {
      g.set_attr("sigma_" + name, std::isfinite(q.sigma) ? q.sigma : std::nan(""));
      g.set_attr("lower_" + name, q.lower);
      g.set_attr("upper_" + name, q.upper);
    }
  }
  g.set_attr("free", comma_list(free_names(r)));
  g.set_attr("at_bound", comma_list(r.at_bound));
  g.set_attr("mode", r.mode);
  g.set_attr("input", r.input);
  g.set_attr("robust", r.robust);
  g.set_attr("rms", r.rms);
  g.set_attr("n_obs", static_cast<std::int64_t>(r.n_obs));
  g.set_attr("evaluations", static_cast<std::int64_t>(r.evaluations));
  g.set_attr("seconds", r.seconds);
  g.set_attr("covariance_ok", static_cast<std::int64_t>(r.covariance_ok ? 1 : 0));
  g.set_attr("rms_plain", r.rms_plain);
  g.set_attr("converged", static_cast<std::int64_t>(r.converged ? 1 : 0));
  g.set_attr("termination", r.termination);
  g.set_attr("iterations", static_cast<std::int64_t>(r.iterations));
  g.set_attr("version", r.version);
  if (r.frame) g.set_attr("frame", static_cast<std::int64_t>(*r.frame));
  if (!r.frames.empty()) {
    std::vector<std::string> steps;
    for (long f : r.frames) steps.push_back(std::to_string(f));
    g.set_attr("frames", comma_list(steps));
  }
  if (!r.profile.ps.empty()) {
    g.write("profile_ps", r.profile.ps);
    g.write("profile_rms", r.profile.rms);
    g.write("profile_cost", r.profile.cost);
    g.set_attr("profile_points", static_cast<std::int64_t>(r.profile.points));
    g.set_attr("profile_stride", static_cast<std::int64_t>(r.profile.stride));
    g.write("profile_converged",
            std::vector<std::int8_t>(r.profile.converged.begin(), r.profile.converged.end()));
    g.write("profile_iterations",
            std::vector<std::int32_t>(r.profile.iterations.begin(), r.profile.iterations.end()));
  }
  if (!r.map.ps.empty()) {
    g.write("misfit_ps", r.map.ps);
    g.write("misfit_apex_deg", r.map.apex_deg);
    g.write("misfit_rms", r.map.rms);
    g.set_attr("misfit_points", static_cast<std::int64_t>(r.map.points));
    g.set_attr("misfit_stride", static_cast<std::int64_t>(r.map.stride));
    g.set_attr("misfit_minimum_ps", r.map.minimum_ps);
    g.set_attr("misfit_minimum_apex_deg", r.map.minimum_apex_deg);
    g.set_attr("misfit_minimum_rms", r.map.minimum_rms);
    g.set_attr("misfit_minimum_converged",
               static_cast<std::int64_t>(r.map.minimum_converged ? 1 : 0));
    g.set_attr("misfit_best_fit_rms", r.map.best_fit_rms);
  }
}

FitRecord read_group(const h5::Group& g, const std::string& where, const std::string& field) {
  auto number = [&](const std::string& key, std::optional<double> fallback = std::nullopt) {
    if (!g.has_attr(key)) {
      if (fallback) return *fallback;
      throw input_error(field, where, "fit group has no attribute " + key);
    }
    return g.attr_double(key);
  };
  auto text = [&](const char* key, std::string& out) {
    if (g.has_attr(key)) out = g.attr_string(key);
  };
  FitRecord r;
  r.present = true;
  r.source = where;
  for (int i = 0; i < fit::kParamCount; ++i) {
    const auto p = static_cast<fit::Param>(i);
    const std::string name = reported_name(p);
    r.param[i].value = p == fit::kConcentration ? number(name, 1.0) : number(name);
    r.param[i].sigma = number("sigma_" + name, NAN);
    r.param[i].lower = number("lower_" + name, NAN);
    r.param[i].upper = number("upper_" + name, NAN);
  }
  r.rms = number("rms", NAN);
  r.rms_plain = number("rms_plain", NAN);
  text("mode", r.mode);
  text("termination", r.termination);
  text("input", r.input);
  text("robust", r.robust);
  text("version", r.version);
  if (g.has_attr("free"))
    for (const std::string& name : split_commas(g.attr_string("free")))
      if (const auto p = param_named(name)) r.param[*p].free = true;
  if (g.has_attr("at_bound")) r.at_bound = split_commas(g.attr_string("at_bound"));
  if (g.has_attr("n_obs")) r.n_obs = static_cast<int>(g.attr_int64("n_obs"));
  if (g.has_attr("evaluations")) r.evaluations = static_cast<long>(g.attr_int64("evaluations"));
  r.seconds = number("seconds", NAN);
  if (g.has_attr("covariance_ok")) r.covariance_ok = g.attr_int64("covariance_ok") == 1;
  if (g.has_attr("converged")) r.converged = g.attr_int64("converged") == 1;
  if (g.has_attr("iterations")) r.iterations = static_cast<int>(g.attr_int64("iterations"));
  if (g.has_attr("frame")) r.frame = static_cast<long>(g.attr_int64("frame"));
  if (g.has_attr("frames")) {  // comma list of steps
    const std::string list = g.attr_string("frames");
    for (const std::string& step : split_commas(list)) {
      try {
        r.frames.push_back(std::stol(step));
      } catch (const std::exception&) {
        throw input_error(field, where,
                          "attribute frames must be a comma list of steps, got " + list);
      }
    }
  }
  if (g.exists("profile_ps") && g.exists("profile_rms") && g.exists("profile_cost")) {
    r.profile.ps = g.read_doubles("profile_ps");
    r.profile.rms = g.read_doubles("profile_rms");
    r.profile.cost = g.read_doubles("profile_cost");
    if (g.has_attr("profile_points"))
      r.profile.points = static_cast<int>(g.attr_int64("profile_points"));
    if (g.has_attr("profile_stride"))
      r.profile.stride = static_cast<int>(g.attr_int64("profile_stride"));
    if (g.exists("profile_converged"))
      for (std::int8_t c : g.read_int8("profile_converged")) r.profile.converged.push_back(c == 1);
    if (g.exists("profile_iterations"))
      for (std::int32_t n : g.read_int32("profile_iterations")) r.profile.iterations.push_back(n);
  }
  if (g.exists("misfit_ps") && g.exists("misfit_apex_deg") && g.exists("misfit_rms")) {
    r.map.ps = g.read_doubles("misfit_ps");
    r.map.apex_deg = g.read_doubles("misfit_apex_deg");
    const std::string at = g.file_name() + ":" + g.path() + "/misfit_rms";
    const std::vector<std::size_t> shape = g.shape("misfit_rms");
    if (shape.size() != 2 || shape[0] != r.map.ps.size() || shape[1] != r.map.apex_deg.size())
      throw input_error(field, at,
                        "misfit_rms must be a " + std::to_string(r.map.ps.size()) + " x " +
                            std::to_string(r.map.apex_deg.size()) +
                            " dataset (misfit_ps x misfit_apex_deg)");
    try {
      r.map.rms = g.read_matrix("misfit_rms");
    } catch (const h5::Error&) {
      throw input_error(field, at, "cannot read the dataset");
    }
    if (g.has_attr("misfit_points")) r.map.points = static_cast<int>(g.attr_int64("misfit_points"));
    if (g.has_attr("misfit_stride")) r.map.stride = static_cast<int>(g.attr_int64("misfit_stride"));
    r.map.minimum_ps = number("misfit_minimum_ps", NAN);
    r.map.minimum_apex_deg = number("misfit_minimum_apex_deg", NAN);
    r.map.minimum_rms = number("misfit_minimum_rms", NAN);
    r.map.best_fit_rms = number("misfit_best_fit_rms", NAN);
    if (g.has_attr("misfit_minimum_converged"))
      r.map.minimum_converged = g.attr_int64("misfit_minimum_converged") == 1;
  }
  return r;
}

}  // namespace fit_group

FitRecord make_fit_record(const fit::FitProblem& problem, const fit::FitOptions& options,
                          const fit::FitResult& result, const std::string& input,
                          const std::vector<long>& frames) {
  const fit::ParameterSet& set = problem.parameters;
  FitRecord r;
  r.present = true;
  for (int i = 0; i < fit::kParamCount; ++i) {
    const auto p = static_cast<fit::Param>(i);
    FitParameter& q = r.param[i];
    q.value = shown(p, result.values[p]);
    q.free = set.spec[p].free;
    if (!q.free) continue;
    q.lower = shown(p, set.spec[p].lower);
    q.upper = shown(p, set.spec[p].upper);
    q.sigma = std::isfinite(result.sigma[p]) ? shown(p, result.sigma[p]) : NAN;
  }
  r.at_bound = at_bound(set, result.values);
  r.mode = std::string(fit::mode_name(problem.mode));
  r.input = input;
  r.robust = fit::to_string(options.loss);
  r.rms = result.rms;
  r.rms_plain = result.rms_plain;
  r.robust_cost = result.robust_cost;
  r.n_obs = result.n_obs;
  r.evaluations = result.evaluations;
  r.covariance_ok = result.covariance_ok;
  r.starts_polished = result.starts_polished;
  r.converged = result.converged;
  r.termination = result.termination;
  r.iterations = result.iterations;
  r.seconds = result.seconds;
  r.global_seconds = result.global_seconds;
  r.polish_seconds = result.polish_seconds;
  r.map_seconds = result.map_seconds;
  if (!frames.empty()) r.frame = frames.back();
  r.frames = frames;
  r.map.ps = result.map.ps;
  for (double a : result.map.apex) r.map.apex_deg.push_back(a / kRadPerDeg);
  r.map.rms = result.map.rms;
  r.map.points = result.map.points;
  r.map.stride = result.map.stride;
  if (!result.map.ps.empty()) {
    r.map.minimum_ps = result.map.minimum_ps;
    r.map.minimum_apex_deg = result.map.minimum_apex / kRadPerDeg;
    r.map.minimum_rms = result.map.minimum_rms;
    r.map.minimum_converged = result.map.minimum_converged;
    r.map.best_fit_rms = result.map.best_fit_rms;
  }
  r.profile.ps = result.profile.ps;
  r.profile.rms = result.profile.rms;
  r.profile.cost = result.profile.cost;
  r.profile.points = result.profile.points;
  r.profile.stride = result.profile.stride;
  r.profile.converged = result.profile.converged;
  r.profile.iterations = result.profile.iterations;
  for (const fit::Vector& v : result.profile.values) {
    fit::Vector node;
    for (int i = 0; i < fit::kParamCount; ++i) node[i] = shown(static_cast<fit::Param>(i), v[i]);
    r.profile.refitted.push_back(node);
  }
  r.profile.seconds = result.profile_seconds;
  r.profile.restarted = result.profile_restarted;
  r.profile.improved = result.profile_improved;
  r.version = kVersion;
  return r;
}

fit::Vector model_values(const FitRecord& record) {
  fit::Vector v;
  for (int i = 0; i < fit::kParamCount; ++i)
    v[i] = fit::is_angle(static_cast<fit::Param>(i)) ? record.param[i].value / kDegPerRad
                                                     : record.param[i].value;
  return v;
}

fit::MisfitMap model_map(const FitRecord& record) {
  fit::MisfitMap map;
  map.ps = record.map.ps;
  for (double a : record.map.apex_deg) map.apex.push_back(a / kDegPerRad);
  map.rms = record.map.rms;
  map.points = record.map.points;
  map.stride = record.map.stride;
  map.minimum_ps = record.map.minimum_ps;
  map.minimum_apex = record.map.minimum_apex_deg / kDegPerRad;
  map.minimum_rms = record.map.minimum_rms;
  map.minimum_converged = record.map.minimum_converged;
  map.best_fit_rms = record.map.best_fit_rms;
  return map;
}

std::string fit_json(const FitRecord& record) {
  return to_json(record).dump(2);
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
  FitRecord r;
  r.present = true;
  r.source = path.string();
  for (int i = 0; i < fit::kParamCount; ++i) {
    const auto p = static_cast<fit::Param>(i);
    const std::string name = reported_name(p);
    r.param[i].value = json_number(j, name, path, field,
                                   p == fit::kConcentration ? std::optional(1.0) : std::nullopt);
    if (const auto s = j.find("sigma"); s != j.end() && s->is_object())
      read_if(*s, name, r.param[i].sigma);
    if (const auto b = j.find("bounds"); b != j.end() && b->is_object()) {
      const std::vector<double> range = numbers_or_nan(*b, name);
      if (range.size() == 2) r.param[i].lower = range[0], r.param[i].upper = range[1];
    }
  }
  if (const auto f = j.find("free"); f != j.end() && f->is_array())
    for (const auto& name : *f)
      if (name.is_string())
        if (const auto p = param_named(name.get<std::string>())) r.param[*p].free = true;
  if (const auto b = j.find("at_bound"); b != j.end() && b->is_array())
    for (const auto& name : *b)
      if (name.is_string()) r.at_bound.push_back(name.get<std::string>());
  r.rms = json_number(j, "rms", path, field, NAN);
  read_if(j, "mode", r.mode);
  read_if(j, "input", r.input);
  read_if(j, "robust", r.robust);
  read_if(j, "robust_cost", r.robust_cost);
  read_if(j, "n_obs", r.n_obs);
  read_if(j, "evaluations", r.evaluations);
  read_if(j, "covariance_ok", r.covariance_ok);
  read_if(j, "starts_polished", r.starts_polished);
  read_if(j, "converged", r.converged);
  read_if(j, "termination", r.termination);
  read_if(j, "iterations", r.iterations);
  read_if(j, "rms_plain", r.rms_plain);
  read_if(j, "seconds", r.seconds);
  read_if(j, "global_seconds", r.global_seconds);
  read_if(j, "polish_seconds", r.polish_seconds);
  read_if(j, "map_seconds", r.map_seconds);
  read_if(j, "version", r.version);
  if (const auto f = j.find("frame"); f != j.end() && f->is_number_integer())
    r.frame = f->get<long>();
  if (const auto f = j.find("frames"); f != j.end() && f->is_array())
    for (const auto& s : *f)
      if (s.is_number_integer()) r.frames.push_back(s.get<long>());
  if (const auto m = j.find("misfit_map"); m != j.end() && m->is_object())
    r.map = map_from_json(*m, path, field);
  if (const auto p = j.find("ps_profile"); p != j.end() && p->is_object()) {
    r.profile = profile_from_json(*p);
    read_if(j, "profile_seconds", r.profile.seconds);
    read_if(j, "profile_restarted", r.profile.restarted);
    read_if(j, "profile_improved", r.profile.improved);
  }
  return r;
}

void print_fit_summary(std::ostream& out, const FitRecord& r) {
  out << "tridem fit: " << r.input << " (" << r.mode << " mode, " << r.n_obs << " observations)\n";
  char line[160];
  std::snprintf(line, sizeof line, "  %-10s %14s %12s  %s\n", "parameter", "value", "sigma",
                "status");
  out << line;
  for (int i = 0; i < fit::kParamCount; ++i) {
    const auto p = static_cast<fit::Param>(i);
    if (r.mode == "velocity" && p == fit::kPs) continue;
    const FitParameter& q = r.param[i];
    char sig[32] = "-";
    if (q.free && std::isfinite(q.sigma)) std::snprintf(sig, sizeof sig, "%.4g", q.sigma);
    std::string status = q.free ? "free" : "fixed";
    if (q.free) {
      char b[64];
      std::snprintf(b, sizeof b, " [%g, %g]", q.lower, q.upper);
      status += b;
    }
    std::snprintf(line, sizeof line, "  %-10s %14.6g %12s  %s\n", reported_name(p).c_str(), q.value,
                  sig, status.c_str());
    out << line;
  }
  std::snprintf(line, sizeof line,
                "  rms misfit %.4g (length units), %ld evaluations, %.2f s (global stage %.2f s)\n",
                r.rms, r.evaluations, r.seconds, r.global_seconds);
  out << line;
  if (r.converged)
    out << "  converged after " << r.iterations << " iterations: " << r.termination << '\n';
  else
    out << "  WARNING: not converged after " << r.iterations << " iterations (" << r.termination
        << "): not a minimum; no sigma, no p/s profile\n";
  if (r.converged && !r.covariance_ok)
    out << "  one-sigma unavailable (the Jacobian is rank-deficient at the best fit)\n";
  for (const std::string& name : r.at_bound)
    out << "  " << name << " sits on its bound: its sigma is not a confidence interval\n";
  if (r.frames.size() == 1 && r.param[fit::kPs].free &&
      (r.param[fit::kTipX].free || r.param[fit::kTipY].free))
    out << "  one frame: p/s trades against the initial tip along the fault; --frame all fits the "
           "whole history"
           " (docs/fit.md)\n";
  if (!r.profile.ps.empty()) {
    out << "  p/s profile (others re-fitted on " << r.profile.points << " observations): p/s -> rms"
        << " (* node not converged)\n   ";
    for (std::size_t k = 0; k < r.profile.ps.size(); ++k) {
      const bool unconverged = k < r.profile.converged.size() && !r.profile.converged[k];
      std::snprintf(line, sizeof line, " %.3g:%.4g%s", r.profile.ps[k], r.profile.rms[k],
                    unconverged ? "*" : "");
      out << line;
    }
    out << '\n';
    if (r.profile.improved)
      out << "  the profile found a lower misfit than the first best fit: the fit was restarted "
             "there\n";
  }
}

}  // namespace tridem::app
