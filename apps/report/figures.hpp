#pragma once
// The figures of `tridem report`, embedded in the page: particle figures (frames, vectors, fit
// overlays) as PNG at kReportDpi, base64 inline; charts and maps as inline SVG while the SVG is
// small (kMaxInlineSvgBytes), else PNG too. A figure that cannot be drawn for want of data is a
// note on the page; damaged data (an InputError naming a damaged file) is the caller's error.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>

namespace tridem::app::report {

inline constexpr double kReportDpi = 120;  // PNG pixels per inch of the report's raster figures
inline constexpr std::size_t kMaxInlineSvgBytes = 200'000;

class ReportFigures {
 public:
  ReportFigures();
  ~ReportFigures();
  ReportFigures(const ReportFigures&) = delete;
  ReportFigures& operator=(const ReportFigures&) = delete;

  // Draws the figure into `file` (its extension picks PNG or SVG) at `png_dpi`.
  using Drawer = std::function<void(const std::filesystem::path& file, double png_dpi)>;
  enum class Kind { raster, vector };
  // A <figure> with the image and `caption`, or with a note saying why it was not drawn.
  std::string draw(Kind kind, const std::string& caption, const Drawer& drawer);

  [[nodiscard]] int drawn() const { return drawn_; }
  [[nodiscard]] int rasters() const { return rasters_; }

 private:
  std::filesystem::path scratch_;
  int count_ = 0, drawn_ = 0, rasters_ = 0;
};

}  // namespace tridem::app::report
