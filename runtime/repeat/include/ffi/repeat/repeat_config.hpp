#pragma once
// Every parameter of ffi-repeat in one struct (YAML section `repeat:` plus `vision:`). Each sub-struct
// has one field table (repeat_config.cpp) from which reading, writing, range validation and the rows of
// docs/configuration.md are derived. ffi-repeat validates before anything moves and writes the
// configuration that actually ran (after the robot's geometry was applied) next to the telemetry.

#include <yaml-cpp/yaml.h>

#include <string>

#include "ffi/repeat/detour_planner.hpp"
#include "ffi/repeat/heading_controller.hpp"
#include "ffi/repeat/heading_damper.hpp"
#include "ffi/repeat/keyframe_tracker.hpp"
#include "ffi/repeat/motion_probability.hpp"
#include "ffi/repeat/moving_obstacles.hpp"
#include "ffi/repeat/passing_lane.hpp"
#include "ffi/repeat/passive_safety.hpp"
#include "ffi/repeat/obstacle_grid.hpp"
#include "ffi/repeat/odometry_bridge.hpp"
#include "ffi/repeat/published_behaviour.hpp"
#include "ffi/repeat/safety_supervisor.hpp"
#include "ffi/repeat/stuck_recovery.hpp"
#include "ffi/repeat/trajectory_candidates.hpp"
#include "ffi/vision/vision_config.hpp"

namespace ffi::repeat {

struct EndOfRouteConfig {
  double scale_ratio_reached = 0.995;  // at the last keyframe, arrived when spread(live)/spread(K) >= this
  int confirm_frames = 2;              // ... for this many consecutive frames
};

// How the robot is guided along the route (repeat.method). ffi_vtr is the system; the others are
// baselines for comparison (docs/benchmarks.md), run through the same drivers, local planner and safety.
enum class RepeatMethod {
  FfiVtr,          // keyframe tracking by matching, feature flow, movement probability (the paper, DESIGN.md)
  OdometryReplay,  // no vision: pure pursuit of the taught odometry path on wheel odometry (odometry_replay.hpp)
  Bearnav,         // Bearnav-style: the keyframe by odometry distance, the heading corrected by its flow (odometry_replay.hpp)
  Published,       // the authors' published behaviour: a decision per 40 frames, K_g and K_g+3, a dead band (published_behaviour.hpp)
};
const char* toString(RepeatMethod method);

struct RepeatConfig {
  RepeatMethod method = RepeatMethod::FfiVtr;
  TrackingConfig tracking;
  MotionProbabilityConfig probability;
  ObstacleGridConfig grid;
  MovingObstacleConfig moving;
  PassiveSafetyConfig passive;
  CandidateConfig candidates;
  SteeringConfig steering;
  HeadingDamperConfig damping;
  DetourConfig detour;
  PassingConfig passing;
  RecoveryConfig recovery;
  OdometryBridgeConfig bridge;
  PublishedBehaviourConfig published;  // repeat.method: published only
  SafetyConfig safety;
  EndOfRouteConfig end;
  vision::VisionConfig vision;
  double max_duration_s = 600.0;  // give up after this long (route not completed)
};

// Reads `repeat:` and `vision:` and validates the result (the keys not in the file keep their
// defaults); unknown keys, wrong types and values outside their range throw config::ConfigError naming
// the key. The repeat loop validates again after the robot's geometry is applied.
RepeatConfig repeatConfigFromYaml(const YAML::Node& root, const std::string& source);
YAML::Node toYaml(const RepeatConfig& config);
// Every value within its documented range, and the few rules between values (slow_speed <= speed, ...).
// Throws config::ConfigError naming the key, the value and the range.
void validate(const RepeatConfig& config);
// The `repeat.*` rows of docs/configuration.md (| key | default | unit | range | meaning |).
std::string repeatConfigMarkdown();

}  // namespace ffi::repeat
