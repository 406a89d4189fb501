#pragma once
// A bounded detour round an obstacle that was not there when the route was taught. Normally the robot
// only takes candidates within candidates.max_goal_deviation_deg of the goal direction and waits when
// none is free: a detour that turns the camera far from the route loses the keyframes. When the way
// towards the route has stayed blocked for wait_s (a person who steps aside has had the time to) while
// tracking is confident, the detour planner widens the allowed deviation to max_deviation_deg, keeps the
// robot within max_lateral_m of the route (sideways, by odometry from where the detour began), biases the
// goal back towards the route by return_gain_deg_per_m per metre of offset, and ends the detour once the
// robot went round (further than done_lateral_m from the route) and is back within done_lateral_m with
// the way towards the route free. Tracking that stops being
// confident suspends the widened deviation (the robot waits again).
//
// Pure: odometry, tracking confidence and the candidate situation in; the deviation and goal to plan
// with out.

#include <optional>

#include "ffi/messages/pose.hpp"

namespace ffi::repeat {

struct DetourConfig {
  bool enabled = false;                 // opt-in: see docs/telemetry.md for where it fails
  double wait_s = 5.0;                  // blocked towards the route this long before a detour starts
  double max_deviation_deg = 70.0;      // allowed deviation from the goal while detouring
  double max_lateral_m = 1.5;           // never further than this from the route, sideways
  int min_inliers = 40;                 // the tracked keyframe's inliers for tracking to count as confident
  double return_gain_deg_per_m = 40.0;  // goal bias back towards the route per metre of offset
  double done_lateral_m = 0.2;          // back within this, and the way is free: the detour is over
  double max_speed = 0.2;               // m/s while detouring
};

struct DetourInputs {
  double t_s = 0.0;                      // robot clock
  std::optional<msg::Pose2D> odometry;    // the newest odometry pose (none: no detour can be measured)
  bool confident = false;                // tracking state Tracking with at least min_inliers
  bool blocked_towards_route = false;    // no usable candidate at the normal deviation
  bool free_towards_route = false;       // a usable candidate at the normal deviation exists
};

struct DetourPlan {
  bool active = false;                   // plan with the widened deviation
  double goal_bias_deg = 0.0;            // add to the goal direction (back towards the route)
  double max_deviation_deg = 0.0;        // allowed deviation (the normal one when not active)
  double lateral_m = 0.0;                // sideways offset from the route (left positive)
  double heading_offset_rad = 0.0;       // robot heading minus the route's heading
  bool started = false, ended = false;   // this cycle
};

class DetourPlanner {
 public:
  DetourPlanner(DetourConfig config, double normal_deviation_deg) : config_(config), normal_deg_(normal_deviation_deg) {}
  DetourPlan update(const DetourInputs& in);
  // Whether a candidate ending at (x, y) in the robot frame stays within max_lateral_m of the route, or
  // at least gets closer to it.
  bool withinCorridor(const DetourPlan& plan, double x, double y) const;
  bool active() const { return route_origin_.has_value(); }

 private:
  DetourConfig config_;
  double normal_deg_;
  std::optional<double> blocked_since_;
  std::optional<msg::Pose2D> route_origin_;  // pose where the detour began; its heading is the route's
  double peak_lateral_m_ = 0.0;             // furthest from the route during this detour
};

}  // namespace ffi::repeat
