// The blow-up guard (docs/dem.md "Blow-up"): NonFiniteState's message and the state scan.
#include "finite.hpp"

#include <charconv>
#include <cmath>
#include <string>

#include "dem/errors.hpp"

namespace tridem::dem {

namespace {

// Shortest round-trip text of v; "nan" (whatever its sign bit), "inf", "-inf" for the values that
// are not finite.
std::string number(double v) {
  if (std::isnan(v)) return "nan";
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, v).ptr;
  return std::string(text, end);
}

std::string pair(const Eigen::Vector2d& p) {
  return "(" + number(p.x()) + ", " + number(p.y()) + ")";
}

std::string message(long step, int disc, const Eigen::Vector2d& position,
                    const Eigen::Vector2d& velocity, int discs) {
  std::string m = "non-finite state at step " + std::to_string(step) + ": disc " +
                  std::to_string(disc) + " at " + pair(position) + " with velocity " +
                  pair(velocity);
  if (discs > 1) m += " (" + std::to_string(discs) + " discs non-finite)";
  return m;
}

}  // namespace

NonFiniteState::NonFiniteState(long step_, int disc_, const Eigen::Vector2d& position_,
                               const Eigen::Vector2d& velocity_, int discs_)
    : std::runtime_error(message(step_, disc_, position_, velocity_, discs_)),
      step(step_),
      disc(disc_),
      position(position_),
      velocity(velocity_),
      discs(discs_) {}

void require_finite(const Simulation::State& s) {
  if (s.x.allFinite() && s.v.allFinite()) [[likely]]
    return;
  int first = -1, count = 0;  // current index of the lowest original id; discs not finite
  for (int k = 0; k < s.n; ++k) {
    if (s.x.col(k).allFinite() && s.v.col(k).allFinite()) continue;
    ++count;
    if (first < 0 || s.orig[k] < s.orig[first]) first = k;
  }
  throw NonFiniteState(s.step, s.orig[first], s.x.col(first), s.v.col(first), count);
}

}  // namespace tridem::dem
