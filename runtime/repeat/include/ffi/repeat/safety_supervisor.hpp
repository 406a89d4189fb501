#pragma once
// The safety rules of the repeat loop in one pure function: it takes what the control cycle knows about
// its sensors, its tracking and its trajectory candidates, and says drive or stop, and why. Nothing
// else in the loop decides to stop, so a table-driven test covers every rule and their priority.
//
// Priority (the first that applies wins): fault > paused > camera stale > no first scan > LiDAR stale >
// scan invalid > tracking lost (unless the odometry bridge drives on) > no passage (detouring) > blocked > no candidate towards the route.

#include <limits>
#include <optional>
#include <string>

#include "ffi/repeat/keyframe_tracker.hpp"

namespace ffi::repeat {

struct SafetyConfig {
  double camera_timeout_s = 0.15;     // no camera frame for this long: stop (the camera stopped)
  double lidar_timeout_s = 0.5;       // no LiDAR scan for this long: stop
  double command_timeout_s = 0.5;     // base watchdog: no command for this long stops the base (its own thread)
  double min_valid_fraction = 0.5;    // a scan with fewer valid beams (hit or no return in range) is "unknown"
  bool use_lidar = true;              // false: no obstacle avoidance at all (explicit, logged, speed-capped)
  double no_lidar_max_speed = 0.2;    // m/s, the speed cap without a LiDAR
  double searching_max_speed = 0.1;   // m/s, the speed cap while tracking searches (not yet lost)
};

enum class StopReason {
  None,                     // drive
  Fault,                    // an exception inside the cycle (damaged keyframe, vision error, driver error)
  Paused,                   // an operator asked to pause
  CameraStale,              // no camera frame within camera_timeout_s
  NoFirstScan,              // a LiDAR is configured but no scan has arrived yet
  LidarStale,               // the newest scan is older than lidar_timeout_s
  ScanInvalid,              // the newest scan has too few valid returns: the surroundings are unknown
  TrackingLost,             // no keyframe near the tracked position matches
  NoPassage,                // detouring, and no free way round within detour.max_lateral_m of the route
  Blocked,                  // no trajectory candidate is free of obstacles
  NoCandidateTowardsRoute,  // free candidates exist, but all turn too far from the route
  PersonNear,               // someone who has walked is within reach: at rest until they move on (passive_safety.hpp)
};
// The enum's name as written in telemetry: "camera_stale", "tracking_lost", ...
const char* toString(StopReason reason);
std::optional<StopReason> stopReasonFromString(const std::string& name);
inline constexpr StopReason kAllStopReasons[] = {
    StopReason::None,         StopReason::Fault,      StopReason::Paused,       StopReason::CameraStale,
    StopReason::NoFirstScan,  StopReason::LidarStale, StopReason::ScanInvalid,  StopReason::TrackingLost,
    StopReason::NoPassage,    StopReason::Blocked,    StopReason::NoCandidateTowardsRoute, StopReason::PersonNear};

struct SafetyInputs {
  std::optional<std::string> fault;        // what went wrong this cycle, if anything
  bool paused = false;
  double camera_age_s = 0.0;               // since the newest camera frame
  bool lidar_configured = true;
  std::optional<double> scan_age_s;        // since the newest scan; empty: none arrived yet
  double scan_valid_fraction = 1.0;        // of the newest scan
  TrackingState tracking = TrackingState::Tracking;
  int free_candidates = 0, usable_candidates = 0;
  bool have_candidate = false;             // the planner chose one
  bool detouring = false;                  // the detour planner widened the allowed deviation
  bool bridging = false;                   // tracking lost, the odometry bridge drives on within its distance (odometry_bridge.hpp)
  std::optional<double> person_speed_limit;  // m/s, passive safety near someone who has walked (passive_safety.hpp); none: no one ahead who has walked, or off
  double slowest_speed = 0.1;              // m/s, the slowest candidate set (a limit below it stops the robot)
};

struct SafetyDecision {
  bool drive = false;
  StopReason reason = StopReason::None;
  std::string detail;  // for people: what was measured against which limit
};

SafetyDecision superviseCycle(const SafetyInputs& inputs, const SafetyConfig& config);

// The speed cap the rules impose before planning (m/s; infinity: none): no LiDAR, searching.
double safetySpeedLimit(bool lidar_configured, TrackingState tracking, const SafetyConfig& config);

}  // namespace ffi::repeat
