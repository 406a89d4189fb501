#include "ffi/sim/scripted_operator.hpp"

#include <algorithm>
#include <cmath>

#include "ffi/messages/angles.hpp"
#include "ffi/sim/geometry.hpp"

namespace ffi::sim {

ScriptedOperator::ScriptedOperator(std::vector<Vec2> path, OperatorConfig config) : path_(std::move(path)), config_(config) {
  cumulative_.push_back(0.0);
  for (std::size_t i = 1; i < path_.size(); ++i) cumulative_.push_back(cumulative_.back() + norm(path_[i] - path_[i - 1]));
}

double ScriptedOperator::progress() const { return cumulative_.back() > 0 ? s_ / cumulative_.back() : 1.0; }

OperatorCommand ScriptedOperator::next(const Pose& pose) {
  const Vec2 p{pose.x, pose.y};
  // Project onto the path, searching forward from the last projection (the path may cross itself).
  double best_d = 1e18, best_s = s_;
  for (std::size_t i = 0; i + 1 < path_.size(); ++i) {
    if (cumulative_[i + 1] < s_ - 0.5) continue;
    const Vec2 a = path_[i], b = path_[i + 1];
    const double len = cumulative_[i + 1] - cumulative_[i];
    const double u = len > 0 ? std::clamp(dot(p - a, b - a) / (len * len), 0.0, 1.0) : 0.0;
    const double d = norm(p - (a + u * (b - a)));
    if (d < best_d - 1e-9) {
      best_d = d;
      best_s = cumulative_[i] + u * len;
    }
    if (cumulative_[i] > s_ + 3.0) break;
  }
  s_ = std::max(s_, best_s);
  const double total = cumulative_.back();
  const Vec2 goal = path_.back();
  if (total - s_ < config_.goal_tolerance_m || norm(p - goal) < config_.goal_tolerance_m) return {0.0, 0.0, true};
  // Lookahead point.
  const double target_s = std::min(total, s_ + config_.lookahead_m);
  std::size_t k = 0;
  while (k + 2 < cumulative_.size() && cumulative_[k + 1] < target_s) ++k;
  const double len = cumulative_[k + 1] - cumulative_[k];
  const Vec2 target = path_[k] + (len > 0 ? (target_s - cumulative_[k]) / len : 0.0) * (path_[k + 1] - path_[k]);
  const double bearing = msg::wrapAngle(std::atan2(target.y - p.y, target.x - p.x) - pose.theta);
  const double dist = std::max(norm(target - p), 1e-3);
  const double curvature = 2.0 * std::sin(bearing) / dist;
  double v = config_.cruise_speed * std::clamp(1.0 - std::abs(bearing) / 1.2, 0.15, 1.0);
  v = std::min(v, std::max(0.1, (total - s_) * 1.5));  // slow down for the end
  double omega = std::clamp(v * curvature, -config_.max_turn_rate, config_.max_turn_rate);
  if (std::abs(bearing) > 1.2) {
    v = 0.0;  // turn on the spot towards the path
    omega = std::copysign(config_.max_turn_rate, bearing);
  }
  return {v, omega, false};
}

}  // namespace ffi::sim
