#pragma once
// The odometry-replay method (`repeat.method: odometry_replay`; issue 12's baseline 3, not ffi-vtr): what
// metric teach-and-repeat degrades to when its localisation fails. No image is looked at: the robot
// follows the taught odometry path with pure pursuit on its own wheel odometry from the route's first
// keyframe to its last (odometry_bridge.hpp's geometry, anchored at the start with no distance limit),
// at the taught speed (map odometry over capture times, times taught_speed_gain, within
// [slow_speed, max_speed]) braked before corners and the end as ffi-vtr brakes (guidance.hpp), and
// "arrives" where its odometry says the last keyframe is. Obstacle avoidance and the safety rules are the
// loop's own, unchanged. Odometry drifts (scale error, heading drift, slip), so the end-point error grows
// with the route's length: that is the point of the baseline.
//
// The Bearnav-style baseline (`repeat.method: bearnav`, after Krajnik et al.'s Bearnav: the position
// along the route by odometry distance, the heading from the image) takes its keyframe and speed from
// the same odometry follower, matches the live image with that keyframe and the next only (no tracking
// by matching, no search), and steers by their flow as ffi-vtr's proportional steering does (with the
// taught turn fed forward); where the images do not match it drives on with no correction, and it
// arrives where its odometry says the last keyframe is.

#include <cstddef>
#include <optional>

#include "ffi/messages/pose.hpp"
#include "ffi/repeat/keyframe_source.hpp"
#include "ffi/repeat/odometry_bridge.hpp"
#include "ffi/repeat/trajectory_candidates.hpp"

namespace ffi::repeat {

struct ReplayGuidance {
  BridgeGuidance path;         // goal direction, along-route position, distance to the end, arrival
  std::size_t keyframe = 0;    // the keyframe at the odometry's along-route position (rounded)
  double wanted_speed = 0.0;   // m/s
};

class OdometryReplay {
 public:
  // `lookahead_m` and `end_tolerance_m` as the bridge's (repeat.bridge.*); the speeds from `candidates`.
  OdometryReplay(const CandidateConfig& candidates, double lookahead_m, double end_tolerance_m);
  // Throws std::invalid_argument for a route of more than one segment (each has its own odometry frame:
  // nothing without vision joins them).
  static void checkRoute(const KeyframeSource& route);
  // The first odometry sample anchors the route's first keyframe; empty without odometry.
  std::optional<ReplayGuidance> guide(const KeyframeSource& route, const std::optional<msg::Pose2D>& odometry);

 private:
  CandidateConfig candidates_;
  OdometryBridge follower_;
};

}  // namespace ffi::repeat
