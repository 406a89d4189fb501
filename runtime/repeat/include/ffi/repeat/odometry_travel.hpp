#pragma once
// The one odometry motion model of the repeat runtime: how far along the route a change of pose moves
// the robot. Turning on the spot also moves along the route (teaching turns make keyframes too), so a
// radian of turn counts as kTurnMetresPerRadian metres, in the tracker's prediction and in the keyframe
// spacing alike.

#include <cstddef>

#include "ffi/repeat/keyframe_source.hpp"

namespace ffi::repeat {

inline constexpr double kTurnMetresPerRadian = 0.5;
inline constexpr double kJunctionSpacingM = 0.3;  // across a junction the odometry frames differ: a typical spacing
inline constexpr double kMinSpacingM = 0.05;

// hypot(dx, dy) + kTurnMetresPerRadian * |wrapped dtheta|
double travelMetres(double dx, double dy, double dtheta);
// Travel from keyframe i to i + 1 (at least kMinSpacingM; the last keyframe: kJunctionSpacingM).
double keyframeSpacing(const KeyframeSource& route, std::size_t i);
// Angle wrapped to [-pi, pi].
double wrapAngle(double radians);

}  // namespace ffi::repeat
