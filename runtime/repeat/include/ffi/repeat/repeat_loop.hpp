#pragma once
// The repeat runtime (DESIGN.md section 8): per camera frame, features -> keyframe tracking -> flow
// window -> movement probability -> local goal; LiDAR -> obstacle grid -> free trajectory candidates ->
// the best one is commanded. Safety stops (stale camera or LiDAR, lost tracking, no free candidate,
// command timeout) act in the same control cycle and are logged with their reason. One telemetry record
// per frame. In shadow mode everything is computed and logged, nothing is commanded.

#include <atomic>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "ffi/drivers/sensor_interfaces.hpp"
#include "ffi/repeat/repeat_config.hpp"
#include "ffi/repeat/route_keyframes.hpp"
#include "ffi/vision/feature_extractor.hpp"

namespace ffi::repeat {

enum class RepeatStatus {
  Arrived,      // stopped at the last keyframe of the route
  TimedOut,     // max_duration_s passed without arriving
  EndOfStream,  // the camera (a replay) ended
  Interrupted,  // the caller asked to stop
};
const char* toString(RepeatStatus status);

struct RepeatOutcome {
  RepeatStatus status = RepeatStatus::TimedOut;
  int frames = 0;
  double duration_s = 0.0;
  std::size_t final_keyframe = 0;
  int safety_stops = 0;  // control cycles that ended in a safety stop
};

struct RepeatHooks {
  std::function<void(const nlohmann::json&)> telemetry;  // one record per frame
  std::function<void(const std::string&)> log;           // events for people (stops, relocalisation)
};

class RepeatLoop {
 public:
  // `lidar` may be null (no obstacle avoidance, logged once). The references must outlive the loop.
  RepeatLoop(RouteKeyframes& route, vision::FeatureExtractor& extractor, const RepeatConfig& config, drivers::Camera& camera,
             drivers::Lidar* lidar, drivers::Base& base, drivers::Clock& clock, RepeatHooks hooks, bool shadow = false);
  RepeatOutcome run(const std::atomic<bool>* stop_requested = nullptr);

 private:
  void stop(const std::string& reason, nlohmann::json& record);

  RouteKeyframes& route_;
  vision::FeatureExtractor& extractor_;
  RepeatConfig config_;
  drivers::Camera& camera_;
  drivers::Lidar* lidar_;
  drivers::Base& base_;
  drivers::Clock& clock_;
  RepeatHooks hooks_;
  bool shadow_;
  std::string last_stop_reason_;
  int safety_stops_ = 0;
};

}  // namespace ffi::repeat
