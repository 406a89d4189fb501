#pragma once
// The odometry bridge (not in the paper; what metric teach-and-repeat systems such as VT&R3 do when
// localisation drops out): where the live images stop matching the keyframes (tracking searching or
// lost) shortly after a confident match, the robot drives on along the taught odometry path for at most
// max_distance_m of its own odometry, instead of stopping where, for example, winter snow leaves the
// last keyframes of a summer route nothing to match. Obstacle avoidance and every other safety rule
// stay on; a match found again ends the bridge; past max_distance_m the robot stops as lost.
//
// The geometry, in the taught odometry frame of the anchor's segment:
//   anchor: at the last confident match the robot is taken to be at the taught pose A = pose(s_a) (s_a
//           the tracker's cell position, interpolated between keyframes: the odometry within the matched
//           keyframe's cell; the filtered position, which each match pulls towards the keyframe's
//           index, anchored the winter repeat's last 3.3 m a keyframe behind the robot in 2 of 6 runs,
//           0.39 m past the end, 0.26 m mean against 0.16 m, docs/telemetry.md), its odometry then P_a;
//   now:    the robot's estimate E = A (+) (P_a^-1 (+) P_now) (the odometry move since, composed on A);
//   along:  E projected on the taught polyline from the anchor on: the along-route distance a(E), never
//           more than 1 m behind the last projection (a route that passes one place twice is not
//           projected back onto its earlier pass) nor beyond what the odometry could have covered;
//   goal:   the taught point lookahead_m further along (pure pursuit), as a direction in E's frame;
//   end:    the route's last keyframe is in this segment and a(E) >= its along-route distance minus
//           end_tolerance_m: arrived by odometry (reported as such).
// The bridge never crosses a junction between segments (another odometry frame): it ends there.

#include <cstddef>
#include <optional>

#include "ffi/messages/pose.hpp"
#include "ffi/repeat/keyframe_source.hpp"

namespace ffi::repeat {

struct OdometryBridgeConfig {
  bool enabled = true;            // false: searching or lost means stop (the paper; no dead reckoning)
  double max_distance_m = 5.0;    // m: odometry path length since the last confident match, at most
  double max_speed = 0.3;         // m/s: speed cap while bridging
  double lookahead_m = 0.6;       // m: pure-pursuit target this far along the taught path
  // A match this good (with the tracked keyframe, tracking) anchors the bridge: more than the tracker's
  // 30, because the weak last matches before the images stop matching place the robot late (with the other
  // core busy, anchored at 30 the winter repeat ended 0.45 to 0.95 m off, at 80 0.17 to 0.39 m; idle at 80,
  // 0.31 to 0.41 m; docs/telemetry.md).
  int min_inliers = 80;
  int min_features = 100;         // fewer live features (a covered or black camera): no bridge
  double end_tolerance_m = 0.05;  // m: projected this close to the last keyframe counts as there
  double max_odometry_age_s = 0.5;  // s: no odometry sample for this long (the base stopped reporting): no bridge
};

struct BridgeGuidance {
  double goal_deg = 0.0;             // left positive, in the robot's frame
  double travelled_m = 0.0;          // odometry path length since the anchor
  double along_m = 0.0;              // projected along-route distance from the anchor
  double to_end_m = 0.0;             // along-route distance still to the segment's last keyframe (the route's, or a junction)
  bool at_end = false;               // reached the route's last keyframe by odometry
  std::size_t anchor_keyframe = 0;   // where the last confident match was
  double position = 0.0;             // the projection as an along-route position (keyframes, fractional)
};

class OdometryBridge {
 public:
  explicit OdometryBridge(OdometryBridgeConfig config = {}) : config_(config) {}

  // A confident match: the robot is at along-route position `position` (keyframes, fractional) with
  // odometry `odometry`. Replaces the anchor and resets the distance.
  void anchor(const KeyframeSource& route, double position, const msg::Pose2D& odometry);
  // No confident match this frame: the bridge's guidance from odometry, or nothing (disabled, never
  // anchored, max_distance_m used up, a junction reached, no odometry).
  std::optional<BridgeGuidance> guide(const KeyframeSource& route, const std::optional<msg::Pose2D>& odometry);
  bool anchored() const { return anchor_.has_value(); }

 private:
  struct Anchor {
    TaughtPose taught;          // A, interpolated at the anchor position
    std::size_t keyframe = 0;   // floor of the anchor position
    double fraction = 0.0;      // position - keyframe
    msg::Pose2D odometry;       // P_a
  };
  OdometryBridgeConfig config_;
  std::optional<Anchor> anchor_;
  std::optional<msg::Pose2D> last_odometry_;
  double travelled_m_ = 0.0;
  double last_along_m_ = 0.0;
};

// The taught pose at fractional along-route position `position` (keyframes): interpolated between
// keyframe floor(position) and the next when both are in one segment (heading along the shorter way).
TaughtPose taughtPoseAt(const KeyframeSource& route, double position);

}  // namespace ffi::repeat
