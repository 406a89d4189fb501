#include "ffi/repeat/odometry_replay.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "ffi/repeat/guidance.hpp"

namespace ffi::repeat {

namespace {

OdometryBridgeConfig followerConfig(double lookahead_m, double end_tolerance_m) {
  OdometryBridgeConfig c;
  c.enabled = true;
  c.max_distance_m = std::numeric_limits<double>::infinity();
  c.lookahead_m = lookahead_m;
  c.end_tolerance_m = end_tolerance_m;
  return c;
}

}  // namespace

OdometryReplay::OdometryReplay(const CandidateConfig& candidates, double lookahead_m, double end_tolerance_m)
    : candidates_(candidates), follower_(followerConfig(lookahead_m, end_tolerance_m)) {}

void OdometryReplay::checkRoute(const KeyframeSource& route) {
  if (route.size() == 0) throw std::invalid_argument("odometry replay: the route has no keyframes");
  const auto first = route.taughtPose(0).segment_id;
  for (std::size_t i = 1; i < route.size(); ++i) {
    if (route.taughtPose(i).segment_id != first) {
      throw std::invalid_argument("odometry replay follows one segment's odometry, and this route has more than one (keyframe " + std::to_string(i) +
                                  " starts another): repeat one segment (--route) or use repeat.method: ffi_vtr");
    }
  }
}

std::optional<ReplayGuidance> OdometryReplay::guide(const KeyframeSource& route, const std::optional<msg::Pose2D>& odometry) {
  if (!odometry) return std::nullopt;
  if (!follower_.anchored()) follower_.anchor(route, 0.0, *odometry);
  const auto path = follower_.guide(route, odometry);
  if (!path) return std::nullopt;
  ReplayGuidance g;
  g.path = *path;
  const double position = std::max(0.0, path->position);
  g.keyframe = std::min(route.size() - 1, static_cast<std::size_t>(std::lround(position)));
  const auto& c = candidates_;
  double fast = c.speed;
  if (c.follow_taught_speed) {
    if (const auto taught = taughtSpeed(route, g.keyframe)) fast = std::clamp(*taught * c.taught_speed_gain, c.slow_speed, std::max(c.slow_speed, c.max_speed));
  }
  // Braked as ffi-vtr brakes (guidance.hpp), but from where the odometry puts the robot, not from a
  // keyframe: a corner at the taught distance from the keyframe behind it less the part of the edge
  // already driven, the end at the odometry's own distance to it.
  const auto here = static_cast<std::size_t>(std::floor(std::min(position, static_cast<double>(route.size() - 1))));
  double edge = 0.0;
  if (here + 1 < route.size() && route.taughtPose(here + 1).segment_id == route.taughtPose(here).segment_id) {
    const TaughtPose a = route.taughtPose(here), b = route.taughtPose(here + 1);
    edge = std::hypot(b.x - a.x, b.y - a.y);
  }
  const double driven = (position - static_cast<double>(here)) * edge;
  g.wanted_speed = fast;
  if (c.corner_decel > 0.0) {
    const double lookahead = std::max(c.corner_lookahead_m, (fast * fast - c.slow_speed * c.slow_speed) / (2.0 * c.corner_decel));
    const auto braking = [&](double d) { return std::sqrt(c.slow_speed * c.slow_speed + 2.0 * c.corner_decel * std::max(0.0, d)); };
    if (const auto d = distanceToCorner(route, here, lookahead + driven, c.corner_turn_deg)) g.wanted_speed = std::min(g.wanted_speed, braking(*d - driven));
    g.wanted_speed = std::min(g.wanted_speed, braking(path->to_end_m));
  } else {
    if (upcomingTurnDeg(route, here, c.corner_lookahead_m + driven) > c.corner_turn_deg || path->to_end_m < c.corner_lookahead_m) g.wanted_speed = c.slow_speed;
  }
  return g;
}

}  // namespace ffi::repeat
