#include "config/toml_file.hpp"

#include <algorithm>
#include <tuple>

#include "common/format.hpp"
#include "config/dem_params.hpp"

namespace tridem::app {

namespace {

InputError syntax_error(const toml::parse_error& e) {
  return InputError(where(e.source()) + ": not valid TOML: " + std::string(e.description()));
}

}  // namespace

toml::table read_toml_file(const std::filesystem::path& path) {
  try {
    return toml::parse_file(path.string());
  } catch (const toml::parse_error& e) {
    throw syntax_error(e);
  }
}

toml::table parse_toml_text(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, std::string_view(source));
  } catch (const toml::parse_error& e) {
    throw syntax_error(e);
  }
}

std::vector<std::pair<const toml::key*, const toml::node*>> entries_in_file_order(
    const toml::table& table) {
  std::vector<std::pair<const toml::key*, const toml::node*>> entries;
  for (const auto& [key, node] : table) entries.emplace_back(&key, &node);
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    const toml::source_position &pa = a.first->source().begin, &pb = b.first->source().begin;
    return std::tie(pa.line, pa.column) < std::tie(pb.line, pb.column);
  });
  return entries;
}

std::string where(const toml::source_region& region) {
  const std::string path = region.path ? *region.path : std::string("<config>");
  return path + ":" + std::to_string(region.begin.line) + ":" + std::to_string(region.begin.column);
}

InputError toml_error(const toml::source_region& region, const std::string& field,
                      const std::string& value, const std::string& rule) {
  return InputError(where(region) + ": " + field + " = " + value + ": " + rule);
}

std::string toml_text(const toml::node& node) {
  if (const auto* v = node.as_integer()) return std::to_string(v->get());
  if (const auto* v = node.as_floating_point()) return fmt::shortest(v->get());
  if (const auto* v = node.as_boolean()) return v->get() ? "true" : "false";
  if (const auto* v = node.as_string()) return toml_quoted(v->get());
  if (const auto* a = node.as_array()) {
    std::string text = "[";
    for (const toml::node& element : *a) text += (text.size() > 1 ? ", " : "") + toml_text(element);
    return text + "]";
  }
  return "{...}";
}

}  // namespace tridem::app
