#include "io/csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "common/errors.hpp"
#include "common/limits.hpp"

namespace tridem::app {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    out.push_back(
        trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ",") + n;
  return s;
}

}  // namespace

bool CsvTable::has(const std::string& name) const {
  for (const auto& h : header)
    if (h == name) return true;
  return false;
}

const std::vector<double>& CsvTable::column(const std::string& name) const {
  for (std::size_t j = 0; j < header.size(); ++j)
    if (header[j] == name) return columns[j];
  throw std::out_of_range("CSV column '" + name + "' is absent");
}

CsvTable read_csv(const std::filesystem::path& file, const std::vector<std::string>& required,
                  const std::string& field, const std::vector<std::string>& may_be_empty) {
  const std::string where = file.string();
  if (std::filesystem::is_directory(file))
    throw input_error(field, where, "is a directory, not a CSV file");
  std::ifstream in(file);
  if (!in) throw input_error(field, where, "cannot be opened for reading");

  CsvTable table;
  std::string line;
  std::size_t line_no = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto fields = split(t);
    if (!have_header) {
      for (std::size_t j = 0; j < fields.size(); ++j) {
        if (fields[j].empty())
          throw input_error(field, where,
                            "line " + std::to_string(line_no) + ", column " +
                                std::to_string(j + 1) + ": empty column name in the header");
        for (std::size_t k = 0; k < j; ++k)
          if (fields[k] == fields[j])
            throw input_error(field, where,
                              "line " + std::to_string(line_no) + ": column '" + fields[j] +
                                  "' appears twice in the header");
      }
      table.header = fields;
      table.columns.assign(fields.size(), {});
      have_header = true;
      for (const auto& name : required)
        if (!table.has(name))
          throw input_error(field, where,
                            "line " + std::to_string(line_no) + ": missing column '" + name +
                                "' (header: " + join(fields) + "; required: " + join(required) +
                                ")");
      continue;
    }
    if (fields.size() != table.header.size())
      throw input_error(field, where,
                        "line " + std::to_string(line_no) + ": has " +
                            std::to_string(fields.size()) + " fields, the header has " +
                            std::to_string(table.header.size()));
    for (std::size_t j = 0; j < fields.size(); ++j) {
      const std::string& f = fields[j];
      if (f.empty() && std::find(may_be_empty.begin(), may_be_empty.end(), table.header[j]) !=
                           may_be_empty.end()) {
        table.columns[j].push_back(std::numeric_limits<double>::quiet_NaN());
        continue;
      }
      double v = 0;
      const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
      const std::string at =
          "line " + std::to_string(line_no) + ", column " + table.header[j] + ": ";
      if (f.empty() || ec != std::errc() || end != f.data() + f.size())
        throw input_error(field, where, at + "\"" + f + "\" is not a number");
      if (!std::isfinite(v))
        throw input_error(field, where, at + "\"" + f + "\" is not a finite number");
      table.columns[j].push_back(v);
    }
    table.line_of_row.push_back(line_no);
  }
  if (in.bad()) throw input_error(field, where, "read error");
  if (!have_header)
    throw input_error(
        field, where,
        "the file is empty (a header line naming the columns " + join(required) + " is required)");
  return table;
}

void check_coordinates(const CsvTable& table, const std::vector<std::string>& columns,
                       const std::filesystem::path& file, const std::string& field) {
  for (const std::string& name : columns) {
    const std::vector<double>& values = table.column(name);
    for (std::size_t row = 0; row < values.size(); ++row)
      if (!(std::abs(values[row]) <= kMaxCoordinate)) {
        std::ostringstream rule;
        rule << "line " << table.line_of_row[row] << ", column " << name << ": " << values[row]
             << " must lie within +-" << kMaxCoordinate << " length units";
        throw input_error(field, file.string(), rule.str());
      }
  }
}

}  // namespace tridem::app
