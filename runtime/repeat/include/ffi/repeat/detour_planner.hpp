#pragma once
// A bounded detour round an obstacle that was not there when the route was taught. Normally the robot
// only takes candidates within candidates.max_goal_deviation_deg of the goal direction and waits when
// none is free: a detour that turns the camera far from the route loses the keyframes. When the way
// towards the route has stayed blocked for wait_s (a person who steps aside has had the time to) and
// tracking is confident, or was within the last confident_within_m of odometry travel and is not lost (an
// obstacle the robot stopped close to fills the camera's view: the keyframes then match poorly, but where
// the robot is along the route is known from the last confident frame and the short odometry since), the
// detour planner steers in the route's frame, measured by odometry from where
// the detour began (the camera's goal direction means little while it looks past an obstacle):
// candidates may end up to max_deviation_deg from the route's direction (not from a goal that swings
// with the offset, which would let the heading run away) and must keep the robot within max_lateral_m of
// the route; detour_motion.hpp picks the lane parallel to the route to drive in and the motion. The detour ends once the robot went round (further than done_lateral_m from
// the route) and is back within done_lateral_m with the way towards the route free. A lost tracker
// suspends it (the safety rules stop the robot until tracking finds the route again), unless the
// odometry bridge carries the robot (odometry_bridge.hpp: at most bridge.max_distance_m from the last
// confident match); a lost tracker never starts one. While a detour is under way the tracker takes a
// place found by search only when consecutive frames confirm it (keyframe_tracker.hpp).
//
// Pure: odometry, tracking confidence and the candidate situation in; the deviation and goal to plan
// with out.

#include <optional>

#include "ffi/messages/pose.hpp"

namespace ffi::repeat {

struct DetourConfig {
  bool enabled = false;                 // opt-in: see docs/telemetry.md for where it fails
  double wait_s = 5.0;                  // blocked towards the route this long before a detour starts
  double max_deviation_deg = 70.0;      // candidates end at most this far from the route's direction
  double max_lateral_m = 1.5;           // never further than this from the route, sideways
  int min_inliers = 40;                 // the tracked keyframe's inliers for tracking to count as confident
  double confident_within_m = 2.0;      // m of odometry travel since the last confident frame that still count as confident to start
  double done_lateral_m = 0.2;          // back within this, and the way is free: the detour is over
  double max_speed = 0.2;               // m/s while detouring
  double lane_clear_m = 1.5;            // a lane parallel to the route counts as free when free this far ahead
  double lane_aim_m = 1.0;              // the goal: the point this far ahead in the lane
  double backoff_step_m = 0.5;          // a back-off, once begun, goes this far before the robot tries again
  double max_backoff_m = 1.5;           // too close to go round: back off at most this far behind where it began (0: never)
};

struct DetourInputs {
  double t_s = 0.0;                      // robot clock
  std::optional<msg::Pose2D> odometry;    // the newest odometry pose (none: no detour can be measured)
  bool confident = false;                // tracking state Tracking with at least min_inliers (to start)
  bool lost = false;                     // the tracker is lost (never starts a detour; suspends one under way unless bridged)
  bool bridged = false;                  // the odometry bridge carries the robot (a lost tracker does not suspend the detour)
  bool blocked_towards_route = false;    // no usable candidate at the normal deviation
  bool free_towards_route = false;       // a usable candidate at the normal deviation exists
  bool route_clear = false;              // the detour's lane last cycle was the route itself (free ahead)
};

struct DetourPlan {
  bool active = false;                   // plan with goal_deg and the detour's window
  double route_direction_deg = 0.0;      // robot frame: the route's direction (from odometry)
  double max_deviation_deg = 0.0;        // allowed deviation (the normal one when not active)
  double lateral_m = 0.0;                // sideways offset from the route (left positive)
  double forward_m = 0.0;                // along the route since the detour began (negative: backed off)
  int side = 0;                          // the side it goes round on: +1 left, -1 right, 0 not chosen yet
  bool backing_off = false;              // a back-off under way: go on until backoff_step_m further back
  double heading_offset_rad = 0.0;       // robot heading minus the route's heading
  bool started = false, ended = false;   // this cycle
};

class DetourPlanner {
 public:
  DetourPlanner(DetourConfig config, double normal_deviation_deg) : config_(config), normal_deg_(normal_deviation_deg) {}
  DetourPlan update(const DetourInputs& in);
  // Whether a candidate ending at (x, y) in the robot frame, in direction end_direction_deg, stays within
  // max_lateral_m of the route (or at least gets closer to it) and ends within max_deviation_deg of the
  // route's direction.
  bool allows(const DetourPlan& plan, double x, double y, double end_direction_deg) const;
  // The corridor part of allows: within max_lateral_m of the route, or getting closer to it.
  bool withinCorridor(const DetourPlan& plan, double x, double y) const;
  bool active() const { return route_origin_.has_value(); }
  // The first motion that goes round on one side chooses it for the rest of the detour (no dithering).
  void chooseSide(int side) {
    if (side_ == 0 && route_origin_) side_ = side;
  }
  // A back-off, once begun, goes on for backoff_step_m (forward_m: where it began); stopBackOff ends it
  // early (the way behind is no longer free).
  void startBackOff(double forward_m) {
    if (!backoff_to_m_ && route_origin_) backoff_to_m_ = forward_m - config_.backoff_step_m;
  }
  void stopBackOff() { backoff_to_m_.reset(); }

 private:
  DetourConfig config_;
  double normal_deg_;
  std::optional<double> blocked_since_;
  std::optional<msg::Pose2D> route_origin_;  // pose where the detour began; its heading is the route's
  std::optional<msg::Pose2D> last_confident_;  // odometry at the last confident cycle
  double peak_lateral_m_ = 0.0;             // furthest from the route during this detour
  int side_ = 0;
  std::optional<double> backoff_to_m_;
};

}  // namespace ffi::repeat
