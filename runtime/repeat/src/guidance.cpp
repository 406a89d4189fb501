#include "ffi/repeat/guidance.hpp"

#include <algorithm>
#include <cmath>

#include "ffi/messages/angles.hpp"

namespace ffi::repeat {

double upcomingTurnDeg(const KeyframeSource& route, std::size_t from, double lookahead_m) {
  if (from >= route.size()) return 0.0;
  const TaughtPose start = route.taughtPose(from);
  double travelled = 0.0, largest = 0.0;
  for (std::size_t i = from; i + 1 < route.size() && travelled < lookahead_m; ++i) {
    const TaughtPose a = route.taughtPose(i), b = route.taughtPose(i + 1);
    if (b.segment_id != start.segment_id) break;
    travelled += std::hypot(b.x - a.x, b.y - a.y);
    largest = std::max(largest, std::abs(msg::wrapAngle(b.theta - start.theta)) * 180.0 / M_PI);
  }
  return largest;
}

GuidanceResult guide(const TrackingResult& tracking, int image_width_px, const KeyframeSource& route,
                     const MotionProbabilityConfig& probability, const CandidateConfig& c) {
  GuidanceResult g;
  g.decision = motionProbability(tracking.flows, image_width_px, probability);
  g.goal_deg = goalDirectionDeg(g.decision, probability);
  const double straight = g.decision.valid ? g.decision.probability[0] : 0.0;
  g.wanted_speed = c.slow_speed + (c.speed - c.slow_speed) * straight;
  g.upcoming_turn_deg = upcomingTurnDeg(route, tracking.tracked, c.corner_lookahead_m);
  if (g.upcoming_turn_deg > c.corner_turn_deg) g.wanted_speed = c.slow_speed;
  return g;
}

}  // namespace ffi::repeat
