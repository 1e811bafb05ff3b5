#pragma once
// The one number formatter of the apps: every number written as text (tables, CSV, TOML,
// figure labels, messages) goes through one of these, so a table and a figure never disagree
// on how a value reads. Non-finite values print as "n/a" where a reader sees them (tables,
// labels); the exact forms (shortest) print them as C does ("nan", "inf").
#include <string>

namespace tridem::app::fmt {

// Shortest text that reads back to the same double (std::to_chars): CSV and TOML round trips.
[[nodiscard]] std::string shortest(double v);

// printf's %.<digits>g; "n/a" when v is not finite.
[[nodiscard]] std::string general(double v, int digits);

// printf's %.<decimals>f; "n/a" when v is not finite.
[[nodiscard]] std::string fixed(double v, int decimals);

// "v ± sigma", both with `decimals` decimals; v alone when sigma is not finite.
[[nodiscard]] std::string plus_minus(double v, double sigma, int decimals);

// A chart's tick label: %g, with values within 1e-9 steps of zero shown as 0 (a sum of steps
// lands on -1e-17 rather than 0).
[[nodiscard]] std::string tick(double v, double step);

// An integer as text (%lld), for counts stored as doubles (means over packings of a count).
[[nodiscard]] std::string integer(double v);

}  // namespace tridem::app::fmt
