#pragma once
// The pieces of `tridem report`'s page: HTML escaping, markdown as the study files write it
// (headings, paragraphs, bullet lists, pipe tables, **bold** and `code`), CSV tables, and cairo
// SVG figures embedded inline. Generic: nothing here knows a column of the study tables.
#include <string>
#include <vector>

namespace tridem::app::report {

// Text with &, <, >, " escaped.
std::string escape(const std::string& text);

// Text escaped, with **bold** and `code` spans as <strong> and <code> (the only markup of the
// study's prose and cells).
std::string inline_html(const std::string& text);

// A markdown pipe table: a header row, a separator row (|---|), body rows. Cells are trimmed,
// "\|" is a literal bar; rows shorter than the header are padded with empty cells.
struct PipeTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};
// The pipe table whose header is lines[at] (and separator lines[at + 1]), rows up to the first
// line that is not a table row; `at` is moved past it. Returns false (at unchanged) when
// lines[at] does not start a table.
bool parse_pipe_table(const std::vector<std::string>& lines, std::size_t& at, PipeTable& table);

// A table as HTML; a cell whose whole text is a verdict word (agrees, differs, n/a) gets the
// class of that word, so the page can colour it.
std::string table_html(const PipeTable& table);

// Markdown as the study files write it, to HTML; headings are shifted down by `heading_shift`
// levels (a file's "#" becomes <h3> with shift 2).
std::string markdown_html(const std::string& markdown, int heading_shift);

// A CSV file (header line, quoted fields may hold commas and "" for a quote) as a table.
PipeTable parse_csv(const std::string& text);

// cairo's SVG file as an inline <svg> element: the XML prolog dropped, every id and reference
// (id="x", href="#x", url(#x)) prefixed with `prefix` so that several figures on one page do not
// share glyph and clip ids.
std::string inline_svg(const std::string& svg_file_text, const std::string& prefix);

// Bytes as base64 (RFC 4648, with padding), for data: URLs.
std::string base64(const std::string& bytes);

}  // namespace tridem::app::report
