#include "ffi/repeat/turn_in_place.hpp"

#include <algorithm>
#include <cmath>

namespace ffi::repeat {

std::optional<Candidate> turnTowardsGoal(const ObstacleGrid& grid, double goal_direction_deg, const CandidateConfig& c, Velocity current) {
  if (!c.turn_in_place || !std::isfinite(goal_direction_deg)) return std::nullopt;
  if (std::abs(goal_direction_deg) < c.turn_in_place_min_goal_deg) return std::nullopt;
  // Still rolling: braking takes time and only the robot's place is checked; stop first, turn later.
  if (std::abs(current.v) > c.max_accel * c.control_period_s + 1e-9) return std::nullopt;
  if (grid.blocked(0.0, 0.0) && !grid.escapes(0.0, 0.0, grid.pointDistance(0.0, 0.0))) return std::nullopt;  // touching
  const double side = goal_direction_deg > 0.0 ? 1.0 : -1.0;
  const double rate = std::min(c.turn_in_place_rate, c.max_turn_rate);
  Candidate k;
  k.v = 0.0;
  k.omega = side * rate;
  k.command = accelerationLimited(current, {0.0, k.omega}, c.max_accel, c.max_turn_accel, c.control_period_s);
  k.command.v = 0.0;  // brake at once: only the robot's own place is checked
  k.points = {{0.0, 0.0}};
  const double turned_deg = rate * c.horizon_s * 180.0 / M_PI;
  k.end_direction_deg = side * std::min(turned_deg, std::abs(goal_direction_deg));
  return k;
}

}  // namespace ffi::repeat
