#pragma once
// TOML documents (config files, study files, a sweep case's settings) read with toml++. Every
// error names the place: "<file>:<line>:<column>: <field> = <value>: <rule>" (InputError, exit
// status 2).
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "common/errors.hpp"

namespace tridem::app {

// The parsed document; a syntax error, a duplicate key or table, or an unreadable file throws
// InputError "<source>:<line>:<column>: not valid TOML: <what>".
toml::table read_toml_file(const std::filesystem::path& path);
toml::table parse_toml_text(std::string_view text, const std::string& source);

// A table's entries in the order they appear in the document (toml++ keeps keys sorted).
std::vector<std::pair<const toml::key*, const toml::node*>> entries_in_file_order(
    const toml::table& table);

// "<source>:<line>:<column>" of a key or node.
std::string where(const toml::source_region& region);

// InputError "<where>: <field> = <value>: <rule>".
[[nodiscard]] InputError toml_error(const toml::source_region& region, const std::string& field,
                                    const std::string& value, const std::string& rule);

// A value as TOML writes it: integers, shortest round-trip floats, true/false, "quoted strings",
// [arrays]; a table as {...}.
std::string toml_text(const toml::node& node);

}  // namespace tridem::app
