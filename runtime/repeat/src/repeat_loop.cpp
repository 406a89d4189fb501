#include "ffi/repeat/repeat_loop.hpp"

#include <chrono>
#include <cmath>

#include "ffi/repeat/keyframe_tracker.hpp"
#include "ffi/repeat/motion_probability.hpp"
#include "ffi/repeat/obstacle_grid.hpp"
#include "ffi/repeat/trajectory_candidates.hpp"

namespace ffi::repeat {

namespace {

using Clock = std::chrono::steady_clock;
// Turning on the spot also moves along the route (teaching turns make keyframes too): a radian of turn
// counts as this many metres of travel, in the tracker's prediction and in the keyframe spacing alike.
constexpr double kTurnMetresPerRadian = 0.5;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }
std::chrono::milliseconds ms(double seconds) { return std::chrono::milliseconds(static_cast<long>(std::lround(seconds * 1000.0))); }

// The largest heading change of the taught route within `lookahead_m` after keyframe `from` (degrees).
double upcomingTurnDeg(const RouteKeyframes& route, std::size_t from, double lookahead_m) {
  const auto& start = route.header(from);
  double travelled = 0.0, largest = 0.0;
  for (std::size_t i = from; i + 1 < route.size() && travelled < lookahead_m; ++i) {
    const auto& a = route.header(i).odom;
    const auto& b = route.header(i + 1).odom;
    if (route.header(i + 1).segment_id != start.segment_id) break;  // another segment's odometry frame
    travelled += std::hypot(b.x - a.x, b.y - a.y);
    largest = std::max(largest, std::abs(std::remainder(b.theta - start.odom.theta, 2.0 * M_PI)) * 180.0 / M_PI);
  }
  return largest;
}

}  // namespace

const char* toString(RepeatStatus status) {
  switch (status) {
    case RepeatStatus::Arrived: return "arrived";
    case RepeatStatus::TimedOut: return "timed out";
    case RepeatStatus::EndOfStream: return "end of stream";
    case RepeatStatus::Interrupted: return "interrupted";
  }
  return "?";
}

RepeatLoop::RepeatLoop(RouteKeyframes& route, vision::FeatureExtractor& extractor, const RepeatConfig& config,
                       drivers::Camera& camera, drivers::Lidar* lidar, drivers::Base& base, drivers::Clock& clock,
                       RepeatHooks hooks, bool shadow)
    : route_(route), extractor_(extractor), config_(config), camera_(camera), lidar_(lidar), base_(base), clock_(clock),
      hooks_(std::move(hooks)), shadow_(shadow) {}

void RepeatLoop::stop(const std::string& reason, nlohmann::json& record) {
  if (!shadow_) base_.stop();
  record["decision"] = "stop";
  record["stop_reason"] = reason;
  record["command"] = {{"v", 0.0}, {"omega", 0.0}};
  ++safety_stops_;
  if (reason != last_stop_reason_ && hooks_.log) {
    hooks_.log("safety stop at t = " + std::to_string(clock_.now() / 1e9) + " s: " + reason);
  }
  last_stop_reason_ = reason;
}

RepeatOutcome RepeatLoop::run(const std::atomic<bool>* stop_requested) {
  RepeatOutcome outcome;
  KeyframeTracker tracker(route_, config_.vision.estimator, config_.tracking);
  const auto candidates = sampleCandidates(config_.candidates);
  const auto t_start = clock_.now();
  auto last_frame_t = t_start, last_scan_t = t_start, last_command_t = t_start;
  std::optional<mapformat::LaserScan> scan;
  std::optional<mapformat::OdometrySample> last_odom;
  int arrival_frames = 0;
  bool warned_no_lidar = false;
  if (!lidar_ && hooks_.log) hooks_.log("no LiDAR: obstacle avoidance is off");

  for (int frame_index = 0;; ++frame_index) {
    if (stop_requested && *stop_requested) {
      outcome.status = RepeatStatus::Interrupted;
      break;
    }
    if ((clock_.now() - t_start) / 1e9 > config_.max_duration_s) {
      outcome.status = RepeatStatus::TimedOut;
      break;
    }
    nlohmann::json record;
    drivers::TimedImage frame;
    const auto status = camera_.read(frame, ms(config_.safety.camera_timeout_s));
    const auto now = clock_.now();
    record["t"] = now / 1e9;
    if (status == drivers::ReadStatus::EndOfStream) {
      outcome.status = RepeatStatus::EndOfStream;
      if (!shadow_) base_.stop();
      break;
    }
    if (status != drivers::ReadStatus::Ok) {
      stop("camera stale: no frame for " + std::to_string(static_cast<int>((now - last_frame_t) / 1e6)) + " ms (" +
               drivers::toString(status) + ")",
           record);
      if (hooks_.telemetry) hooks_.telemetry(record);
      continue;
    }
    last_frame_t = now;
    ++outcome.frames;
    record["frame"] = frame_index;
    const auto t0 = Clock::now();

    // 1. Features.
    const auto features = extractor_.detectAndCompute(frame.image);
    const double t_extract = msSince(t0);

    // 2. Tracking, with odometry travel since the last frame.
    double travelled = 0.0;
    if (auto odom = base_.odometry()) {
      if (last_odom) {
        travelled = std::hypot(odom->x - last_odom->x, odom->y - last_odom->y) +
                    kTurnMetresPerRadian * std::abs(std::remainder(odom->theta - last_odom->theta, 2.0 * M_PI));
      }
      last_odom = odom;
    }
    const auto t1 = Clock::now();
    const TrackingResult track = tracker.update(features, travelled);
    const double t_track = msSince(t1);
    outcome.final_keyframe = track.tracked;
    record["features"] = features.size();
    record["state"] = toString(track.state);
    record["tracked"] = track.tracked;
    record["position"] = track.position;
    record["relocalised"] = track.relocalised;
    nlohmann::json matched = nlohmann::json::array();
    for (std::size_t k = 0; k < track.matched.size(); ++k) matched.push_back({{"keyframe", track.matched[k]}, {"inliers", track.inliers[k]}});
    record["matched"] = matched;
    nlohmann::json flows = nlohmann::json::array();
    for (const auto& f : track.flows) flows.push_back(f ? nlohmann::json(*f) : nlohmann::json(nullptr));
    record["flows"] = flows;

    // 3-4. Flow window -> movement probability -> local goal.
    const MotionDecision decision = motionProbability(track.flows, frame.image.cols, config_.probability);
    const double goal_deg = goalDirectionDeg(decision, config_.probability);
    // Confident of going straight: full speed; turning or unsure: slower, so that the turn is tight. The
    // taught odometry also tells where the route turns: slow down before a corner, not in it.
    double wanted_speed = config_.candidates.slow_speed +
                          (config_.candidates.speed - config_.candidates.slow_speed) * (decision.valid ? decision.probability[0] : 0.0);
    if (upcomingTurnDeg(route_, track.tracked, config_.candidates.corner_lookahead_m) > config_.candidates.corner_turn_deg) {
      wanted_speed = config_.candidates.slow_speed;
    }
    record["wanted_speed"] = wanted_speed;
    record["probability"] = decision.probability;
    record["event"] = static_cast<int>(decision.event);
    record["goal_deg"] = goal_deg;

    // 5. Obstacles: the newest scan.
    const auto t2 = Clock::now();
    if (lidar_) {
      mapformat::LaserScan s;
      while (lidar_->read(s, std::chrono::milliseconds(0)) == drivers::ReadStatus::Ok) {
        scan = std::move(s);
        last_scan_t = clock_.now();
      }
    } else if (!warned_no_lidar) {
      warned_no_lidar = true;
    }
    ObstacleGrid grid = scan ? buildObstacleGrid(*scan, config_.grid) : buildObstacleGrid(mapformat::LaserScan{}, config_.grid);
    const double t_grid = msSince(t2);

    // 6. Candidates.
    const auto t3 = Clock::now();
    const CandidateChoice choice = chooseCandidate(candidates, grid, goal_deg, wanted_speed, config_.candidates.max_goal_deviation_deg);
    const double t_candidates = msSince(t3);
    record["obstacles"] = {{"points_in", grid.points_in}, {"points_kept", grid.points_kept},
                           {"free_candidates", choice.free}, {"usable_candidates", choice.usable}, {"candidates", choice.total}};
    record["timings_ms"] = {{"extract", t_extract}, {"match", track.match_ms}, {"verify", track.verify_ms}, {"track", t_track},
                            {"grid", t_grid},       {"candidates", t_candidates}, {"total", msSince(t0)}};

    // 8. End of route: tracking has reached the last keyframe and the image agrees.
    const bool at_last = track.state == TrackingState::Tracking && track.tracked + 1 == route_.size() && track.tracked_flow &&
                         track.tracked_flow->flow.scale_ratio >= config_.end.scale_ratio_reached;
    arrival_frames = at_last ? arrival_frames + 1 : 0;
    if (track.tracked_flow) record["scale_ratio"] = track.tracked_flow->flow.scale_ratio;

    // 7. Safety, then the command.
    if (arrival_frames >= config_.end.confirm_frames) {
      if (!shadow_) base_.stop();
      record["decision"] = "arrived";
      record["command"] = {{"v", 0.0}, {"omega", 0.0}};
      if (hooks_.telemetry) hooks_.telemetry(record);
      if (hooks_.log) hooks_.log("arrived at the last keyframe (" + std::to_string(track.tracked) + ") of route '" + route_.name() + "'");
      outcome.status = RepeatStatus::Arrived;
      break;
    }
    if (lidar_ && (clock_.now() - last_scan_t) / 1e9 > config_.safety.lidar_timeout_s) {
      stop("LiDAR stale: no scan for " + std::to_string(static_cast<int>((clock_.now() - last_scan_t) / 1e6)) + " ms", record);
    } else if (track.state == TrackingState::Lost) {
      stop("tracking lost: no keyframe near " + std::to_string(track.tracked) + " matches; searching", record);
    } else if (!choice.best && choice.free == 0) {
      stop("no free trajectory candidate (obstacle ahead)", record);
    } else if (!choice.best) {
      stop("no free trajectory candidate towards the route: the free ones turn more than " +
               std::to_string(static_cast<int>(config_.candidates.max_goal_deviation_deg)) + " degrees away; waiting (obstacle ahead)",
           record);
    } else if ((clock_.now() - last_command_t) / 1e9 > config_.safety.command_timeout_s) {
      stop("command timeout: the last command is " + std::to_string((clock_.now() - last_command_t) / 1e9) + " s old", record);
      last_command_t = clock_.now();
    } else {
      const double v = track.state == TrackingState::Searching ? std::min(choice.best->v, config_.candidates.slow_speed) : choice.best->v;
      if (!shadow_) base_.command(v, choice.best->omega);
      record["decision"] = "drive";
      record["command"] = {{"v", v}, {"omega", choice.best->omega}};
      if (!last_stop_reason_.empty() && hooks_.log) hooks_.log("resumed at t = " + std::to_string(clock_.now() / 1e9) + " s");
      last_stop_reason_.clear();
    }
    last_command_t = clock_.now();
    if (hooks_.telemetry) hooks_.telemetry(record);
  }
  outcome.duration_s = (clock_.now() - t_start) / 1e9;
  outcome.safety_stops = safety_stops_;
  return outcome;
}

}  // namespace ffi::repeat
