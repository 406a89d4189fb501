#include "ffi/repeat/passive_safety.hpp"

#include <algorithm>
#include <cmath>

namespace ffi::repeat {

namespace {

// Stopping before they reach: v_p (T_r + v / a) + c (v T_r + v^2 / (2 a)) + margin - d at speed v (<= 0: in time).
double shortfall(double v, double v_p, double c, double d, double margin, double reaction_s, double decel) {
  return v_p * (reaction_s + v / decel) + c * (v * reaction_s + v * v / (2.0 * decel)) + margin - d;
}

}  // namespace

std::optional<double> passiveSafetySpeed(const std::vector<MovingObstacle>& people, const PassiveSafetyInputs& robot, const PassiveSafetyConfig& config) {
  if (!config.enabled || robot.decel <= 0.0) return std::nullopt;
  std::optional<double> limit;
  for (const MovingObstacle& p : people) {
    if (p.x <= 0.0) continue;  // beside or behind: not driven towards (a NaN position is not skipped: it stands the robot below)
    const double distance = std::hypot(p.x, p.y);
    const double d = distance - p.near_m - robot.robot_radius_m;
    const double v_p = std::max(config.min_person_speed, p.peak_speed);
    const double c = distance > 0.0 ? p.x / distance : 1.0;
    // A v^2 + B v + K <= 0
    const double a2 = c / (2.0 * robot.decel);
    const double b = v_p / robot.decel + c * config.reaction_s;
    const double k = shortfall(0.0, v_p, c, d, robot.margin_m, config.reaction_s, robot.decel);
    double v = 0.0;
    // The positive root, written so that it does not cancel for a tiny a2 (someone nearly beside).
    if (k < 0.0) v = -2.0 * k / (b + std::sqrt(b * b - 4.0 * a2 * k));
    if (config.creep && v < robot.creep_speed && shortfall(robot.creep_speed, v_p, c, d, 0.0, config.reaction_s, robot.decel) <= 0.0) {
      v = robot.creep_speed;
    }
    if (!std::isfinite(v)) v = 0.0;  // an infinite position or speed: stand (std::min would drop a NaN)
    limit = limit ? std::min(*limit, v) : v;
  }
  return limit;
}

}  // namespace ffi::repeat
