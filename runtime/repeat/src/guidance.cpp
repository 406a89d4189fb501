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

std::optional<double> distanceToCorner(const KeyframeSource& route, std::size_t from, double up_to_m, double turn_deg) {
  if (from >= route.size()) return std::nullopt;
  const TaughtPose start = route.taughtPose(from);
  double travelled = 0.0;
  for (std::size_t i = from; i + 1 < route.size(); ++i) {
    const TaughtPose a = route.taughtPose(i), b = route.taughtPose(i + 1);
    if (b.segment_id != start.segment_id) break;
    travelled += std::hypot(b.x - a.x, b.y - a.y);
    if (travelled > up_to_m) break;
    if (std::abs(msg::wrapAngle(b.theta - start.theta)) * 180.0 / M_PI > turn_deg) return travelled;
  }
  return std::nullopt;
}

double upcomingSignedTurnDeg(const KeyframeSource& route, std::size_t from, double lookahead_m) {
  return signedTurnAheadDeg(route, static_cast<double>(from), lookahead_m);
}

double signedTurnAheadDeg(const KeyframeSource& route, double position, double lookahead_m) {
  if (route.size() == 0 || !std::isfinite(position)) return 0.0;
  position = std::clamp(position, 0.0, static_cast<double>(route.size() - 1));
  const auto first = static_cast<std::size_t>(std::floor(position));
  const double done = position - static_cast<double>(first);  // of the first edge, already behind
  const TaughtPose start = route.taughtPose(first);
  double travelled = 0.0, turn = 0.0;
  for (std::size_t i = first; i + 1 < route.size(); ++i) {
    const TaughtPose a = route.taughtPose(i), b = route.taughtPose(i + 1);
    if (b.segment_id != start.segment_id) break;
    double ahead = i == first ? 1.0 - done : 1.0;  // the part of the edge still ahead
    const double length = std::hypot(b.x - a.x, b.y - a.y);
    const bool last_edge = travelled + ahead * length > lookahead_m;
    if (last_edge) ahead = (lookahead_m - travelled) / length;  // the edge reaching past the look-ahead: up to it
    travelled += ahead * length;
    // Step by step, so that a U-turn on the spot (180 degrees or a little more within the look-ahead)
    // stays a turn its own way instead of wrapping to the other side.
    turn += ahead * msg::wrapAngle(b.theta - a.theta) * 180.0 / M_PI;
    if (last_edge) break;
  }
  return turn;
}

double taughtTurnBetweenDeg(const KeyframeSource& route, double from, double to) {
  if (route.size() < 2 || !std::isfinite(from) || !std::isfinite(to)) return 0.0;
  const double last = static_cast<double>(route.size() - 1);
  const double lo = std::clamp(std::min(from, to), 0.0, last), hi = std::clamp(std::max(from, to), 0.0, last);
  double turn = 0.0;
  for (auto i = static_cast<std::size_t>(std::floor(lo)); i + 1 < route.size() && static_cast<double>(i) < hi; ++i) {
    const double covered = std::min(hi, static_cast<double>(i + 1)) - std::max(lo, static_cast<double>(i));  // of edge i -> i+1
    const TaughtPose a = route.taughtPose(i), b = route.taughtPose(i + 1);
    if (covered <= 0.0 || a.segment_id != b.segment_id) continue;
    turn += covered * msg::wrapAngle(b.theta - a.theta) * 180.0 / M_PI;
  }
  return to >= from ? turn : -turn;
}

double distanceToRouteEnd(const KeyframeSource& route, std::size_t from, double up_to_m) {
  double travelled = 0.0;
  for (std::size_t i = from; i + 1 < route.size() && travelled < up_to_m; ++i) {
    const TaughtPose a = route.taughtPose(i), b = route.taughtPose(i + 1);
    // Across a junction (another odometry frame) the keyframes are taken as 0.3 m apart.
    travelled += a.segment_id == b.segment_id ? std::hypot(b.x - a.x, b.y - a.y) : 0.3;
  }
  return travelled;
}

std::optional<double> taughtSpeed(const KeyframeSource& route, std::size_t at, int window) {
  if (at >= route.size()) return std::nullopt;
  const TaughtPose centre = route.taughtPose(at);
  const std::size_t from = at >= static_cast<std::size_t>(window) ? at - static_cast<std::size_t>(window) : 0;
  const std::size_t to = std::min(route.size() - 1, at + static_cast<std::size_t>(window));
  double distance = 0.0;
  std::int64_t t0 = 0, t1 = 0;
  bool started = false;
  for (std::size_t i = from; i < to; ++i) {
    const TaughtPose a = route.taughtPose(i), b = route.taughtPose(i + 1);
    if (a.segment_id != centre.segment_id || b.segment_id != centre.segment_id) continue;
    distance += std::hypot(b.x - a.x, b.y - a.y);
    if (!started) t0 = a.stamp_ns;
    started = true;
    t1 = b.stamp_ns;
  }
  const double seconds = static_cast<double>(t1 - t0) / 1e9;
  if (!started || !(seconds > 0.0)) return std::nullopt;
  return distance / seconds;
}

double latencyCompensatedGoalDeg(double goal_deg, double turn_rate, double latency_s) {
  return goal_deg - turn_rate * std::max(0.0, latency_s) * 180.0 / M_PI;
}

GuidanceResult guide(const TrackingResult& tracking, int image_width_px, const KeyframeSource& route,
                     const MotionProbabilityConfig& probability, const CandidateConfig& c) {
  GuidanceResult g;
  g.decision = motionProbability(tracking.flows, image_width_px, probability);
  g.goal_deg = goalDirectionDeg(g.decision, probability);
  if (c.turn_feedforward) {
    g.feedforward_deg = signedTurnAheadDeg(route, tracking.cell_position, c.turn_feedforward_lookahead_m);
    g.goal_deg = std::clamp(g.goal_deg + g.feedforward_deg, -90.0, 90.0);
  }
  const double straight = g.decision.valid ? g.decision.probability[0] : 0.0;
  double fast = c.speed;
  g.taught_speed = taughtSpeed(route, tracking.tracked);
  g.turn_on_spot = c.turn_in_place && g.taught_speed && *g.taught_speed < 0.5 * c.slow_speed &&
                   std::abs(upcomingSignedTurnDeg(route, tracking.tracked, c.turn_feedforward_lookahead_m)) > c.turn_in_place_min_goal_deg;
  if (g.turn_on_spot && !c.turn_feedforward) g.feedforward_deg = upcomingSignedTurnDeg(route, tracking.tracked, c.turn_feedforward_lookahead_m);
  if (c.follow_taught_speed) {
    if (g.taught_speed) fast = std::clamp(*g.taught_speed * c.taught_speed_gain, c.slow_speed, std::max(c.slow_speed, c.max_speed));
  }
  const double confidence = std::min(straight / c.full_speed_p_straight, 1.0);  // (this order passes a NaN on to the loop's guard)
  g.wanted_speed = cornerAndEndLimitedSpeed(route, tracking.tracked, c.slow_speed + (fast - c.slow_speed) * confidence, fast, c);
  g.confident_speed = cornerAndEndLimitedSpeed(route, tracking.tracked, fast, fast, c);
  g.upcoming_turn_deg = upcomingTurnDeg(route, tracking.tracked, c.corner_lookahead_m);
  return g;
}

double cornerAndEndLimitedSpeed(const KeyframeSource& route, std::size_t from, double wanted, double fast, const CandidateConfig& c) {
  if (c.corner_decel > 0.0) {
    // Look at least as far as braking from the fast speed takes, so that the profile starts above it.
    const double lookahead = std::max(c.corner_lookahead_m, (fast * fast - c.slow_speed * c.slow_speed) / (2.0 * c.corner_decel));
    const auto braking = [&](double d) { return std::sqrt(c.slow_speed * c.slow_speed + 2.0 * c.corner_decel * d); };
    if (const auto d = distanceToCorner(route, from, lookahead, c.corner_turn_deg)) wanted = std::min(wanted, braking(*d));
    const double to_end = distanceToRouteEnd(route, from, lookahead);
    if (to_end < lookahead) wanted = std::min(wanted, braking(to_end));
    return wanted;
  }
  if (upcomingTurnDeg(route, from, c.corner_lookahead_m) > c.corner_turn_deg) wanted = c.slow_speed;
  // The end of the route is approached like a corner: at slow_speed within corner_lookahead_m of it, so
  // that the stop at the last keyframe does not overshoot (the taught speed may be high).
  if (distanceToRouteEnd(route, from, c.corner_lookahead_m) < c.corner_lookahead_m) wanted = c.slow_speed;
  return wanted;
}

}  // namespace ffi::repeat
