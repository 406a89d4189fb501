#pragma once
// Guidance stage of the repeat loop (DESIGN.md section 8, steps 3-4): the flow window of the tracking
// result -> movement probability -> goal direction, and the speed wanted: from slow_speed (turning or
// unsure) to the fast speed (confident of going straight) with p(straight),
//   v = slow + (fast - slow) * min(1, p_straight / full_speed_p_straight),
// (full_speed_p_straight 1: linear in p_straight; the default exp(-1/2): full speed while the flows are
// within one sigma of straight ahead),
// where fast is the taught speed at the tracked keyframe times taught_speed_gain, within
// [slow_speed, max_speed] (follow_taught_speed; `speed` where the map has no usable capture times or
// following is off); and slow_speed where the taught odometry shows a corner, or the route's end, within
// corner_lookahead_m (slow down before a corner, not in it; stop at the end without overshooting).
// With corner_decel > 0 (not in the paper; the default 0.3) the slow-down is a braking profile instead: at taught
// distance d from the corner (the first keyframe turned by more than corner_turn_deg from the tracked
// one) or from the route's end, at most sqrt(slow_speed^2 + 2 corner_decel d), looking ahead at least
// as far as braking from the fast speed takes, (fast^2 - slow^2) / (2 corner_decel).
// With turn_feedforward (not in the paper) the goal direction also gets the taught route's own turn
// ahead of the cell position (TrackingResult::cell_position, between keyframes; not the tracked keyframe,
// which on a straight taught with a keyframe every 2 m is up to 1 m ahead of the robot, so the turn began
// 1 m early), signedTurnAheadDeg(turn_feedforward_lookahead_m), the sum clamped to +-90 degrees: the
// flow steers towards the next keyframe, the feed-forward towards where the teach was heading a little
// further on.

#include <optional>

#include "ffi/repeat/keyframe_source.hpp"
#include "ffi/repeat/keyframe_tracker.hpp"
#include "ffi/repeat/motion_probability.hpp"
#include "ffi/repeat/trajectory_candidates.hpp"

namespace ffi::repeat {

struct GuidanceResult {
  MotionDecision decision;
  double goal_deg = 0.0;           // left positive
  double wanted_speed = 0.0;       // m/s
  double confident_speed = 0.0;    // m/s: the wanted speed at full confidence (p(straight) aside), corners and the end braked for
  double upcoming_turn_deg = 0.0;  // largest taught heading change within the look-ahead
  double feedforward_deg = 0.0;    // taught turn added to the goal (turn_feedforward), left positive
  std::optional<double> taught_speed;  // m/s at the tracked keyframe
  // The teach turned on the spot here (taught speed below half slow_speed, the taught turn ahead more
  // than turn_in_place_min_goal_deg, turn_in_place on): the repeat turns on the spot too, towards
  // feedforward_deg plus the flow's heading error. Driving on at slow_speed instead, the robot left a
  // route that starts with a 90 degree turn on the spot by 1.7 m: the curvature feed-forward is zero at
  // zero taught distance, and the tracker (which counts a turn on such edges) never advanced.
  bool turn_on_spot = false;
};

GuidanceResult guide(const TrackingResult& tracking, int image_width_px, const KeyframeSource& route,
                     const MotionProbabilityConfig& probability, const CandidateConfig& candidates);

// The wanted speed `wanted` limited before a corner and the route's end seen from keyframe `from`: the
// braking profile (corner_decel > 0; `fast` sets how far it looks) or slow_speed within
// corner_lookahead_m (corner_decel 0, the paper's slow-down).
double cornerAndEndLimitedSpeed(const KeyframeSource& route, std::size_t from, double wanted, double fast, const CandidateConfig& c);

// The taught odometry distance from keyframe `from` to the route's last keyframe, counted up to `up_to_m`
// (a junction between segments counts 0.3 m).
double distanceToRouteEnd(const KeyframeSource& route, std::size_t from, double up_to_m);

// How fast the teach drove around keyframe `at` (m/s): the odometry distance over the capture-time span of
// the keyframes within `window` of it in its segment; empty where that span is not positive (no stamps).
std::optional<double> taughtSpeed(const KeyframeSource& route, std::size_t at, int window = 2);

// The goal direction when the command acts (not in the paper): the flows were measured in an image
// `latency_s` old (the robot clock now minus its capture stamp: its age plus the computation so far,
// charged time in the simulator), and the robot has been
// turning at `turn_rate` (rad/s, the last command) since, so the goal has moved by that much the other
// way. Without this, at 4 decisions/s the heading oscillated ever wider (+-45 degree goals) and left the
// office route.
double latencyCompensatedGoalDeg(double goal_deg, double turn_rate, double latency_s);

// The largest heading change of the taught route within `lookahead_m` after keyframe `from` (degrees);
// stops at a segment boundary (another odometry frame).
double upcomingTurnDeg(const KeyframeSource& route, std::size_t from, double lookahead_m);

// The taught odometry distance from keyframe `from` to the first keyframe after it whose heading differs
// from its own by more than `turn_deg`, if there is one within `up_to_m` (same segment).
std::optional<double> distanceToCorner(const KeyframeSource& route, std::size_t from, double up_to_m, double turn_deg);

// The taught route's turn over the `lookahead_m` metres (odometry distance) after keyframe `from`: the
// sum of the wrapped heading steps between consecutive keyframes (degrees, left positive; a U-turn on the
// spot is about +-180 its own way, not wrapped to the other side), of the edge that reaches past the
// look-ahead only the part up to it (the heading taken as turning evenly along an edge): divided by
// lookahead_m it is the taught curvature there. (Counting only whole edges, it came out up to a fifth low
// in a corner taught with a keyframe every 6 cm, and the repeat drove the corner wide.) Keyframes of a
// turn on the spot add no distance, so all of them count. Stops at a segment boundary; 0 at the route's end.
double upcomingSignedTurnDeg(const KeyframeSource& route, std::size_t from, double lookahead_m);

// The same from a position between keyframes (keyframes, as TrackingResult::cell_position: i + f is the
// fraction f of the way from keyframe i to i + 1): of the first edge only the part ahead, 1 - f of its
// length and of its turn, counts. At a whole number it is upcomingSignedTurnDeg; outside the route it is
// clamped to it; not finite: 0.
double signedTurnAheadDeg(const KeyframeSource& route, double position, double lookahead_m);

// The taught heading change from one position between keyframes to another (keyframes, as
// TrackingResult::cell_position), the heading taken as turning evenly along each edge: the wrapped
// heading steps of the edges between them, of a partly covered edge its part (degrees, left positive;
// negative when `to` is behind `from`). An edge across a segment boundary counts nothing; positions are
// clamped to the route; not finite: 0.
double taughtTurnBetweenDeg(const KeyframeSource& route, double from, double to);

}  // namespace ffi::repeat
