#include "study/cases.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "common/errors.hpp"
#include "common/format.hpp"
#include "config/simulate_config.hpp"
#include "config/toml_file.hpp"

namespace tridem::app::study {

namespace {

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

// The value as it appears in a directory name: strings unquoted, anything outside a portable
// file-name alphabet replaced by '_'.
std::string unquoted(const std::string& value);

std::string name_text(const std::string& value) {
  std::string v = unquoted(value);
  for (char& c : v) {
    const bool ok =
        std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+' || c == '_';
    if (!ok) c = '_';
  }
  return v;
}

// The text between the quotes of a TOML string value.
std::string unquoted(const std::string& value) {
  return value.size() >= 2 && value.front() == '"' && value.back() == '"'
             ? value.substr(1, value.size() - 2)
             : value;
}

// A base config (`config = "<file>"`, simulate_config.hpp) is named by its file's stem.
std::string case_name(const std::map<std::string, std::string>& axes) {
  std::string name;
  for (const auto& [key, value] : axes) {
    std::string k = key;
    std::replace(k.begin(), k.end(), '-', '_');
    const std::string shown =
        key == "config" ? std::filesystem::path(unquoted(value)).stem().string() : value;
    name += (name.empty() ? "" : ",") + k + "=" + name_text(shown);
  }
  return name.empty() ? "default" : name;
}

void check_key(const std::string& key, const std::string& field) {
  if (key.empty())
    throw input_error(field, "\"\"", "a config key is required (e.g. breaking-strain)");
  for (char c : key) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_'))
      throw input_error(
          field, key,
          "config keys are letters, digits, '-' and '_' (the simulate flag without --)");
  }
}

}  // namespace

std::string canonical_value(const std::string& raw, const std::string& field) {
  const std::string text = trim(raw);
  if (text.empty()) throw input_error(field, "\"\"", "a value is required");
  if (text == "true" || text == "false") return text;
  if (text.front() == '[' || (text.size() >= 2 && text.front() == '"' && text.back() == '"'))
    return text;
  double v = 0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (*first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec == std::errc{} && ptr == last && std::isfinite(v)) {
    if (v == std::floor(v) && std::fabs(v) < 1e15) return fmt::integer(v);
    return fmt::shortest(v);
  }
  return toml_quoted(text);
}

std::pair<std::string, std::string> parse_assignment(const std::string& text,
                                                     const std::string& field) {
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw input_error(field, text, "expected key=value (a simulate config key)");
  const std::string key = trim(text.substr(0, eq));
  check_key(key, field);
  return {key, canonical_value(text.substr(eq + 1), field + " " + key)};
}

std::vector<std::string> split_values(const std::string& text) {
  std::vector<std::string> out;
  std::string current;
  int depth = 0;
  bool in_string = false;
  for (char c : text) {
    if (c == '"') in_string = !in_string;
    if (!in_string) {
      if (c == '[') ++depth;
      if (c == ']') --depth;
      if (c == ',' && depth == 0) {
        out.push_back(trim(current));
        current.clear();
        continue;
      }
    }
    current += c;
  }
  out.push_back(trim(current));
  return out;
}

std::vector<Case> expand(const StudySpec& spec) {
  if (spec.products.empty())
    throw input_error("sweep", "no swept key",
                      "give at least one list (e.g. --dip 30,45) or a study file");
  std::vector<Case> cases;
  std::set<std::map<std::string, std::string>> seen;
  std::map<std::string, std::map<std::string, std::string>> by_name;
  std::size_t expanded = 0;  // cases of the products so far, duplicates included
  for (const Product& product : spec.products) {
    const std::string where =
        product.name.empty() ? std::string("sweep") : "[" + product.name + "]";
    std::set<std::string> keys;
    for (const Axis& axis : product.axes) {
      if (axis.values.empty())
        throw input_error(where + " " + axis.key, "[]", "an axis needs at least one value");
      if (!keys.insert(axis.key).second)
        throw input_error(where + " " + axis.key, "twice", "a key may be swept once per product");
      if (spec.fixed.count(axis.key) != 0)
        throw input_error(where + " " + axis.key, "swept and fixed",
                          "a key is either swept or set (--set), not both");
    }
    // The product's size before the odometer runs: a study of millions of cases would spend
    // minutes and gigabytes listing them (found by the fuzzer, docs/fuzzing.md).
    std::size_t size = 1;
    bool overflow = false;
    for (const Axis& axis : product.axes)
      overflow = overflow || __builtin_mul_overflow(size, axis.values.size(), &size);
    overflow = overflow || __builtin_add_overflow(expanded, size, &expanded);
    if (overflow || expanded > kMaxStudyCases)
      throw input_error(
          where, overflow ? std::string("more than 2^64 cases") : std::to_string(size) + " cases",
          "a study expands to at most " + std::to_string(kMaxStudyCases) +
              " cases (duplicates included); split it");
    // Odometer over the axes: the last axis varies fastest.
    std::vector<std::size_t> index(product.axes.size(), 0);
    while (true) {
      Case c;
      for (std::size_t a = 0; a < product.axes.size(); ++a)
        c.axes[product.axes[a].key] = product.axes[a].values[index[a]];
      c.settings = spec.fixed;
      for (const auto& [k, v] : c.axes) c.settings[k] = v;
      c.name = case_name(c.axes);
      c.packings = product.packings;
      if (seen.insert(c.settings).second) {
        const auto [it, fresh] = by_name.emplace(c.name, c.settings);
        if (!fresh && it->second != c.settings)
          throw input_error("case", c.name, "two different cases would share this directory name");
        cases.push_back(std::move(c));
      }
      // Advance the odometer; done when the first axis wraps (or there is no axis).
      std::size_t a = product.axes.size();
      bool wrapped = true;
      while (a > 0) {
        --a;
        if (++index[a] < product.axes[a].values.size()) {
          wrapped = false;
          break;
        }
        index[a] = 0;
      }
      if (wrapped) break;
    }
  }
  return cases;
}

std::string case_config_toml(const Case& c) {
  std::ostringstream out;
  out << "# tridem sweep case " << c.name << "\n";
  for (const auto& [key, value] : c.settings) out << key << " = " << value << "\n";
  return out.str();
}

namespace {

// The canonical value text of a study-file value (numbers as canonical_value writes them).
std::string study_value(const toml::node& value, const std::string& field) {
  if (value.is_integer() || value.is_floating_point())
    return canonical_value(toml_text(value), field);
  if (const toml::array* list = value.as_array()) {
    std::string text = "[";
    for (const toml::node& element : *list)
      text += (text.size() > 1 ? ", " : "") + study_value(element, field);
    return text + "]";
  }
  return toml_text(value);
}

// A `config` value (a base config file) as an absolute path, relative ones taken from `dir`: a
// case's case.toml lives in the sweep folder, elsewhere.
std::string absolute_config(const std::string& value, const std::filesystem::path& dir) {
  const std::filesystem::path path(unquoted(value));
  return path.is_absolute()
             ? value
             : toml_quoted(std::filesystem::absolute(dir / path).lexically_normal().string());
}

void check_study_key(const toml::key& key, const std::string& field) {
  try {
    check_key(std::string(key.str()), field);
  } catch (const std::invalid_argument& e) {
    throw InputError(where(key.source()) + ": " + e.what());
  }
}

}  // namespace

StudySpec read_study_file(const std::filesystem::path& path) {
  if (!std::ifstream(path))
    throw input_error("--study", path.string(), "cannot read the study file");
  const toml::table document = read_toml_file(path);
  const std::filesystem::path dir = path.parent_path();
  const auto value_of = [&dir](const toml::key& key, const toml::node& value,
                               const std::string& field) {
    check_simulate_setting(key, value, dir);
    const std::string text = study_value(value, field);
    return key.str() == "config" ? absolute_config(text, dir) : text;
  };
  StudySpec spec;
  for (const auto& [key, value] : entries_in_file_order(document)) {
    const std::string name(key->str());
    check_study_key(*key, "study key");
    if (value->is_array_of_tables())
      throw toml_error(key->source(), "[[" + name + "]]", "array of tables",
                       "a product is one [section]");
    const toml::table* section = value->as_table();
    if (name == "packings") {
      const auto n = value->value<std::int64_t>();
      if (!value->is_integer() || !n || *n < 1 || *n > kMaxPackings)
        throw toml_error(value->source(), "packings", toml_text(*value),
                         "must be an integer in [1, " + std::to_string(kMaxPackings) + "]");
      spec.packings = static_cast<int>(*n);
      continue;
    }
    if (section == nullptr) {
      // Top-level keys are fixed settings; an array is one array value (e.g. frames = [...]).
      spec.fixed[name] = value_of(*key, *value, name);
      continue;
    }
    Product product{name, {}};
    for (const auto& [axis_key, axis_value] : entries_in_file_order(*section)) {
      const std::string field = "[" + name + "] " + std::string(axis_key->str());
      if (axis_key->str() == "packings") {
        const auto n = axis_value->value<std::int64_t>();
        if (!axis_value->is_integer() || !n || *n < 1 || *n > kMaxPackings)
          throw toml_error(axis_value->source(), field, toml_text(*axis_value),
                           "must be an integer in [1, " + std::to_string(kMaxPackings) + "]");
        product.packings = static_cast<int>(*n);
        continue;
      }
      check_study_key(*axis_key, "[" + name + "] key");
      if (axis_value->is_table() || axis_value->is_array_of_tables())
        throw toml_error(axis_key->source(), field, "a table",
                         "a study file has one level of [sections]");
      Axis axis{std::string(axis_key->str()), {}};
      if (const toml::array* list = axis_value->as_array()) {
        if (list->empty())
          throw toml_error(axis_value->source(), field, "[]", "an axis needs at least one value");
        for (const toml::node& v : *list) axis.values.push_back(value_of(*axis_key, v, field));
      } else {
        axis.values.push_back(value_of(*axis_key, *axis_value, field));
      }
      product.axes.push_back(std::move(axis));
    }
    spec.products.push_back(std::move(product));
  }
  if (spec.products.empty())
    throw input_error("--study", path.string(),
                      "no [section] (product of swept keys) in the study file");
  return spec;
}

StudySpec build_study(const StudyRequest& request) {
  StudySpec spec;
  if (!request.study_file.empty()) spec = read_study_file(request.study_file);
  if (request.packings < 0 || request.packings > kMaxPackings)
    throw input_error("--packings", request.packings,
                      "must lie in [1, " + std::to_string(kMaxPackings) + "]");
  if (request.packings > 0) {  // the command line's count, for every section
    spec.packings = request.packings;
    for (Product& p : spec.products) p.packings = 0;
  }

  Product cli;
  auto add_axis = [&](const std::string& key, const std::string& list, const std::string& field) {
    if (list.empty()) return;
    Axis axis{key, {}};
    for (const std::string& v : split_values(list))
      axis.values.push_back(canonical_value(v, field));
    cli.axes.push_back(std::move(axis));
  };
  for (const auto& [key, list] : request.lists) add_axis(key, list, "--" + key);
  for (const std::string& v : request.vary) {
    const auto eq = v.find('=');
    if (eq == std::string::npos)
      throw input_error("--vary", v, "expected key=v1,v2,... (a simulate config key)");
    const auto [key, first] = parse_assignment(v.substr(0, eq) + "=x", "--vary");
    (void)first;
    add_axis(key, v.substr(eq + 1), "--vary " + key);
  }
  if (!cli.axes.empty()) {
    // A key swept on the command line replaces the same key in the study file's products.
    for (Product& p : spec.products)
      for (const Axis& a : cli.axes)
        std::erase_if(p.axes, [&](const Axis& b) { return b.key == a.key; });
    if (spec.products.empty())
      spec.products.push_back(std::move(cli));
    else
      for (Product& p : spec.products)
        p.axes.insert(p.axes.end(), cli.axes.begin(), cli.axes.end());
  }
  for (const Product& p : spec.products)
    for (const Axis& a : p.axes) spec.fixed.erase(a.key);  // a swept key is not also fixed
  // --set wins over a study file: over its top-level keys, and over a swept key (which becomes a
  // one-value axis, so the case names keep their shape).
  for (const std::string& s : request.set) {
    const auto [key, value] = parse_assignment(s, "--set");
    bool swept = false;
    for (Product& p : spec.products)
      for (Axis& a : p.axes)
        if (a.key == key) a.values = {value}, swept = true;
    if (!swept) spec.fixed[key] = value;
  }
  // base configs given on the command line: relative to the working folder
  const std::filesystem::path here = std::filesystem::current_path();
  for (Product& p : spec.products)
    for (Axis& a : p.axes)
      if (a.key == "config")
        for (std::string& v : a.values) v = absolute_config(v, here);
  if (const auto it = spec.fixed.find("config"); it != spec.fixed.end())
    it->second = absolute_config(it->second, here);
  return spec;
}

namespace {

// `tridem simulate`'s own resolution of the case's settings (defaults, validation).
SimulateOptions resolve_case(const Case& c) {
  try {
    return resolve_simulate_config(case_config_toml(c), c.name + "/case.toml");
  } catch (const std::invalid_argument& e) {
    throw InputError("case " + c.name + ": " + e.what());
  }
}

// A run of another length than simulate's default keeps the paper's schedule relative to it:
// unless set, the default frames and displacement windows are scaled by steps / default steps
// (rounded to whole steps), so a short test run has its frames and windows at the paper's
// fractions of the slip.
void scale_schedule(Case& c, const dem::Params& p) {
  const dem::Params d;
  if (p.steps == d.steps) return;
  const auto scaled = [&p](long step) { return paper_step(step, p.steps); };
  if (c.settings.count("windows") == 0) {
    std::string list;
    for (const auto& [a, b] : d.displacement_windows)
      if (scaled(b) > scaled(a))
        list += (list.empty() ? "\"" : ", \"") + std::to_string(scaled(a)) + "_" +
                std::to_string(scaled(b)) + "\"";
    if (!list.empty()) c.settings["windows"] = "[" + list + "]";
  }
  if (c.settings.count("frames") == 0) {
    std::set<long> frames;
    for (long f : d.frame_steps)
      if (scaled(f) > 0) frames.insert(scaled(f));
    std::string list;
    for (long f : frames) list += (list.empty() ? "" : ", ") + std::to_string(f);
    if (!list.empty()) c.settings["frames"] = "[" + list + "]";
  }
}

// Scales the schedule to the run's length (scale_schedule) and adds the window starts to the
// frames unless they are set; returns the physics-only resolved config (the case's identity).
std::string complete_case(Case& c) {
  SimulateOptions o = resolve_case(c);
  const bool frames_set = c.settings.count("frames") != 0;
  // The case's keys are the model as given (a refined case's schedule is scaled when it runs).
  scale_schedule(c, given_params(o.input));
  o = resolve_case(c);
  if (!frames_set) {
    const dem::Params& p = given_params(o.input);
    std::set<long> frames(p.frame_steps.begin(), p.frame_steps.end());
    const std::size_t before = frames.size();
    for (const auto& [a, b] : p.displacement_windows)
      if (a > 0) frames.insert(a);
    if (frames.size() != before) {
      std::string list = "[";
      for (long f : frames) list += (list.size() > 1 ? ", " : "") + std::to_string(f);
      c.settings["frames"] = list + "]";
      o = resolve_case(c);
    }
  }
  return resolved_config_toml(o, true);
}

}  // namespace

std::vector<Case> distinct_cases(std::vector<Case> expanded) {
  std::vector<Case> cases;
  std::set<std::string> resolved;
  for (Case& c : expanded)
    if (resolved.insert(complete_case(c)).second) cases.push_back(std::move(c));
  return cases;
}

long paper_step(long step, long steps) {
  return std::lround(static_cast<double>(step) * static_cast<double>(steps) /
                     static_cast<double>(dem::Params{}.steps));
}

std::vector<long> paper_frame_steps(long steps) {
  std::vector<long> out;
  for (long f : dem::Params{}.frame_steps) out.push_back(paper_step(f, steps));
  return out;
}

std::string packing_run_name(const std::string& case_name, int packing) {
  return packing <= 1 ? case_name : case_name + "/packing-" + std::to_string(packing);
}

std::vector<Case> packing_runs(const std::vector<Case>& cases, int packings) {
  if (packings < 1) throw input_error("--packings", packings, "must be >= 1");
  std::vector<Case> runs;
  for (const Case& c : cases) {
    const std::uint64_t seed = resolve_case(c).input.params.seed;
    for (int k = 1; k <= (c.packings > 0 ? c.packings : packings); ++k) {
      Case run = c;
      run.name = packing_run_name(c.name, k);
      if (k > 1) run.settings["seed"] = std::to_string(seed + static_cast<std::uint64_t>(k - 1));
      runs.push_back(std::move(run));
    }
  }
  return runs;
}

}  // namespace tridem::app::study
