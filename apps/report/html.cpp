#include "report/html.hpp"

#include <algorithm>
#include <cstdint>
#include <sstream>

namespace tridem::app::report {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

bool is_row(const std::string& line) {
  return trim(line).rfind('|', 0) == 0;
}

// "| a | b \| c |" -> {"a", "b | c"}.
std::vector<std::string> cells(const std::string& line) {
  std::string t = trim(line);
  if (t.rfind('|', 0) == 0) t.erase(0, 1);
  if (!t.empty() && t.back() == '|' && (t.size() < 2 || t[t.size() - 2] != '\\')) t.pop_back();
  std::vector<std::string> out;
  std::string cell;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] == '\\' && k + 1 < t.size() && t[k + 1] == '|') {
      cell += '|';
      ++k;
    } else if (t[k] == '|') {
      out.push_back(trim(cell));
      cell.clear();
    } else {
      cell += t[k];
    }
  }
  out.push_back(trim(cell));
  return out;
}

bool is_separator(const std::string& line) {
  if (!is_row(line)) return false;
  for (const std::string& c : cells(line)) {
    if (c.empty()) return false;
    for (char ch : c)
      if (ch != '-' && ch != ':') return false;
  }
  return true;
}

}  // namespace

std::string inline_html(const std::string& text) {
  std::string out;
  bool bold = false, code = false;
  for (std::size_t k = 0; k < text.size(); ++k) {
    if (!code && text.compare(k, 2, "**") == 0) {
      out += bold ? "</strong>" : "<strong>";
      bold = !bold;
      ++k;
    } else if (text[k] == '`') {
      out += code ? "</code>" : "<code>";
      code = !code;
    } else {
      out += escape(std::string(1, text[k]));
    }
  }
  if (code) out += "</code>";
  if (bold) out += "</strong>";
  return out;
}

std::string escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

bool parse_pipe_table(const std::vector<std::string>& lines, std::size_t& at, PipeTable& table) {
  if (at + 1 >= lines.size() || !is_row(lines[at]) || !is_separator(lines[at + 1])) return false;
  table.header = cells(lines[at]);
  table.rows.clear();
  std::size_t k = at + 2;
  for (; k < lines.size() && is_row(lines[k]); ++k) {
    std::vector<std::string> row = cells(lines[k]);
    if (row.size() < table.header.size()) row.resize(table.header.size());
    table.rows.push_back(std::move(row));
  }
  at = k;
  return true;
}

std::string table_html(const PipeTable& table) {
  std::ostringstream h;
  h << "<div class=\"table\"><table>\n<thead><tr>";
  for (const std::string& c : table.header) h << "<th>" << inline_html(c) << "</th>";
  h << "</tr></thead>\n<tbody>\n";
  for (const auto& row : table.rows) {
    h << "<tr>";
    for (const std::string& c : row) {
      const bool verdict = c == "agrees" || c == "differs" || c == "n/a";
      h << (verdict ? "<td class=\"" + std::string(c == "n/a" ? "na" : c) + "\">"
                    : std::string("<td>"))
        << inline_html(c) << "</td>";
    }
    h << "</tr>\n";
  }
  h << "</tbody></table></div>\n";
  return h.str();
}

std::string markdown_html(const std::string& markdown, int heading_shift) {
  const std::vector<std::string> lines = split_lines(markdown);
  std::ostringstream h;
  std::string paragraph;           // text lines joined
  std::vector<std::string> items;  // "- " items; continuation lines join the last one
  auto flush = [&] {
    if (!paragraph.empty()) h << "<p>" << inline_html(paragraph) << "</p>\n";
    paragraph.clear();
    if (!items.empty()) {
      h << "<ul>\n";
      for (const std::string& item : items) h << "<li>" << inline_html(item) << "</li>\n";
      h << "</ul>\n";
    }
    items.clear();
  };
  for (std::size_t k = 0; k < lines.size();) {
    PipeTable table;
    if (parse_pipe_table(lines, k, table)) {
      flush();
      h << table_html(table);
      continue;
    }
    const std::string line = trim(lines[k++]);
    if (line.empty()) {
      flush();
    } else if (line[0] == '#') {
      flush();
      const std::size_t hashes = std::min(line.find_first_not_of('#'), line.size());
      const int level = std::min(6, static_cast<int>(hashes) + heading_shift);
      h << "<h" << level << ">" << inline_html(trim(line.substr(hashes))) << "</h" << level
        << ">\n";
    } else if (line.rfind("- ", 0) == 0) {
      if (!paragraph.empty()) h << "<p>" << inline_html(paragraph) << "</p>\n";
      paragraph.clear();
      items.push_back(line.substr(2));
    } else if (!items.empty()) {
      items.back() += " " + line;
    } else {
      paragraph += (paragraph.empty() ? "" : " ") + line;
    }
  }
  flush();
  return h.str();
}

PipeTable parse_csv(const std::string& text) {
  PipeTable table;
  bool first = true;
  for (const std::string& raw : split_lines(text)) {
    if (trim(raw).empty()) continue;
    std::vector<std::string> fields;
    std::string field;
    bool quoted = false;
    for (std::size_t k = 0; k < raw.size(); ++k) {
      const char c = raw[k];
      if (quoted) {
        if (c == '"' && k + 1 < raw.size() && raw[k + 1] == '"') {
          field += '"';
          ++k;
        } else if (c == '"') {
          quoted = false;
        } else {
          field += c;
        }
      } else if (c == '"') {
        quoted = true;
      } else if (c == ',') {
        fields.push_back(field);
        field.clear();
      } else if (c != '\r') {
        field += c;
      }
    }
    fields.push_back(field);
    if (first) {
      table.header = fields;
      first = false;
    } else {
      if (fields.size() < table.header.size()) fields.resize(table.header.size());
      table.rows.push_back(std::move(fields));
    }
  }
  return table;
}

std::string inline_svg(const std::string& svg, const std::string& prefix) {
  std::string body = svg.substr(std::min(svg.size(), svg.find("<svg")));
  std::string out;
  out.reserve(body.size() + body.size() / 20);
  for (std::size_t k = 0; k < body.size(); ++k) {
    out += body[k];
    for (const char* key : {" id=\"", "href=\"#", "url(#"}) {
      const std::string tag = key;
      // `tag` ends at k: insert the prefix after it.
      if (out.size() >= tag.size() && out.compare(out.size() - tag.size(), tag.size(), tag) == 0) {
        out += prefix;
        break;
      }
    }
  }
  return out;
}

std::string base64(const std::string& bytes) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t k = 0; k < bytes.size(); k += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - k);
    std::uint32_t v = 0;
    for (std::size_t j = 0; j < 3; ++j)
      v = (v << 8) | (j < n ? static_cast<unsigned char>(bytes[k + j]) : 0u);
    for (std::size_t j = 0; j < 4; ++j) out += j <= n ? kDigits[(v >> (18 - 6 * j)) & 63] : '=';
  }
  return out;
}

}  // namespace tridem::app::report
