#include "ffi/repeat/moving_evasion.hpp"

#include <cmath>

namespace ffi::repeat {

std::vector<std::array<double, 2>> brakingPath(Velocity current, const CandidateConfig& c, double until_s) {
  std::vector<std::array<double, 2>> points;
  double x = 0.0, y = 0.0, th = 0.0;
  Velocity at = current;
  for (double t = c.step_s; t <= until_s + 1e-9; t += c.step_s) {
    const Velocity next = accelerationLimited(at, {0.0, 0.0}, c.max_accel, c.max_turn_accel, c.step_s);
    const double mv = 0.5 * (at.v + next.v), mw = 0.5 * (at.omega + next.omega);
    x += mv * c.step_s * std::cos(th + 0.5 * mw * c.step_s);
    y += mv * c.step_s * std::sin(th + 0.5 * mw * c.step_s);
    th += mw * c.step_s;
    at = next;
    points.push_back({x, y});
  }
  return points;
}

EvasionChoice evadeMoving(const std::vector<Candidate>& candidates, const ObstacleGrid& grid, Velocity current, const CandidateConfig& config,
                          double max_speed, double max_deviation_deg, double margin_s) {
  EvasionChoice out;
  if (grid.predicted.moving.empty()) return out;
  const double horizon = grid.predicted.predict_s;
  out.braking_conflict_s = grid.predicted.firstConflict(brakingPath(current, config, horizon), config.step_s);
  if (!out.braking_conflict_s) return out;  // stopping is safe: stop
  const bool inside_margin = grid.blocked(0.0, 0.0);
  const double here_m = grid.pointDistance(0.0, 0.0);
  double best_t = *out.braking_conflict_s + margin_s;
  for (const Candidate& c : candidates) {
    if (std::abs(c.end_direction_deg) > max_deviation_deg || c.v > max_speed + 1e-9) continue;
    bool free = true;
    for (const auto& p : c.points) {
      if (grid.blocked(p[0], p[1]) && !(inside_margin && grid.escapes(p[0], p[1], here_m))) {
        free = false;
        break;
      }
    }
    if (!free) continue;
    const auto conflict = grid.predicted.firstConflict(c.points, c.step_s);
    const double t = conflict.value_or(horizon + 1.0);
    if (t > best_t + 1e-9 || (out.best && std::abs(t - best_t) <= 1e-9 && c.v > out.best->v)) {
      best_t = t;
      out.best = c;
      out.chosen_conflict_s = conflict;
    }
  }
  return out;
}

}  // namespace ffi::repeat
