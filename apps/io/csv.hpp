#pragma once
// Reading numeric CSV tables with a header line. Fields are separated by commas, surrounding
// blanks are ignored, blank lines and lines starting with '#' are skipped, and every value must
// be a finite number. Errors are InputError "<field> = <file>: line L, column C: <rule>".
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace tridem::app {

struct CsvTable {
  std::vector<std::string> header;           // column names, in file order
  std::vector<std::vector<double>> columns;  // columns[j][row]
  std::vector<std::size_t> line_of_row;      // 1-based file line of each data row

  [[nodiscard]] std::size_t rows() const { return line_of_row.size(); }
  [[nodiscard]] bool has(const std::string& name) const;
  // Throws std::out_of_range if absent (callers check `required` at read time).
  [[nodiscard]] const std::vector<double>& column(const std::string& name) const;
};

// Reads `file`; `field` names the flag or key that gave the path (used in every message).
// Every name in `required` must be a header column. Cells of the columns in `may_be_empty` may
// also be empty, read as NaN (e.g. deposition_slip: empty for a pre-growth bed).
CsvTable read_csv(const std::filesystem::path& file, const std::vector<std::string>& required,
                  const std::string& field, const std::vector<std::string>& may_be_empty = {});

// Every value of `columns` (coordinates, elevations) lies within +-kMaxCoordinate length units
// (common/limits.hpp); InputError "<field> = <file>: line L, column C: <value> ..." otherwise.
void check_coordinates(const CsvTable& table, const std::vector<std::string>& columns,
                       const std::filesystem::path& file, const std::string& field);

}  // namespace tridem::app
