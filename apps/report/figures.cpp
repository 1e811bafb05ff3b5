#include "report/figures.hpp"

#include <unistd.h>

#include <stdexcept>

#include "common/format.hpp"
#include "report/html.hpp"
#include "study/folder.hpp"

namespace tridem::app::report {

namespace {

namespace fs = std::filesystem;

// A PNG's pixel size from its IHDR chunk (bytes 16-23, big-endian); 0 x 0 when it is not one.
std::pair<unsigned, unsigned> png_size(const std::string& png) {
  if (png.size() < 24 || png.compare(1, 3, "PNG") != 0) return {0, 0};
  auto word = [&](std::size_t at) {
    unsigned v = 0;
    for (std::size_t k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(png[at + k]);
    return v;
  };
  return {word(16), word(20)};
}

}  // namespace

ReportFigures::ReportFigures()
    : scratch_(fs::temp_directory_path() / ("tridem-report-" + std::to_string(::getpid()))) {
  fs::remove_all(scratch_);
  fs::create_directories(scratch_);
}

ReportFigures::~ReportFigures() {
  std::error_code ignored;
  fs::remove_all(scratch_, ignored);
}

std::string ReportFigures::draw(Kind kind, const std::string& caption, const Drawer& drawer) {
  const std::string stem = "figure-" + std::to_string(++count_);
  std::string body;
  try {
    std::string svg;
    if (kind == Kind::vector) {
      const fs::path file = scratch_ / (stem + ".svg");
      drawer(file, kReportDpi);
      svg = study::read_text_file(file);
    }
    if (kind == Kind::vector && svg.size() <= kMaxInlineSvgBytes) {
      body = inline_svg(svg, "f" + std::to_string(count_) + "-");
    } else {
      const fs::path file = scratch_ / (stem + ".png");
      drawer(file, kReportDpi);
      const std::string png = study::read_text_file(file);
      const auto [w, h] = png_size(png);
      body = "<img src=\"data:image/png;base64," + base64(png) + "\" width=\"" + std::to_string(w) +
             "\" height=\"" + std::to_string(h) + "\" alt=\"" + escape(caption) + "\">";
      ++rasters_;
    }
    ++drawn_;
  } catch (const std::invalid_argument& e) {
    // (the InputError of damaged data: the caller names the case)
    if (std::string(e.what()).find("damaged file: ") != std::string::npos) throw;
    body = "<p class=\"note\">not drawn: " + escape(e.what()) + "</p>";
  }
  return "<figure>" + body + "<figcaption>" + escape(caption) + "</figcaption></figure>\n";
}

}  // namespace tridem::app::report
