#include "ffi/repeat/odometry_travel.hpp"

#include <algorithm>
#include <cmath>

namespace ffi::repeat {

double wrapAngle(double radians) { return std::remainder(radians, 2.0 * M_PI); }

double travelMetres(double dx, double dy, double dtheta) { return std::hypot(dx, dy) + kTurnMetresPerRadian * std::abs(wrapAngle(dtheta)); }

double keyframeSpacing(const KeyframeSource& route, std::size_t i) {
  if (i + 1 >= route.size()) return kJunctionSpacingM;
  const TaughtPose a = route.taughtPose(i), b = route.taughtPose(i + 1);
  const double d = a.segment_id == b.segment_id ? travelMetres(b.x - a.x, b.y - a.y, b.theta - a.theta) : kJunctionSpacingM;
  return std::max(d, kMinSpacingM);
}

}  // namespace ffi::repeat
