#pragma once
// The repeat runtime (DESIGN.md section 8). run() is a short loop: wait for the newest camera frame, then
// step(). step() composes the stages, each its own tested piece:
//   localisation (features + keyframe tracking with the odometry motion model)
//   guidance     (flow window -> movement probability -> goal direction, wanted speed, corners)
//   planning     (LiDAR -> obstacle grid, plus the moving objects tracked across scans and predicted
//                 over the horizon, moving_obstacles.hpp; near someone who has walked, no faster than
//                 the robot can be at rest before they could reach it, passive_safety.hpp -> trajectory candidates under the acceleration
//                 limits; moving out of a moving object's way, moving_evasion.hpp; into a lane beside the taught path past a
//                 standing obstacle, passing_lane.hpp; a bounded detour round an obstacle that stays in the way, detour_planner.hpp; turning
//                 on the spot, turn_in_place.hpp; backing off when stuck, stuck_recovery.hpp)
//   bridge       (images stop matching shortly after a confident match: drive on along the taught
//                 odometry for a bounded distance, odometry_bridge.hpp)
//   arrival      (last keyframe reached and confirmed; or reached by the bridge's odometry)
// and hands what it learnt to the SafetySupervisor, which alone decides drive or stop. Any exception in a
// stage is a fault: the base is stopped, the record says why, and run() ends with RepeatStatus::Fault.
// In shadow mode everything is computed and recorded, nothing is commanded.
//
// The baselines for comparison (repeat.method; docs/benchmarks.md) replace localisation and guidance and
// keep the rest: odometry_replay and bearnav (odometry_replay.hpp) take the route position from odometry,
// odometry_replay steering by pure pursuit of the taught odometry path (no image), bearnav by the flow
// against the keyframe at that position, both arriving by odometry and never starting a detour (they
// have no confident match); published (published_behaviour.hpp) keeps ffi-vtr's tracker but decides
// once per decision_every_frames frames with a dead band, and does not turn on the spot as taught.
// The grid, the candidates, the stuck recovery and the SafetySupervisor are the same for every method.

#include <atomic>
#include <functional>
#include <optional>
#include <string>

#include "ffi/drivers/sensor_interfaces.hpp"
#include "ffi/repeat/arrival_detector.hpp"
#include "ffi/repeat/cycle_record.hpp"
#include "ffi/repeat/detour_planner.hpp"
#include "ffi/repeat/heading_damper.hpp"
#include "ffi/repeat/keyframe_source.hpp"
#include "ffi/repeat/localisation.hpp"
#include "ffi/repeat/moving_obstacles.hpp"
#include "ffi/repeat/odometry_bridge.hpp"
#include "ffi/repeat/odometry_replay.hpp"
#include "ffi/repeat/passing_lane.hpp"
#include "ffi/repeat/published_behaviour.hpp"
#include "ffi/repeat/repeat_config.hpp"
#include "ffi/repeat/stuck_recovery.hpp"
#include "ffi/vision/feature_extractor.hpp"

namespace ffi::repeat {

struct GuidanceResult;  // guidance.hpp

enum class RepeatStatus {
  Arrived,      // stopped at the last keyframe of the route
  TimedOut,     // max_duration_s passed without arriving
  EndOfStream,  // the camera (a replay) ended
  Interrupted,  // the caller asked to stop
  Fault,        // a stage failed; the base was stopped (RepeatOutcome::fault says why)
};
const char* toString(RepeatStatus status);

struct RepeatOutcome {
  RepeatStatus status = RepeatStatus::TimedOut;
  int frames = 0;
  double duration_s = 0.0;
  std::size_t final_keyframe = 0;
  int safety_stops = 0;         // control cycles that ended in a stop (arrival excluded)
  std::int64_t frames_dropped = 0;
  std::string fault;            // status == Fault: what failed
  // Arrived by the odometry bridge (the last keyframes did not match): the odometry path length since
  // the last confident match; empty: arrival confirmed by the images.
  std::optional<double> arrived_by_odometry_m;
};

struct RepeatHooks {
  std::function<void(const CycleRecord&)> telemetry;  // one record per control cycle
  std::function<void(const std::string&)> log;        // events for people (stops, resumes, faults)
};

// What the loop drives. `lidar` is null only when the configuration says so (safety.use_lidar: false).
struct RepeatDevices {
  drivers::Camera& camera;
  drivers::Lidar* lidar;
  drivers::Base& base;
  drivers::Clock& clock;
};

class RepeatLoop {
 public:
  // Validates `config` (throws config::ConfigError) and refuses a missing LiDAR unless use_lidar is false.
  // The references must outlive the loop.
  RepeatLoop(KeyframeSource& route, vision::FeatureExtractor& extractor, const RepeatConfig& config, RepeatDevices devices,
             RepeatHooks hooks = {}, bool shadow = false);

  RepeatOutcome run(const std::atomic<bool>* stop_requested = nullptr);

  // One control cycle on a new camera frame at time `now` (the devices' clock): polls LiDAR and odometry,
  // runs the stages, asks the supervisor, commands the base (or stops it) and returns the record.
  CycleRecord step(const drivers::TimedImage& frame, drivers::Nanoseconds now);
  // A control cycle in which no frame arrived: the supervisor sees the camera's age.
  CycleRecord stepWithoutFrame(drivers::Nanoseconds now);

  void setPaused(bool paused) { paused_ = paused; }
  bool arrived() const { return arrived_; }
  std::size_t trackedKeyframe() const { return tracked_; }

 private:
  // step()'s stages, in the order it runs them (each writes its part of the cycle's record).
  struct Localised;
  Localised localise(const drivers::TimedImage& frame, drivers::Nanoseconds now, CycleRecord& r);
  // The camera's focal length at this image width (px), from its intrinsics; none when it gives none.
  std::optional<double> cameraFocalPx(int image_width_px) const;
  std::optional<BridgeGuidance> bridgeFor(const Localised& here, drivers::Nanoseconds now, CycleRecord& r);
  double goalAndSpeed(const Localised& here, const GuidanceResult& guidance, const std::optional<BridgeGuidance>& bridge,
                      const drivers::TimedImage& frame, double decision_period_s, CycleRecord& r);
  Velocity plan(const Localised& here, const GuidanceResult& guidance, bool bridging, double goal_deg, drivers::Nanoseconds now,
                CycleRecord& r, SafetyInputs& in);
  bool arrivedNow(const Localised& here, const std::optional<BridgeGuidance>& bridge);
  void pollLidar(drivers::Nanoseconds now);
  std::vector<MovingObstacle> trackMoving(ObstacleGrid& grid, drivers::Nanoseconds now);  // -> the dynamic tracks (passive safety)
  double scanAge(drivers::Nanoseconds now) const;
  void act(CycleRecord& record, const SafetyDecision& decision, Velocity drive);

  KeyframeSource& route_;
  RepeatConfig config_;
  RepeatDevices devices_;
  RepeatHooks hooks_;
  bool shadow_;
  Localisation localisation_;
  ArrivalDetector arrival_;
  DetourPlanner detour_;
  PassingPlanner passing_;  // past a standing obstacle beside the route (passing_lane.hpp)
  StuckRecovery recovery_;
  HeadingDamper damper_;
  OdometryBridge bridge_;
  MovingObstacleTracker moving_;  // people and carts from scan to scan (moving_obstacles.hpp)
  std::optional<drivers::Nanoseconds> moving_scan_t_;  // the scan it last saw (capture time)
  std::optional<PublishedBehaviour> published_;  // repeat.method: published
  std::optional<TrackingResult> held_tracking_;  // published: what the last decision saw
  double held_goal_deg_ = 0.0, held_speed_ = 0.0;  // published: the last decision
  std::optional<OdometryReplay> by_odometry_;  // the baselines (repeat.method odometry_replay, bearnav): the route position by odometry
  std::optional<drivers::Nanoseconds> odometry_t_;  // when the newest odometry pose arrived
  bool bridging_ = false;             // the last cycle steered by the odometry bridge
  bool arrived_by_odometry_ = false;  // the route's end was reached by the bridge, not confirmed by images
  bool detour_route_clear_ = false;  // the detour's lane last cycle was the route itself
  std::optional<msg::Pose2D> odometry_;  // the newest odometry pose
  std::atomic<bool> paused_{false};

  drivers::Nanoseconds start_t_ = 0;
  std::optional<drivers::Nanoseconds> last_frame_t_;
  std::optional<drivers::Nanoseconds> last_frame_stamp_;  // capture time of the newest frame processed
  std::optional<msg::LaserScan> scan_;
  std::optional<drivers::Nanoseconds> scan_arrival_t_;
  Velocity current_;  // what the base was last told
  int frames_ = 0;
  bool arrived_ = false;
  bool evading_ = false;           // the last cycle moved out of a moving obstacle's way (moving_evasion.hpp)
  bool turning_in_place_ = false;  // the last cycle turned on the spot (turn_in_place.hpp)
  std::size_t tracked_ = 0;
  StopReason last_stop_ = StopReason::None;
  int safety_stops_ = 0;
};

}  // namespace ffi::repeat
