#include "ffi/repeat/detour_planner.hpp"

#include <algorithm>
#include <cmath>

#include "ffi/repeat/odometry_travel.hpp"

namespace ffi::repeat {

DetourPlan DetourPlanner::update(const DetourInputs& in) {
  DetourPlan plan;
  plan.max_deviation_deg = normal_deg_;
  if (!config_.enabled) return plan;
  if (in.confident && in.odometry) last_confident_ = in.odometry;
  if (!route_origin_) {
    if (!in.blocked_towards_route) {
      blocked_since_.reset();
      return plan;
    }
    if (!blocked_since_) blocked_since_ = in.t_s;
    if (in.t_s - *blocked_since_ < config_.wait_s || !in.odometry) return plan;
    const bool recently_confident = config_.confident_within_m > 0.0 && !in.lost && last_confident_ &&
                                    std::hypot(in.odometry->x - last_confident_->x, in.odometry->y - last_confident_->y) <= config_.confident_within_m;
    if (!in.confident && !recently_confident) return plan;
    route_origin_ = in.odometry;  // stopped in front of the obstacle, facing along the route
    plan.started = true;
  }
  if (in.odometry) {
    const msg::Pose2D& o = *route_origin_;
    const BodyMotion since_origin = bodyMotion(o.x, o.y, o.theta, in.odometry->x, in.odometry->y, in.odometry->theta);
    plan.lateral_m = since_origin.left_m;
    plan.forward_m = since_origin.forward_m;
    plan.heading_offset_rad = since_origin.turn_rad;
  }
  peak_lateral_m_ = std::max(peak_lateral_m_, std::abs(plan.lateral_m));
  // Over once the robot went round (left the route by more than done_lateral_m) and is back on it with
  // the route free ahead (not merely back in front of the obstacle after a back-off).
  if (peak_lateral_m_ > config_.done_lateral_m && std::abs(plan.lateral_m) <= config_.done_lateral_m && in.route_clear) {
    route_origin_.reset();
    blocked_since_.reset();
    peak_lateral_m_ = 0.0;
    side_ = 0;
    backoff_to_m_.reset();
    plan.ended = true;
    return plan;
  }
  plan.side = side_;
  if (backoff_to_m_ && plan.forward_m <= *backoff_to_m_) backoff_to_m_.reset();
  plan.backing_off = backoff_to_m_.has_value();
  plan.active = !in.lost || in.bridged;  // round the obstacle by odometry while the bridge's distance lasts
  if (plan.active) {
    constexpr double kDeg = 180.0 / M_PI;
    plan.max_deviation_deg = config_.max_deviation_deg;
    plan.route_direction_deg = -plan.heading_offset_rad * kDeg;
  }
  return plan;
}

bool DetourPlanner::allows(const DetourPlan& plan, double x, double y, double end_direction_deg) const {
  if (!plan.active) return true;
  return std::abs(end_direction_deg - plan.route_direction_deg) <= config_.max_deviation_deg && withinCorridor(plan, x, y);
}

bool DetourPlanner::withinCorridor(const DetourPlan& plan, double x, double y) const {
  if (!plan.active) return true;
  const double c = std::cos(plan.heading_offset_rad), s = std::sin(plan.heading_offset_rad);
  const double lateral_end = plan.lateral_m + s * x + c * y;
  return std::abs(lateral_end) <= config_.max_lateral_m || std::abs(lateral_end) < std::abs(plan.lateral_m);
}

}  // namespace ffi::repeat
