#pragma once
// The place in a turn that a match's flow points to (not in the paper; 2026-12-24).
//
// A verified match with keyframe k says two things: the robot's view is more like K_k's than its
// neighbours', and, by its flow f (px; f = keyframe x - live x, the flow estimator's sign), how far the
// robot's heading is turned from K_k's:
//     delta = -atan(f / fx)                       rad, left positive; fx the camera's focal length, px
// On a straight the taught heading does not change along the route, and delta is the robot's heading
// error, not progress. In a tight turn (a corner taught at walking pace: keyframes 3 to 5 degrees and
// 3 to 8 cm apart) the taught heading changes faster than the taught position, the view is set by the
// heading, and delta says where in the turn the robot is: at the place s where the taught heading,
// relative to K_k's, equals delta,
//     theta(s) - theta(k) = delta                 theta linear in s between keyframes (odometry poses)
// found by walking the taught edges from k in the direction whose turn goes towards delta. It is a
// place only where the stretch from k to s is a turn: every edge walked turns the same way (an edge that
// turns back by more than 0.2 degrees ends the walk), and the stretch's mean curvature |delta| / L (L its taught positional
// travel, m) is at least min_curvature_per_m, so that a heading error of e moves the place by no more
// than e / min_curvature_per_m of travel (0.3 rad/m, the default: 0.17 m for 3 degrees). |delta| above max_offset_rad,
// a segment's end, or 64 edges end the walk with no place.
//
// Why: on the seasonal route's U corner (samples/worlds/michigan_park.yaml, winter) the keyframe at the
// corner's entry kept the most inliers while the robot turned 10 to 20 degrees past it (K41 with 180
// inliers against K44's 163 with the robot at K44's heading: the inlier count ranks the keyframes by
// their views' texture as much as by nearness), and the tracker stayed 3 to 9 keyframes behind for 4 s;
// its flow said -96 px, 10.6 degrees past K41: K43.9.

#include <cstddef>
#include <optional>

#include "ffi/repeat/keyframe_source.hpp"

namespace ffi::repeat {

// delta = -atan(flow_px / fx_px): the robot's heading from the keyframe's (rad, left positive).
double headingOffsetFromFlow(double flow_px, double fx_px);

// A tight turn's edge a -> b (two poses of one segment): it turns by more than 0.2 degrees (less: odometry
// jitter) and by at least min_curvature_per_m per metre of its own length (a turn on the spot: any turn
// above 0.2 degrees). turnEndBeyond's turn edges and cell_by_scale's "not a straight" (keyframe_tracker.hpp).
bool isTightTurnEdge(const TaughtPose& a, const TaughtPose& b, double min_curvature_per_m);

// The fractional keyframe index s near k where the taught heading is K_k's + heading_offset_rad, in a
// turn (see above); none where the stretch is not a turn; k itself for an offset of 0.
std::optional<double> placeByHeading(const KeyframeSource& route, std::size_t k, double heading_offset_rad, double min_curvature_per_m,
                                     double max_offset_rad);

// The end of the turn K_k lies in, when the heading offset points past it (not in the paper; 2026-12-24).
// Walking the taught edges from k in the direction whose turn goes towards delta, a turn edge is a tight
// turn's (isTightTurnEdge); the first edge that is not (a straight's edge, whichever way
// it drifts, or a pause in the turn) ends the turn at keyframe e. Where the edges from k to e turn by
// less than |delta| in all, the robot's heading is not yet (or no longer) any the turn was taught with:
// it is before the turn's start (or past its end), at e or beyond it, away from k. Returns e (the tracker
// then takes the match as one of K_e: its measurement and its cell; the odometry places the robot within
// the cell); none where K_k is not in a turn (e == k), where the heading is met within the turn either
// way (placeByHeading's case; at an inflection too), where both ways turn towards delta, where a turn
// edge turns back, across a segment's or the route's end, for |delta| above max_offset_rad, or beyond 64
// edges. A pause inside a corner ends it there: e is then a keyframe inside the turn, still between the
// winner and the robot's heading.
//
// Why: on campus path 2 (seed 1, defaults) a 90-degree corner was taught as 30 keyframes 2 to 6 cm and
// 3 degrees apart after a 2 m straight edge; 0.67 m before the corner's first keyframe K96 the robot's
// view matched K97 best (it and K96 look alike; K96 was no longer matched), the cell jumped to 0.15 m
// before K96, the taught turn ahead was counted from there and the corner was turned 0.67 m early and
// cut by 0.55 m. K97's flow said the robot was 3.8 degrees less turned than K97 (K96 is 3 degrees less):
// before the turn, at K96 or behind it.
std::optional<std::size_t> turnEndBeyond(const KeyframeSource& route, std::size_t k, double heading_offset_rad, double min_curvature_per_m,
                                         double max_offset_rad);

}  // namespace ffi::repeat
