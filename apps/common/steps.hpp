#pragma once
// The one parser of step numbers: run files name frames and windows by them (/frames/<step>,
// /displacement/<a>_<b>, docs/run-file.md) and flags give them (--frame, --velocity). Each caller
// says in its own words what was wrong (a flag's InputError, a damaged file's message).
#include <charconv>
#include <optional>
#include <string_view>
#include <system_error>

namespace tridem::app {

// Decimal digits only (no sign, no space), a value >= 0 that fits a long; nullopt otherwise.
[[nodiscard]] inline std::optional<long> step_number(std::string_view text) {
  long v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || end != text.data() + text.size() || v < 0) return std::nullopt;
  return v;
}

}  // namespace tridem::app
