#include "ffi/repeat/safety_supervisor.hpp"

#include <algorithm>
#include <cstdio>

namespace ffi::repeat {

namespace {

std::string fixed(double value, const char* format = "%.2f") {
  char text[32];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

SafetyDecision stop(StopReason reason, std::string detail) { return {false, reason, std::move(detail)}; }

}  // namespace

const char* toString(StopReason reason) {
  switch (reason) {
    case StopReason::None: return "none";
    case StopReason::Fault: return "fault";
    case StopReason::Paused: return "paused";
    case StopReason::CameraStale: return "camera_stale";
    case StopReason::NoFirstScan: return "no_first_scan";
    case StopReason::LidarStale: return "lidar_stale";
    case StopReason::ScanInvalid: return "scan_invalid";
    case StopReason::TrackingLost: return "tracking_lost";
    case StopReason::NoPassage: return "no_passage";
    case StopReason::Blocked: return "blocked";
    case StopReason::NoCandidateTowardsRoute: return "no_candidate_towards_route";
    case StopReason::PersonNear: return "person_near";
  }
  return "?";
}

std::optional<StopReason> stopReasonFromString(const std::string& name) {
  for (StopReason r : kAllStopReasons) {
    if (name == toString(r)) return r;
  }
  return std::nullopt;
}

SafetyDecision superviseCycle(const SafetyInputs& in, const SafetyConfig& c) {
  if (in.fault) return stop(StopReason::Fault, "fault: " + *in.fault);
  if (in.paused) return stop(StopReason::Paused, "paused by the operator");
  if (!(in.camera_age_s <= c.camera_timeout_s)) {
    return stop(StopReason::CameraStale, "no camera frame for " + fixed(in.camera_age_s * 1000.0, "%.0f") + " ms (limit " +
                                             fixed(c.camera_timeout_s * 1000.0, "%.0f") + " ms)");
  }
  if (in.lidar_configured) {
    if (!in.scan_age_s) return stop(StopReason::NoFirstScan, "no LiDAR scan has arrived yet: no motion without obstacle information");
    if (!(*in.scan_age_s <= c.lidar_timeout_s)) {
      return stop(StopReason::LidarStale, "no LiDAR scan for " + fixed(*in.scan_age_s * 1000.0, "%.0f") + " ms (limit " +
                                              fixed(c.lidar_timeout_s * 1000.0, "%.0f") + " ms)");
    }
    if (!(in.scan_valid_fraction >= c.min_valid_fraction)) {
      return stop(StopReason::ScanInvalid, "only " + fixed(in.scan_valid_fraction * 100.0, "%.0f") + " % of the scan's beams are valid (need " +
                                               fixed(c.min_valid_fraction * 100.0, "%.0f") + " %): surroundings unknown");
    }
  }
  if (in.tracking == TrackingState::Lost && !in.bridging) return stop(StopReason::TrackingLost, "no keyframe near the tracked position matches; searching");
  if (!in.have_candidate && in.detouring) {
    return stop(StopReason::NoPassage, "no free way round the obstacle within the detour corridor (" + std::to_string(in.free_candidates) +
                                           " free candidates, none inside it): the passage is too narrow; waiting");
  }
  if (!in.have_candidate && in.free_candidates == 0) return stop(StopReason::Blocked, "no trajectory candidate is free of obstacles");
  if (!in.have_candidate && in.person_speed_limit && *in.person_speed_limit < in.slowest_speed) {
    return stop(StopReason::PersonNear, "someone who has walked is within reach: the speed from which the robot stops before they could reach it is " +
                                            fixed(*in.person_speed_limit, "%.2f") + " m/s, below the slowest candidate (" + fixed(in.slowest_speed, "%.2f") +
                                            " m/s); at rest until they move on");
  }
  if (!in.have_candidate) {
    return stop(StopReason::NoCandidateTowardsRoute, std::to_string(in.free_candidates) +
                                                         " free candidates, none towards the route (they would turn the camera away); waiting");
  }
  return {true, StopReason::None, ""};
}

double safetySpeedLimit(bool lidar_configured, TrackingState tracking, const SafetyConfig& c) {
  double limit = std::numeric_limits<double>::infinity();
  if (!lidar_configured) limit = std::min(limit, c.no_lidar_max_speed);
  if (tracking == TrackingState::Searching) limit = std::min(limit, c.searching_max_speed);
  return limit;
}

}  // namespace ffi::repeat
