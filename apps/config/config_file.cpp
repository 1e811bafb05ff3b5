#include "config/config_file.hpp"

#include <string>
#include <vector>

#include "common/errors.hpp"
#include "config/toml_file.hpp"

namespace tridem::app {

namespace {

// What an option takes, from CLI11's type name: a flag, an integer, a number or text.
enum class Expect { flag, integer, number, text };

Expect expected(const CLI::Option& op) {
  if (op.get_expected_min() == 0) return Expect::flag;
  const std::string type = op.get_type_name();
  if (type.rfind("INT", 0) == 0 || type.rfind("UINT", 0) == 0) return Expect::integer;
  if (type.rfind("FLOAT", 0) == 0) return Expect::number;
  return Expect::text;
}

// The option's input text of one TOML value; InputError at the value if its type is wrong.
std::string input_text(const toml::node& value, const std::string& key, Expect expect) {
  switch (expect) {
    case Expect::flag:
      if (const auto* b = value.as_boolean()) return b->get() ? "true" : "false";
      throw toml_error(value.source(), key, toml_text(value), "must be true or false");
    case Expect::integer:
      if (const auto* i = value.as_integer()) return std::to_string(i->get());
      throw toml_error(value.source(), key, toml_text(value), "must be an integer");
    case Expect::number:
      if (value.is_integer() || value.is_floating_point()) return toml_text(value);
      throw toml_error(value.source(), key, toml_text(value), "must be a number");
    case Expect::text:
      if (const auto* s = value.as_string()) return s->get();
      throw toml_error(value.source(), key, toml_text(value), "must be a string");
  }
  return {};
}

}  // namespace

void apply_config(CLI::App& cmd, const toml::table& config) {
  for (const auto& [key, value] : entries_in_file_order(config))
    apply_config_entry(cmd, *key, *value);
}

void apply_config_entry(CLI::App& cmd, const toml::key& toml_key, const toml::node& value) {
  const std::string key(toml_key.str());
  if (value.is_table() || value.is_array_of_tables())
    throw toml_error(toml_key.source(), "config section", "[" + key + "]",
                     "sections are not used; put every key at top level");
  CLI::Option* op = cmd.get_option_no_throw("--" + key);
  if (op == nullptr && key.size() == 1) op = cmd.get_option_no_throw("-" + key);
  if (op == nullptr || !op->get_configurable())
    throw toml_error(
        toml_key.source(), "config key", key,
        "unknown key (keys are the long flag names without --, at top level; see --help)");
  const Expect expect = expected(*op);
  std::vector<std::string> inputs;
  if (const toml::array* list = value.as_array()) {
    if (op->get_items_expected_max() <= 1 || list->empty())
      throw toml_error(value.source(), key, toml_text(value),
                       "takes one value, or a non-empty array where a list is allowed");
    for (const toml::node& element : *list) inputs.push_back(input_text(element, key, expect));
  } else {
    inputs.push_back(input_text(value, key, expect));
  }
  if (op->count() > 0) return;  // the command line wins
  try {
    if (expect == Expect::flag)
      op->add_result(op->get_flag_value(key, inputs.front()));
    else
      op->add_result(inputs);
    op->run_callback();
  } catch (const CLI::ParseError& e) {  // a value the option refuses (not a choice, out of range)
    std::string rule = e.what();
    // Our validators say "<option>: value <value>: <rule>": key and value are quoted already.
    if (const auto at = rule.find(std::string(": ") + kValueTag); at != std::string::npos)
      if (const auto r = rule.find(": ", at + 2); r != std::string::npos) rule = rule.substr(r + 2);
    throw toml_error(value.source(), key, toml_text(value), rule);
  }
}

void apply_config_file(CLI::App& cmd, const std::filesystem::path& config_file) {
  if (!config_file.empty()) apply_config(cmd, read_toml_file(config_file));
}

}  // namespace tridem::app
