#pragma once
// Every parameter of ffi-repeat in one struct (YAML section `repeat:` plus `vision:`); the effective
// configuration is written next to the telemetry. docs/configuration.md lists every key.

#include <yaml-cpp/yaml.h>

#include <string>

#include "ffi/repeat/keyframe_tracker.hpp"
#include "ffi/repeat/motion_probability.hpp"
#include "ffi/repeat/obstacle_grid.hpp"
#include "ffi/repeat/trajectory_candidates.hpp"
#include "ffi/vision/vision_config.hpp"

namespace ffi::repeat {

struct SafetyConfig {
  double camera_timeout_s = 0.15;   // no camera frame for this long: stop (the camera stopped)
  double lidar_timeout_s = 0.5;     // no LiDAR scan for this long: stop
  double command_timeout_s = 0.5;   // the loop has not commanded the base for this long: stop
};

struct EndOfRouteConfig {
  double scale_ratio_reached = 0.995;  // at the last keyframe, arrived when spread(live)/spread(K) >= this
  int confirm_frames = 2;              // ... for this many consecutive frames
};

struct RepeatConfig {
  TrackingConfig tracking;
  MotionProbabilityConfig probability;
  ObstacleGridConfig grid;
  CandidateConfig candidates;
  SafetyConfig safety;
  EndOfRouteConfig end;
  vision::VisionConfig vision;
  double max_duration_s = 600.0;  // give up after this long (route not completed)
};

RepeatConfig repeatConfigFromYaml(const YAML::Node& root, const std::string& source);  // throws config::ConfigError
YAML::Node toYaml(const RepeatConfig& config);

}  // namespace ffi::repeat
