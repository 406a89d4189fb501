#include "ffi/repeat/passive_safety.hpp"

#include <algorithm>
#include <cmath>

namespace ffi::repeat {

std::optional<double> passiveSafetySpeed(const std::vector<MovingObstacle>& people, const PassiveSafetyInputs& robot, const PassiveSafetyConfig& config) {
  if (!config.enabled || robot.decel <= 0.0) return std::nullopt;
  std::optional<double> limit;
  for (const MovingObstacle& p : people) {
    const double distance = std::hypot(p.x, p.y);
    const double d = distance - p.radius_m - robot.robot_radius_m;
    const double v_p = std::max(config.min_person_speed, p.peak_speed);
    const double c = distance > 0.0 ? std::max(0.0, p.x / distance) : 1.0;
    // A v^2 + B v + K <= 0
    const double a2 = c / (2.0 * robot.decel);
    const double b = v_p / robot.decel + c * config.reaction_s;
    const double k = v_p * config.reaction_s + robot.margin_m - d;
    double v = 0.0;
    // The positive root, written so that it does not cancel for a tiny a2 (someone nearly beside).
    if (k < 0.0) v = -2.0 * k / (b + std::sqrt(b * b - 4.0 * a2 * k));
    limit = limit ? std::min(*limit, v) : v;
  }
  return limit;
}

}  // namespace ffi::repeat
