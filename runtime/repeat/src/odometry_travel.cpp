#include "ffi/repeat/odometry_travel.hpp"

#include <cmath>

#include "ffi/messages/angles.hpp"

namespace ffi::repeat {

BodyMotion bodyMotion(double ax, double ay, double atheta, double bx, double by, double btheta) {
  const double dx = bx - ax, dy = by - ay, c = std::cos(atheta), s = std::sin(atheta);
  return {c * dx + s * dy, -s * dx + c * dy, msg::wrapAngle(btheta - atheta)};
}

namespace {

double norm2(const BodyMotion& e) {
  const double k = kTurnMetresPerRadian;
  return e.forward_m * e.forward_m + e.left_m * e.left_m + k * k * e.turn_rad * e.turn_rad;
}

}  // namespace

double motionLength(const BodyMotion& d) { return std::sqrt(norm2(d)); }

double routeProgress(const KeyframeSource& route, std::size_t i, const BodyMotion& move) {
  BodyMotion edge{kJunctionSpacingM, 0.0, 0.0};
  double keyframes = 1.0;  // how many keyframes the chord `edge` spans
  if (i + 1 < route.size()) {
    const TaughtPose a = route.taughtPose(i);
    // The chord from keyframe i to the first keyframe after it at least kMinSpacingM away (within the
    // segment): keyframes taken at every frame of a slow corner are a few centimetres apart, and one
    // such edge alone is mostly noise.
    for (std::size_t j = i + 1; j < route.size(); ++j) {
      const TaughtPose b = route.taughtPose(j);
      if (b.segment_id != a.segment_id) break;
      edge = bodyMotion(a.x, a.y, a.theta, b.x, b.y, b.theta);
      keyframes = static_cast<double>(j - i);
      if (norm2(edge) >= kMinSpacingM * kMinSpacingM) break;
    }
  }
  double ee = norm2(edge);
  if (ee < kMinSpacingM * kMinSpacingM) {  // the segment ends within kMinSpacingM: straight ahead
    edge = {kMinSpacingM * keyframes, 0.0, 0.0};
    ee = norm2(edge);
  }
  const double k = kTurnMetresPerRadian;
  const double de = move.forward_m * edge.forward_m + move.left_m * edge.left_m + k * k * move.turn_rad * edge.turn_rad;
  return keyframes * de / ee;
}

}  // namespace ffi::repeat
