#pragma once
// `tridem report`: one self-contained HTML page of a sweep folder (docs/sweep.md): its tables
// and statements (whatever markdown and CSV files the folder holds, rendered generically), every
// figure inline as SVG (the study's p/s figure; per case the frames and the vectors figure, drawn
// by the project's own plot code), every case's config and the versions that made the page.
#include <filesystem>
#include <string>

namespace tridem::app::report {

// The page. InputError naming `field` when `folder` is not a sweep folder or holds no case, or a
// case's complete run file cannot be read (damaged, truncated); a figure that cannot be drawn
// for want of data (no displacement window, no frame at its start) is a note on the page.
std::string study_report_html(const std::filesystem::path& folder, const std::string& field);

}  // namespace tridem::app::report
