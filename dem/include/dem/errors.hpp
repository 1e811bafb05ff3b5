#pragma once
// A run that failed physically (docs/dem.md "Blow-up"), as opposed to bad input
// (std::invalid_argument, dem/params.hpp): the integration produced a position or velocity that
// is not a finite number.
#include <Eigen/Core>
#include <stdexcept>

namespace tridem::dem {

// Thrown by Simulation::advance (and so dem::run) at the first step where a disc's position or
// velocity is NaN or infinite; the Simulation is left at that step, readable but not to be
// advanced. what(): "non-finite state at step <step>: disc <disc> at (<x>, <y>) with velocity
// (<vx>, <vy>)", and "(<discs> discs non-finite)" when more than one is.
struct NonFiniteState : std::runtime_error {
  NonFiniteState(long step, int disc, const Eigen::Vector2d& position,
                 const Eigen::Vector2d& velocity, int discs);
  long step;  // the step whose state is not finite
  int disc;   // the lowest-numbered such disc, ORIGINAL id (the run file's disc index)
  Eigen::Vector2d position, velocity;  // of that disc at `step` (velocity: the integrator's,
                                       // the half-step one when a list rebuild finds it)
  int discs;                           // how many discs are not finite
};

}  // namespace tridem::dem
