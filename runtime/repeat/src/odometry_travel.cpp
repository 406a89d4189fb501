#include "ffi/repeat/odometry_travel.hpp"

#include <cmath>

#include "ffi/messages/angles.hpp"

namespace ffi::repeat {

BodyMotion bodyMotion(double ax, double ay, double atheta, double bx, double by, double btheta) {
  const double dx = bx - ax, dy = by - ay, c = std::cos(atheta), s = std::sin(atheta);
  return {c * dx + s * dy, -s * dx + c * dy, msg::wrapAngle(btheta - atheta)};
}

double routeProgress(const KeyframeSource& route, std::size_t i, const BodyMotion& move) {
  BodyMotion edge{kJunctionSpacingM, 0.0, 0.0};
  if (i + 1 < route.size()) {
    const TaughtPose a = route.taughtPose(i), b = route.taughtPose(i + 1);
    if (a.segment_id == b.segment_id) edge = bodyMotion(a.x, a.y, a.theta, b.x, b.y, b.theta);
  }
  const double k = kTurnMetresPerRadian;
  double ee = edge.forward_m * edge.forward_m + edge.left_m * edge.left_m + k * k * edge.turn_rad * edge.turn_rad;
  if (ee < kMinSpacingM * kMinSpacingM) {
    edge = {kMinSpacingM, 0.0, 0.0};
    ee = kMinSpacingM * kMinSpacingM;
  }
  const double de = move.forward_m * edge.forward_m + move.left_m * edge.left_m + k * k * move.turn_rad * edge.turn_rad;
  return de / ee;
}

}  // namespace ffi::repeat
