#pragma once
// One control cycle of the repeat loop as a typed record: what the loop saw, decided and commanded, and
// how long each stage took. RepeatLoop::step returns it; telemetry.jsonl holds one per line, written and
// read only by toJson / cycleRecordFromJson below (docs/telemetry.md lists the fields). Readers of
// telemetry (ffi-map telemetry, plots, benchmarks, tests) use the struct, never JSON keys.

#include <nlohmann/json.hpp>

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ffi/repeat/keyframe_tracker.hpp"
#include "ffi/repeat/safety_supervisor.hpp"
#include "ffi/repeat/trajectory_candidates.hpp"

namespace ffi::repeat {

// 2: typed record (stop reasons are StopReason names, a stop carries its detail text, frames dropped,
// scan validity). Version 1 (free-text stop reasons) is not read.
inline constexpr int kTelemetryVersion = 2;

enum class Decision { Drive, Stop, Arrived };
const char* toString(Decision decision);

struct KeyframeMatch {
  std::size_t keyframe = 0;
  int inliers = 0;
  std::optional<double> scale_ratio;  // spread(live) / spread(keyframe) of this match; none where it failed (added within version 2)
};

struct StageTimings {  // milliseconds of wall time
  double extract = 0.0, match = 0.0, verify = 0.0, track = 0.0, grid = 0.0, candidates = 0.0, total = 0.0;
};

// Ground truth from a simulator: evaluation only, added by the harness after the cycle, never read by
// the loop.
struct GroundTruthSample {
  double x = 0.0, y = 0.0, theta = 0.0;  // m, m, rad (world frame)
  double clearance_m = 0.0;              // footprint edge to the nearest surface
};

struct CycleRecord {
  int telemetry_version = kTelemetryVersion;
  double t = 0.0;                      // s, robot clock, when the cycle decided
  std::optional<int> frame;            // index of the processed camera frame; empty: no frame (camera stale)
  std::int64_t frames_dropped = 0;     // camera frames that arrived while the loop was busy, so far

  // Localisation (present when a frame was processed).
  int features = 0;
  std::optional<TrackingState> state;
  std::size_t tracked = 0;
  double position = 0.0;               // filtered along-route position (keyframes)
  std::optional<double> cell_position;  // the tracker's cell position (keyframes; keyframe_tracker.hpp): the bridge's anchor
  std::optional<double> heading_place;  // tracking.place_by_heading, turn_ends_by_heading: where the winner's flow placed the robot in a turn (keyframes)
  bool relocalised = false;
  std::vector<KeyframeMatch> matched;
  std::vector<std::optional<double>> flows;  // px, the window used for steering
  std::optional<double> scale_ratio;   // spread(live) / spread(tracked keyframe)

  // Guidance.
  std::array<double, 3> probability{1.0, 0.0, 0.0};  // straight, left, right
  int event = 0;
  double goal_deg = 0.0;
  double wanted_speed = 0.0;           // m/s, after the safety speed cap

  // Local planning.
  int points_in = 0, points_kept = 0;  // LiDAR returns before and after filtering
  double scan_valid_fraction = 0.0;
  std::optional<double> scan_age_s;
  int free_candidates = 0, usable_candidates = 0, candidates = 0;
  int moving_obstacles = 0;            // tracked objects predicted as moving (moving_obstacles.hpp)
  bool evading = false;                // nothing usable and braking would be met by one: moved out of its way (moving_evasion.hpp)
  std::optional<double> person_speed_limit;  // m/s, passive safety near someone who has walked (passive_safety.hpp); none: no one ahead who has walked, or off
  bool detouring = false;              // the detour planner widened the allowed deviation
  double detour_lateral_m = 0.0;       // sideways offset from the route during a detour (odometry)
  bool passing = false;                // steering into a lane beside the taught path (passing_lane.hpp)
  std::optional<double> passing_lane_m;     // ... the lane's offset (left positive; 0: back onto the path)
  std::optional<double> passing_lateral_m;  // ... and the robot's offset from the taught path (odometry)
  bool backing_off = false;            // stuck: backing off (stuck_recovery.hpp)
  double goal_gain = 1.0;              // the heading damper's gain on the goal (heading_damper.hpp)
  std::optional<double> heading_error_deg;    // the proportional steering's measured error (heading_controller.hpp)
  std::optional<double> steering_gain_per_s;  // ... and the gain it used (capped by the loop's delay)
  // The odometry bridge (odometry_bridge.hpp) steered this cycle: odometry path length since the last
  // confident match; empty: not bridging.
  std::optional<double> bridge_m;
  // ... and where it places the robot along the route (keyframes, fractional); while it steers, `tracked`
  // is the keyframe nearest this, the one the loop steers and arrives by, not the lost tracker's.
  std::optional<double> bridge_position;

  // Decision.
  Decision decision = Decision::Stop;
  StopReason stop_reason = StopReason::None;
  std::string stop_detail;
  Velocity command;                    // what was sent to the base (zero on a stop)
  StageTimings timings_ms;

  std::optional<GroundTruthSample> ground_truth;

  int bestInliers() const;             // over the matched keyframes
  std::optional<int> trackedInliers() const;  // of the tracked keyframe's match
};

class TelemetryFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

nlohmann::json toJson(const CycleRecord& record);
// Throws TelemetryFormatError naming the field for a missing or mistyped field or another version.
CycleRecord cycleRecordFromJson(const nlohmann::json& json);

}  // namespace ffi::repeat
