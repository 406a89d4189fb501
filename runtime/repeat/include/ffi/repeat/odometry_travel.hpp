#pragma once
// The one odometry motion model of the repeat runtime: how far along the route a change of pose moves
// the robot, in keyframes.
//
// A move is measured in the robot's body frame at the previous pose, as the 3-vector
//     d = (forward m, left m, kTurnMetresPerRadian * turn rad)
// and the taught edge from keyframe i to i + 1 as the same 3-vector e (keyframe i+1's pose in keyframe
// i's frame). The progress along the edge is the projection
//     ds = (d . e) / (e . e)            keyframes, signed
// so driving the taught edge once gives ds = 1, a turn in the taught direction on a taught turn counts,
// and steering back and forth on a straight edge cancels out (it moved nothing along the route; counting
// |turn| as travel made the tracker run ahead of the robot wherever the route turns and keyframes are
// dense). An edge shorter than kMinSpacingM (keyframes taken at every frame of a slow corner, a few
// centimetres and degrees apart) is measured on the chord E to the first keyframe i + n at least that far
// on, ds = n (d . E) / (E . E): taken alone, such an edge was replaced by kMinSpacingM straight ahead,
// which counted a corner's progress at about half and left the tracker 3 to 5 keyframes behind the
// robot through it. Across a junction, or for the last keyframe, e is kJunctionSpacingM straight ahead;
// a segment that ends within kMinSpacingM counts kMinSpacingM per keyframe straight ahead.

#include <cstddef>

#include "ffi/repeat/keyframe_source.hpp"

namespace ffi::repeat {

inline constexpr double kTurnMetresPerRadian = 0.5;
inline constexpr double kJunctionSpacingM = 0.3;  // across a junction the odometry frames differ: a typical spacing
inline constexpr double kMinSpacingM = 0.05;      // an edge shorter than this (in |e|) is measured on a longer chord

// A change of pose in the robot's body frame at the earlier pose (REP-103: x forward, y left).
struct BodyMotion {
  double forward_m = 0.0;
  double left_m = 0.0;
  double turn_rad = 0.0;  // wrapped to [-pi, pi]
};

// The move from pose a to pose b (odometry x, y, theta), in a's body frame.
BodyMotion bodyMotion(double ax, double ay, double atheta, double bx, double by, double btheta);
// |d| = sqrt(forward^2 + left^2 + (kTurnMetresPerRadian turn)^2): a move's length in the model's metres.
double motionLength(const BodyMotion& d);
// ds = (d . e) / (e . e): keyframes travelled along the edge from keyframe i to i + 1 (signed; a short
// edge on the chord to the first keyframe kMinSpacingM away).
double routeProgress(const KeyframeSource& route, std::size_t i, const BodyMotion& move);

}  // namespace ffi::repeat
