#include "ffi/repeat/repeat_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "ffi/repeat/detour_motion.hpp"
#include "ffi/repeat/heading_controller.hpp"
#include "ffi/repeat/moving_evasion.hpp"
#include "ffi/repeat/guidance.hpp"
#include "ffi/repeat/obstacle_grid.hpp"
#include "ffi/repeat/passive_safety.hpp"
#include "ffi/repeat/stuck_recovery.hpp"
#include "ffi/repeat/trajectory_candidates.hpp"
#include "ffi/repeat/turn_in_place.hpp"

namespace ffi::repeat {

namespace {

using Stopwatch = std::chrono::steady_clock;
double msSince(Stopwatch::time_point t) { return std::chrono::duration<double, std::milli>(Stopwatch::now() - t).count(); }
double seconds(drivers::Nanoseconds ns) { return static_cast<double>(ns) / 1e9; }
std::string timeText(drivers::Nanoseconds ns) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", seconds(ns));
  return text;
}

}  // namespace

const char* toString(RepeatStatus status) {
  switch (status) {
    case RepeatStatus::Arrived: return "arrived";
    case RepeatStatus::TimedOut: return "timed out";
    case RepeatStatus::EndOfStream: return "end of stream";
    case RepeatStatus::Interrupted: return "interrupted";
    case RepeatStatus::Fault: return "fault";
  }
  return "?";
}

RepeatLoop::RepeatLoop(KeyframeSource& route, vision::FeatureExtractor& extractor, const RepeatConfig& config, RepeatDevices devices,
                       RepeatHooks hooks, bool shadow)
    : route_(route), config_(config), devices_(devices), hooks_(std::move(hooks)), shadow_(shadow),
      localisation_(route, extractor, config.vision.estimator, config.tracking),
      arrival_(config.end.scale_ratio_reached, config.end.confirm_frames),
      detour_(config.detour, config.candidates.max_goal_deviation_deg), passing_(config.passing), recovery_(config.recovery), damper_(config.damping),
      bridge_(config.bridge), moving_(config.moving) {
  validate(config_);
  if (config_.safety.use_lidar && !devices_.lidar) {
    throw std::invalid_argument("no LiDAR: repeating without obstacle avoidance must be chosen explicitly (--no-lidar or repeat.safety.use_lidar: false)");
  }
  if (!config_.safety.use_lidar) devices_.lidar = nullptr;
  if (route_.size() == 0) throw std::invalid_argument("the route has no keyframes");
  if (config_.method == RepeatMethod::Published) published_.emplace(config_.published);
  if (config_.method == RepeatMethod::OdometryReplay || config_.method == RepeatMethod::Bearnav) {
    OdometryReplay::checkRoute(route_);
    by_odometry_.emplace(config_.candidates, config_.bridge.lookahead_m, config_.bridge.end_tolerance_m);
  }
}

void RepeatLoop::pollLidar(drivers::Nanoseconds now) {
  if (!devices_.lidar) return;
  msg::LaserScan s;
  while (devices_.lidar->read(s, std::chrono::milliseconds(0)) == drivers::ReadStatus::Ok) {
    scan_ = std::move(s);
    scan_arrival_t_ = now;
  }
}

double RepeatLoop::scanAge(drivers::Nanoseconds now) const {
  // The older of "since it arrived" and "since it was taken": a backlog of old scans is not fresh.
  const double since_arrival = seconds(now - *scan_arrival_t_);
  const double since_stamp = scan_ && scan_->stamp_ns > 0 ? seconds(now - scan_->stamp_ns) : since_arrival;
  return std::max(since_arrival, since_stamp);
}

void RepeatLoop::act(CycleRecord& r, const SafetyDecision& decision, Velocity drive) {
  if (decision.drive) {
    if (!shadow_) devices_.base.command(drive.v, drive.omega);
    current_ = drive;
    r.decision = Decision::Drive;
    r.command = drive;
    if (last_stop_ != StopReason::None && hooks_.log) hooks_.log("resumed at t = " + timeText(static_cast<drivers::Nanoseconds>(r.t * 1e9)) + " s");
    last_stop_ = StopReason::None;
    return;
  }
  if (!shadow_) devices_.base.stop();
  current_ = {};
  r.decision = Decision::Stop;
  r.stop_reason = decision.reason;
  r.stop_detail = decision.detail;
  r.command = {};
  ++safety_stops_;
  if (decision.reason != last_stop_ && hooks_.log) {
    const std::string at = "at t = " + timeText(static_cast<drivers::Nanoseconds>(r.t * 1e9)) + " s";
    hooks_.log(decision.reason == StopReason::Fault ? decision.detail + " (base stopped " + at + ")"
                                                    : "safety stop " + at + ": " + toString(decision.reason) + ": " + decision.detail);
  }
  last_stop_ = decision.reason;
}

// What the localisation stage found in one cycle, for the stages after it.
struct RepeatLoop::Localised {
  vision::ImageFeatures features;     // of this frame (none in odometry replay, or between published decisions)
  TrackingResult tracking;
  std::optional<ReplayGuidance> along;  // the baselines by odometry: where the odometry puts the robot on the route
  bool decide = true;                 // this frame is decided on (the published behaviour decides on one in N)
  bool replay = false;                // odometry replay: no image is looked at
  bool fresh_odometry = false;        // the newest odometry pose is recent enough to drive by
};

CycleRecord RepeatLoop::step(const drivers::TimedImage& frame, drivers::Nanoseconds now) {
  CycleRecord r;
  r.t = seconds(now);
  r.frame = frames_++;
  r.frames_dropped = devices_.camera.framesDropped();
  const double decision_period_s = last_frame_t_ ? std::max(0.0, seconds(now - *last_frame_t_)) : 0.0;
  last_frame_t_ = now;

  SafetyInputs in;
  in.paused = paused_;
  in.camera_age_s = std::max(0.0, seconds(now - frame.stamp_ns));  // a frame that waited in a buffer is as old as it is
  last_frame_stamp_ = frame.stamp_ns;
  in.lidar_configured = devices_.lidar != nullptr;
  Velocity drive;
  bool arrived = false;
  const auto t0 = Stopwatch::now();
  try {
    if (frame.image.empty()) throw std::runtime_error("the camera delivered an empty image");
    const Localised here = localise(frame, now, r);
    in.tracking = here.tracking.state;
    const std::optional<BridgeGuidance> bridge = bridgeFor(here, now, r);
    in.bridging = bridging_ || here.along.has_value();
    const GuidanceResult guidance = guide(here.tracking, frame.image.cols, route_, config_.probability, config_.candidates);
    if (!std::isfinite(guidance.goal_deg) || !std::isfinite(guidance.wanted_speed)) {
      throw std::runtime_error("guidance gave a non-finite goal direction or speed (a NaN flow?)");
    }
    r.probability = guidance.decision.probability;
    r.event = static_cast<int>(guidance.decision.event);
    const double goal_deg = goalAndSpeed(here, guidance, bridge, frame, decision_period_s, r);
    drive = plan(here, guidance, bridge.has_value(), goal_deg, now, r, in);
    arrived = arrivedNow(here, bridge);
  } catch (const std::exception& e) {
    in.fault = std::string(e.what());
  }
  r.timings_ms.total = msSince(t0);

  if (!in.fault && arrived) {
    if (!shadow_) devices_.base.stop();
    current_ = {};
    arrived_ = true;
    r.decision = Decision::Arrived;
    if (arrived_by_odometry_) r.tracked = tracked_ = route_.size() - 1;
    if (hooks_.log) {
      char by[96] = "";
      if (arrived_by_odometry_ && r.bridge_m) {
        std::snprintf(by, sizeof by, by_odometry_ ? " by odometry (the baseline's only arrival), %.2f m driven" : " by odometry, %.2f m after the last confident match", *r.bridge_m);
      }
      hooks_.log("arrived at the last keyframe (" + std::to_string(r.tracked) + ")" + by + " at t = " + timeText(now) + " s");
    }
    return r;
  }
  act(r, superviseCycle(in, config_.safety), drive);
  return r;
}

std::optional<double> RepeatLoop::cameraFocalPx(int image_width_px) const {
  const auto intrinsics = devices_.camera.intrinsics();
  if (!intrinsics || intrinsics->width <= 0) return std::nullopt;
  return intrinsics->fx * image_width_px / intrinsics->width;  // the camera's own, at this image's width
}

// Localisation: the frame's features, the odometry, and where on the route the robot is (by keyframe
// tracking; by odometry for the baselines; held between the published behaviour's decisions).
RepeatLoop::Localised RepeatLoop::localise(const drivers::TimedImage& frame, drivers::Nanoseconds now, CycleRecord& r) {
  Localised l;
  const auto t0 = Stopwatch::now();
  // Odometry replay looks at no image; the published behaviour at one frame in decision_every_frames.
  l.replay = config_.method == RepeatMethod::OdometryReplay;
  l.decide = !published_ || published_->decisionDue();
  if (!l.replay && l.decide) l.features = localisation_.extract(frame.image);
  r.timings_ms.extract = msSince(t0);
  const auto t1 = Stopwatch::now();
  auto odometry = devices_.base.odometry();
  if (odometry && !(std::isfinite(odometry->x) && std::isfinite(odometry->y) && std::isfinite(odometry->theta))) {
    odometry.reset();  // a broken sample is no sample: the tracker predicts no travel
  }
  if (odometry) {
    odometry_ = msg::Pose2D{odometry->x, odometry->y, odometry->theta};
    odometry_t_ = now;
    moving_.observeOdometry(seconds(now), *odometry_);
  }
  l.fresh_odometry = odometry_t_ && seconds(now - *odometry_t_) <= config_.bridge.max_odometry_age_s;
  if (by_odometry_ && l.fresh_odometry) l.along = by_odometry_->guide(route_, odometry_);
  TrackingResult& tracking = l.tracking;
  if (by_odometry_ && (l.replay || !l.along)) {
    tracking.state = TrackingState::Lost;  // no visual match (odometry replay looks at none; without odometry there is no keyframe)
    tracking.tracked = l.along ? l.along->keyframe : tracked_;
    tracking.position = tracking.cell_position = l.along ? l.along->path.position : static_cast<double>(tracked_);
  } else if (by_odometry_) {
    tracking = localisation_.flowsAt(l.features, l.along->keyframe, l.along->path.position, config_.tracking.min_inliers);  // Bearnav-style
  } else if (!l.decide && held_tracking_) {
    tracking = *held_tracking_;  // published, between decisions: what the last decision saw
  } else {
    localisation_.setDetouring(detour_.active());  // going round an obstacle: the odometry's position, not a look-alike's
    localisation_.setFocalLength(cameraFocalPx(frame.image.cols).value_or(focalFromFov(frame.image.cols, config_.steering.fallback_hfov_deg)));
    tracking = localisation_.track(l.features, odometry);
    if (published_) {
      held_tracking_ = tracking;
      held_tracking_->matched.clear();
      held_tracking_->inliers.clear();
      held_tracking_->scale_ratios.clear();
      held_tracking_->match_ms = held_tracking_->verify_ms = 0.0;
    }
  }
  r.timings_ms.track = msSince(t1);
  r.timings_ms.match = tracking.match_ms;
  r.timings_ms.verify = tracking.verify_ms;
  tracked_ = tracking.tracked;
  r.features = static_cast<int>(l.features.size());
  r.state = tracking.state;
  r.tracked = tracking.tracked;
  r.position = tracking.position;
  if (r.frame) r.cell_position = tracking.cell_position;
  r.heading_place = tracking.heading_place;
  r.relocalised = tracking.relocalised;
  for (std::size_t k = 0; k < tracking.matched.size(); ++k) r.matched.push_back({tracking.matched[k], tracking.inliers[k], k < tracking.scale_ratios.size() ? tracking.scale_ratios[k] : std::nullopt});
  r.flows = tracking.flows;
  if (tracking.tracked_flow) r.scale_ratio = tracking.tracked_flow->flow.scale_ratio;
  return l;
}

// The odometry bridge: a confident match anchors it; without one it may steer on by odometry. The
// baselines drive by odometry throughout: odometry replay steers by it, Bearnav by the flow.
std::optional<BridgeGuidance> RepeatLoop::bridgeFor(const Localised& l, drivers::Nanoseconds now, CycleRecord& r) {
  const auto& bc = config_.bridge;
  const TrackingResult& tracking = l.tracking;
  std::optional<BridgeGuidance> bridge;
  if (l.along) {
    if (l.replay) bridge = l.along->path;
    r.bridge_m = l.along->path.travelled_m;
  } else if (by_odometry_) {
    // no odometry: nothing to drive by
  } else if (l.decide && tracking.state == TrackingState::Tracking && tracking.tracked_flow && tracking.tracked_flow->flow.inliers >= bc.min_inliers &&
             l.fresh_odometry) {  // (published, between decisions: the held match is not a new anchor)
    bridge_.anchor(route_, tracking.cell_position, *odometry_);  // where the odometry places it within the match's cell (odometry_bridge.hpp)
  } else if (tracking.state != TrackingState::Tracking && static_cast<int>(l.features.size()) >= bc.min_features && l.fresh_odometry) {
    bridge = bridge_.guide(route_, odometry_);
    if (bridge && !bridging_ && hooks_.log) {
      char what[160];
      std::snprintf(what, sizeof what, "bridging by odometry at t = %s s: the images stopped matching after keyframe %zu (at most %.1f m)",
                    timeText(now).c_str(), bridge->anchor_keyframe, bc.max_distance_m);
      hooks_.log(what);
    }
  }
  if (!bridge && bridging_ && hooks_.log && !by_odometry_) {
    hooks_.log(tracking.state == TrackingState::Tracking ? "bridge ended at t = " + timeText(now) + " s: the images match again"
                                                         : "bridge ended at t = " + timeText(now) + " s: its distance is used up (or a junction, or no odometry)");
  }
  bridging_ = bridge.has_value();
  if (bridge) r.bridge_m = bridge->travelled_m;
  if (bridge && !l.along) {
    // The bridge steers and arrives by its projection: that is where the loop has the robot, and the
    // keyframe it reports, not the lost tracker's filter (which each weak last match pulled back).
    r.bridge_position = bridge->position;
    r.tracked = tracked_ = static_cast<std::size_t>(std::clamp(std::lround(bridge->position), 0L, static_cast<long>(route_.size()) - 1));
  }
  return bridge;
}

// The goal direction (deg) and the wanted speed (into r.wanted_speed): the guidance's, steered by the
// heading controller or latency-compensated, damped; the published behaviour's dead band once per
// decision; pure pursuit when bridging or replaying; all capped by the safety rules' speed limit.
double RepeatLoop::goalAndSpeed(const Localised& l, const GuidanceResult& guidance, const std::optional<BridgeGuidance>& bridge,
                                const drivers::TimedImage& frame, double decision_period_s, CycleRecord& r) {
  const TrackingResult& tracking = l.tracking;
  const bool lidar = devices_.lidar != nullptr;
  const double latency_s = seconds(devices_.clock.now() - frame.stamp_ns);
  double goal_deg = guidance.goal_deg;
  if (config_.steering.proportional) {
    // heading_controller.hpp: the flow's heading error at a gain the loop's delay allows.
    SteeringInputs steer_in{tracking.flows, frame.image.cols, std::nullopt, current_.omega, latency_s, decision_period_s,
                            config_.candidates.horizon_s};
    if (config_.candidates.turn_feedforward) {  // as the teach's curvature at the robot's speed, not as a goal offset
      steer_in.taught_turn_rad = guidance.feedforward_deg * M_PI / 180.0;
      steer_in.taught_turn_over_m = config_.candidates.turn_feedforward_lookahead_m;
      steer_in.speed = current_.v;
    }
    if (config_.steering.heading_at_place && !by_odometry_) {  // the taught heading where the robot is, not at K_l+n
      for (std::size_t n = 0; n < tracking.flows.size(); ++n) {
        steer_in.turn_to_place_rad.push_back(taughtTurnBetweenDeg(route_, static_cast<double>(tracking.flows_from + n), tracking.cell_position) * M_PI / 180.0);
      }
    }
    if (config_.steering.place_sigma_kf > 0.0 && !by_odometry_) steer_in.place_from_l_kf = tracking.cell_position - static_cast<double>(tracking.flows_from);
    steer_in.fx_px = cameraFocalPx(frame.image.cols);
    const SteeringResult steer = steerTowardsRoute(steer_in, config_.steering);
    if (!std::isfinite(steer.goal_deg)) throw std::runtime_error("the steering gave a non-finite goal direction (a NaN turn rate or speed?)");
    goal_deg = steer.goal_deg;
    if (steer.valid) {
      r.heading_error_deg = steer.heading_error_deg;
      r.steering_gain_per_s = steer.gain_per_s;
    }
  } else if (config_.candidates.compensate_latency) {
    goal_deg = latencyCompensatedGoalDeg(guidance.goal_deg, current_.omega, latency_s);
  }
  goal_deg = damper_.update(r.t, goal_deg);  // heading_damper.hpp (off by default)
  r.goal_gain = damper_.gain();
  r.wanted_speed = std::min(guidance.wanted_speed, safetySpeedLimit(lidar, tracking.state, config_.safety));
  if (published_) {  // a goal from the dead band, decided once per decision_every_frames and kept in between
    if (l.decide) {
      std::optional<double> ahead;
      const std::size_t a = tracking.tracked + static_cast<std::size_t>(published_->config().ahead_keyframes);
      if (a < route_.size() && tracking.state != TrackingState::Lost) {
        const vision::PairFlow m = localisation_.flowAgainst(l.features, a);
        if (m.flow.valid) ahead = m.value;
        r.matched.push_back({a, m.flow.inliers, m.flow.valid ? std::optional<double>(m.flow.scale_ratio) : std::nullopt});
      }
      const auto& g = tracking.tracked_flow;  // K_g: the tracked keyframe's match
      held_goal_deg_ = published_->goalDeg(g && g->flow.valid ? std::optional<double>(g->value) : std::nullopt, ahead, frame.image.cols);
      held_speed_ = guidance.wanted_speed;
    }
    goal_deg = held_goal_deg_;
    r.wanted_speed = std::min(held_speed_, safetySpeedLimit(lidar, tracking.state, config_.safety));
  }
  if (bridge) {  // pure pursuit on the taught odometry path, braking towards the route's end as before a corner
    goal_deg = std::clamp(bridge->goal_deg, -90.0, 90.0);
    const auto& c = config_.candidates;
    double v = config_.bridge.max_speed;
    if (l.along) {
      v = l.along->wanted_speed;  // the replay's own speed, braked for corners and the end already
    } else if (c.corner_decel > 0.0) {
      v = std::min(v, std::sqrt(c.slow_speed * c.slow_speed + 2.0 * c.corner_decel * bridge->to_end_m));
    } else if (bridge->to_end_m < c.corner_lookahead_m) {
      v = std::min(v, c.slow_speed);
    }
    r.wanted_speed = std::min(v, safetySpeedLimit(lidar, TrackingState::Tracking, config_.safety));
  } else if (l.along) {  // Bearnav-style: the flow steers, the odometry follower sets the speed
    r.wanted_speed = std::min(l.along->wanted_speed, safetySpeedLimit(lidar, TrackingState::Tracking, config_.safety));
  }
  r.goal_deg = goal_deg;
  recovery_.updateCaution(odometry_);
  if (recovery_.cautious()) r.wanted_speed = std::min(r.wanted_speed, config_.candidates.slow_speed);  // after a back-off
  return goal_deg;
}

// Local planning: the newest scan -> grid -> candidates reachable from the current velocity, towards
// `goal_deg` at r.wanted_speed; a bounded detour when the way stays blocked, a back-off when stuck, a
// turn on the spot where taught or when nothing ahead is free. Returns the command to drive.
Velocity RepeatLoop::plan(const Localised& l, const GuidanceResult& guidance, bool bridging, double goal_deg, drivers::Nanoseconds now,
                          CycleRecord& r, SafetyInputs& in) {
  const TrackingResult& tracking = l.tracking;
  const auto t2 = Stopwatch::now();
  pollLidar(now);
  ObstacleGrid grid = buildObstacleGrid(scan_ && in.lidar_configured ? *scan_ : msg::LaserScan{}, config_.grid);
  r.timings_ms.grid = msSince(t2);
  r.points_in = grid.points_in;
  r.points_kept = grid.points_kept;
  r.scan_valid_fraction = grid.validFraction();
  const std::vector<MovingObstacle> people = scan_ && in.lidar_configured ? trackMoving(grid, now) : std::vector<MovingObstacle>{};
  r.moving_obstacles = static_cast<int>(grid.predicted.moving.size());
  // Near someone who has walked: no faster than the robot can be at rest before they could reach it.
  const double unlimited_speed = r.wanted_speed;
  r.person_speed_limit = passiveSafetySpeed(
      people, {config_.grid.robot_radius_m, config_.grid.safety_margin_m, config_.candidates.max_accel, config_.candidates.slow_speed}, config_.passive);
  if (r.person_speed_limit) r.wanted_speed = std::min(r.wanted_speed, *r.person_speed_limit);
  in.person_speed_limit = r.person_speed_limit;
  // Passing a standing obstacle beside the route (passing_lane.hpp): the goal steers into a lane
  // parallel to the taught path before the candidates that keep to the path are blocked.
  const bool vision_guided = !published_ && !by_odometry_ && !bridging && !guidance.turn_on_spot;
  PassingInputs passing_in;
  passing_in.t_s = r.t;
  if (l.fresh_odometry) passing_in.odometry = odometry_;  // stale odometry: no pass (one under way ends)
  passing_in.suspend = !vision_guided || tracking.state == TrackingState::Lost || detour_.active() || recovery_.backingOff();
  passing_in.may_start = !passing_in.suspend && tracking.state == TrackingState::Tracking && r.heading_error_deg && passing_in.odometry &&
                         grid.predicted.moving.empty();
  if (passing_in.may_start && config_.passing.enabled) {
    const auto& p = config_.passing;
    passing_in.fresh_path = taughtPathInOdometry(route_, tracking.cell_position, *r.heading_error_deg * M_PI / 180.0, *passing_in.odometry,
                                                 p.max_distance_m + p.lookahead_m + p.aim_m);
  }
  const PassingPlan pass = passing_.update(passing_in, grid);
  if (pass.started && hooks_.log) {
    char why[200];
    std::snprintf(why, sizeof why, "passing at t = %s s: the taught path is blocked %.2f m ahead; lane %.2f m to the %s", timeText(now).c_str(),
                  pass.blocked_ahead_m.value_or(0.0), std::abs(pass.lane_m), pass.lane_m > 0.0 ? "left" : "right");
    hooks_.log(why);
  }
  if (pass.ended && hooks_.log) hooks_.log("pass ended at t = " + timeText(now) + " s");
  if (pass.active) {
    goal_deg = pass.goal_deg;
    r.goal_deg = goal_deg;
    // The flows say "turned" while the robot turns into the lane on purpose: the speed is the confident
    // one (not p(straight)'s), within every other limit.
    double v = std::min({guidance.confident_speed, config_.passing.max_speed, safetySpeedLimit(devices_.lidar != nullptr, tracking.state, config_.safety)});
    if (recovery_.cautious()) v = std::min(v, config_.candidates.slow_speed);
    if (r.person_speed_limit) v = std::min(v, *r.person_speed_limit);
    r.wanted_speed = v;
  }
  r.passing = pass.active;
  r.passing_lane_m = pass.active ? std::optional(pass.lane_m) : std::nullopt;
  r.passing_lateral_m = pass.active ? std::optional(pass.lateral_m) : std::nullopt;
  if (scan_arrival_t_) r.scan_age_s = scanAge(now);
  in.scan_age_s = r.scan_age_s;
  in.scan_valid_fraction = r.scan_valid_fraction;
  const auto t3 = Stopwatch::now();
  const auto candidates = sampleCandidates(config_.candidates, current_,
                                           config_.candidates.follow_taught_speed ? std::optional(r.wanted_speed) : std::nullopt);
  in.slowest_speed = std::numeric_limits<double>::infinity();  // of the sets sampled (the supervisor's person_near)
  for (const Candidate& c : candidates) {
    if (c.v > 0.0) in.slowest_speed = std::min(in.slowest_speed, c.v);
  }
  CandidateChoice choice = chooseCandidate(candidates, grid, goal_deg, r.wanted_speed, config_.candidates.max_goal_deviation_deg, {},
                                           {config_.candidates.clearance_weight, config_.candidates.clearance_ref_m});
  // A bounded detour when the way towards the route stays blocked and tracking is confident.
  DetourInputs detour_in;
  detour_in.t_s = r.t;
  detour_in.odometry = odometry_;
  detour_in.confident = tracking.state == TrackingState::Tracking && tracking.tracked_flow &&
                        tracking.tracked_flow->flow.inliers >= config_.detour.min_inliers;
  // Nothing usable towards the route, whether or not anything is free; a back-off under way (stuck_recovery.hpp) holds the detour's clock.
  detour_in.blocked_towards_route = !choice.best && !recovery_.backingOff();
  detour_in.free_towards_route = choice.best.has_value();
  detour_in.route_clear = detour_route_clear_;
  detour_in.lost = tracking.state == TrackingState::Lost && !l.along;  // the baselines by odometry are never "lost"
  detour_in.bridged = bridging;  // round the obstacle by odometry, at most bridge.max_distance_m from the last confident match
  const DetourPlan detour = detour_.update(detour_in);
  if (detour.started && hooks_.log) hooks_.log("detour started at t = " + timeText(now) + " s: the way towards the route stayed blocked");
  if (detour.ended && hooks_.log) hooks_.log("detour ended at t = " + timeText(now) + " s: back on the route");
  if (detour.active) {
    r.wanted_speed = std::min(r.wanted_speed, config_.detour.max_speed);
    const DetourChoice motion = chooseDetourMotion(candidates, grid, detour_, detour, r.wanted_speed, config_.candidates, config_.detour, current_);
    if (motion.side != 0) detour_.chooseSide(motion.side);
    detour_route_clear_ = motion.lane_m && *motion.lane_m == 0.0;
    if (motion.motion == DetourMotion::BackOff) {
      detour_.startBackOff(detour.forward_m);
    } else {
      detour_.stopBackOff();
    }
    r.goal_deg = motion.goal_deg;
    choice = motion.choice;
  }
  // Stuck (stuck_recovery.hpp): back off to where the robot came from.
  RecoveryInputs recovery_in;
  recovery_in.t_s = r.t;
  recovery_in.odometry = odometry_;  // the newest valid sample (a ROS base hands each message out once)
  recovery_in.moving_candidate = choice.best.has_value();
  recovery_in.cornered = grid.blocked(0.0, 0.0) || choice.free == 0;
  recovery_in.suspended = paused_ || detour.active || (tracking.state == TrackingState::Lost && !l.along);
  const auto back_off = config_.recovery.enabled && scan_ && in.lidar_configured
                            ? backOffCandidate(grid, *scan_, config_.recovery, config_.candidates, current_)
                            : std::nullopt;
  recovery_in.way_back_free = back_off.has_value();
  const RecoveryPlan recovery = recovery_.update(recovery_in);
  if (recovery.started && hooks_.log) {
    char why[160];
    std::snprintf(why, sizeof why, "backing off at t = %s s: stuck for %.1f s with no candidate towards the goal (%d deg) free", timeText(now).c_str(),
                  recovery.stuck_s, static_cast<int>(std::lround(goal_deg)));
    hooks_.log(why);
  }
  if (recovery.ended && hooks_.log) {
    char what[96];
    std::snprintf(what, sizeof what, "back-off ended at t = %s s after %.2f m", timeText(now).c_str(), recovery.backed_off_m);
    hooks_.log(what);
  }
  if (recovery.backing_off) {
    choice.best = *back_off;
    r.goal_deg = 180.0;
  }
  // Nothing usable, and braking here would leave the robot in a moving obstacle's way: move out of it.
  bool evading = false;
  if (!choice.best && !grid.predicted.moving.empty()) {
    // Out of the way at the speed wanted before the passive-safety limit: standing still is what that limit wanted, and it would be met.
    const EvasionChoice evasion = evadeMoving(candidates, grid, current_, config_.candidates, unlimited_speed);
    if (evasion.best) {
      choice.best = evasion.best;
      evading = true;
      if (!evading_ && hooks_.log) {
        char why[160];
        std::snprintf(why, sizeof why, "evading at t = %s s: braking here would be met by a moving obstacle in %.1f s", timeText(now).c_str(),
                      *evasion.braking_conflict_s);
        hooks_.log(why);
      }
    }
  }
  evading_ = evading;
  r.evading = evading;
  r.backing_off = recovery.backing_off;
  bool turning = false;
  if (guidance.turn_on_spot && !bridging && !published_ && !detour.active && !recovery.backing_off) {
    // A taught turn on the spot (guidance.hpp): brake, then turn on the spot towards the taught heading.
    const double spot_goal_deg = std::clamp(guidance.feedforward_deg + r.heading_error_deg.value_or(0.0), -90.0, 90.0);
    if (auto turn = turnTowardsGoal(grid, spot_goal_deg, config_.candidates, current_)) {
      choice.best = *turn;
      turning = true;
    } else if (std::abs(spot_goal_deg) >= config_.candidates.turn_in_place_min_goal_deg && choice.best) {
      const auto& c = config_.candidates;
      choice.best->command = accelerationLimited(current_, {0.0, 0.0}, c.max_accel, c.max_turn_accel, c.control_period_s);  // still rolling: brake
    }
  }
  if (!detour.active && !choice.best) {
    if (auto turn = turnTowardsGoal(grid, goal_deg, config_.candidates, current_)) {
      choice.best = *turn;
      turning = true;
    }
  }
  if (turning && !turning_in_place_ && hooks_.log) {
    hooks_.log("turning on the spot at t = " + timeText(now) + " s: " +
               (guidance.turn_on_spot ? std::string("as taught (") + std::to_string(static_cast<int>(std::lround(guidance.feedforward_deg))) + " deg ahead)"
                                      : "no candidate towards the goal (" + std::to_string(static_cast<int>(std::lround(goal_deg))) + " deg) is free"));
  }
  turning_in_place_ = turning;
  r.detouring = detour.active;
  r.detour_lateral_m = detour.lateral_m;
  in.detouring = detour.active;
  r.timings_ms.candidates = msSince(t3);
  r.free_candidates = choice.free;
  r.usable_candidates = choice.usable;
  r.candidates = choice.total;
  in.free_candidates = choice.free;
  in.usable_candidates = choice.usable;
  in.have_candidate = choice.best.has_value();
  const Velocity drive = choice.best ? choice.best->command : Velocity{};
  if (!std::isfinite(drive.v) || !std::isfinite(drive.omega)) throw std::runtime_error("the planner produced a non-finite command");
  return drive;
}

// The moving-obstacle tracker sees each new scan once (placed by the odometry around its capture time);
// the grid then carries the moving ones predicted from now, in the robot frame of the newest odometry.
std::vector<MovingObstacle> RepeatLoop::trackMoving(ObstacleGrid& grid, drivers::Nanoseconds now) {
  if (!config_.moving.enabled) return {};
  const drivers::Nanoseconds taken = scan_->stamp_ns > 0 ? scan_->stamp_ns : *scan_arrival_t_;
  if (!moving_scan_t_ || taken != *moving_scan_t_) {
    const ScanMount mount{config_.grid.lidar_x_m, config_.grid.lidar_y_m, config_.grid.self_filter_radius_m, config_.grid.max_range_m};
    moving_.observeScan(seconds(taken), foregroundObjects(*scan_, mount, config_.moving.segment_gap_m, config_.moving.max_object_radius_m));
    moving_scan_t_ = taken;
  }
  if (!odometry_) return {};
  grid.predicted.moving = moving_.moving(seconds(now), *odometry_);
  grid.predicted.clearance_m = config_.grid.robot_radius_m + config_.grid.safety_margin_m;
  grid.predicted.prediction_margin_m = config_.moving.prediction_margin_m;
  grid.predicted.predict_s = std::min(config_.moving.predict_s, config_.candidates.horizon_s);
  return moving_.dynamic(seconds(now), *odometry_);
}

// Arrival: the published behaviour's stop before the end; ffi-vtr's end-of-route test on the last
// keyframe (the baselines by odometry arrive by odometry only); the bridge's or replay's odometry end.
bool RepeatLoop::arrivedNow(const Localised& l, const std::optional<BridgeGuidance>& bridge) {
  bool arrived = false;
  if (published_) {
    arrived = l.decide && published_->atEnd(l.tracking.tracked, route_.size());  // stop_keyframes_before_end before the last
  } else if (!by_odometry_) {
    arrived = arrival_.update(l.tracking, route_.size());
  }
  if ((bridge && bridge->at_end) || (l.along && l.along->path.at_end)) {
    arrived = true;
    arrived_by_odometry_ = true;
  }
  return arrived;
}

CycleRecord RepeatLoop::stepWithoutFrame(drivers::Nanoseconds now) {
  CycleRecord r;
  r.t = seconds(now);
  r.frames_dropped = devices_.camera.framesDropped();
  r.tracked = tracked_;
  SafetyInputs in;
  in.paused = paused_;
  in.camera_age_s = seconds(now - last_frame_t_.value_or(start_t_));
  if (last_frame_stamp_) in.camera_age_s = std::max(in.camera_age_s, seconds(now - *last_frame_stamp_));  // as old as its capture
  in.lidar_configured = devices_.lidar != nullptr;
  // No planning this cycle: what can stop it is the camera's age, the LiDAR's, a pause or a fault (not
  // "no candidate", which nothing was asked); a verdict to drive becomes a stop below.
  in.have_candidate = true;
  in.free_candidates = in.usable_candidates = 1;
  try {
    pollLidar(now);
  } catch (const std::exception& e) {
    in.fault = std::string(e.what());
  }
  if (scan_arrival_t_) in.scan_age_s = scanAge(now);
  r.scan_age_s = in.scan_age_s;
  SafetyDecision decision = superviseCycle(in, config_.safety);
  if (decision.drive) decision = {false, StopReason::CameraStale, "no camera frame this cycle"};  // never drive blind
  act(r, decision, {});
  return r;
}

RepeatOutcome RepeatLoop::run(const std::atomic<bool>* stop_requested) {
  RepeatOutcome outcome;
  start_t_ = devices_.clock.now();
  if (published_ && hooks_.log) {
    hooks_.log("repeat.method published (a baseline): one decision per " + std::to_string(config_.published.decision_every_frames) +
               " frames, K_g and K_g+" + std::to_string(config_.published.ahead_keyframes) + ", a dead band, the end " +
               std::to_string(config_.published.stop_keyframes_before_end) + " keyframes before the last");
  }
  if (by_odometry_ && hooks_.log) {
    hooks_.log(config_.method == RepeatMethod::OdometryReplay
                   ? "repeat.method odometry_replay (a baseline): no vision, pure pursuit of the taught odometry path on wheel odometry"
                   : "repeat.method bearnav (a baseline): the keyframe by odometry distance, the heading corrected by its flow");
  }
  if (!devices_.lidar && hooks_.log) {
    hooks_.log("no LiDAR (chosen): obstacle avoidance is off, speed capped at " + std::to_string(config_.safety.no_lidar_max_speed) + " m/s");
  }
  const auto timeout = std::chrono::milliseconds(static_cast<long>(std::lround(config_.safety.camera_timeout_s * 1000.0)));
  const auto stopBase = [&] {
    try {
      if (!shadow_) devices_.base.stop();
    } catch (const std::exception& e) {
      if (hooks_.log) hooks_.log(std::string("fault: stopping the base failed: ") + e.what());
    }
  };
  for (;;) {
    if (stop_requested && *stop_requested) {
      stopBase();
      outcome.status = RepeatStatus::Interrupted;
      break;
    }
    if (seconds(devices_.clock.now() - start_t_) > config_.max_duration_s) {
      stopBase();
      outcome.status = RepeatStatus::TimedOut;
      break;
    }
    CycleRecord record;
    try {
      drivers::TimedImage frame;
      // Wait at most until the newest frame seen becomes stale (its capture + camera_timeout_s), not a whole
      // timeout after a long cycle: a camera that stops is then noticed camera_timeout_s after its last
      // frame whatever the cycle cost (it was up to a cycle later: 0.27 s with a 0.12 s cycle).
      auto wait = timeout;
      if (last_frame_stamp_ && last_stop_ != StopReason::CameraStale) {  // once stopped for it, no hurry: poll at the timeout
        const double left_s = config_.safety.camera_timeout_s - seconds(devices_.clock.now() - *last_frame_stamp_);
        wait = std::clamp(std::chrono::milliseconds(static_cast<long>(std::ceil(left_s * 1000.0))), std::chrono::milliseconds(1), timeout);
      }
      const auto status = devices_.camera.read(frame, wait);
      const auto now = devices_.clock.now();
      if (status == drivers::ReadStatus::EndOfStream) {
        stopBase();
        outcome.status = RepeatStatus::EndOfStream;
        break;
      }
      if (status == drivers::ReadStatus::Error) {
        const std::string why = devices_.camera.lastError();
        throw std::runtime_error("camera " + devices_.camera.describe() + " failed" + (why.empty() ? "" : ": " + why));
      }
      if (status == drivers::ReadStatus::Timeout && last_frame_stamp_ && last_frame_t_ &&
          seconds(now - *last_frame_stamp_) < config_.safety.camera_timeout_s && seconds(now - *last_frame_t_) < config_.safety.camera_timeout_s) {
        // The wait ended before the newest frame went stale (a frame that arrived late, e.g. through ROS
        // under load, leaves a short wait): nothing to decide yet, wait on. Stepping here stopped the
        // robot for "blocked" on every scan (CI, 2026-12-17) and it never got going again.
        continue;
      }
      record = status == drivers::ReadStatus::Ok ? step(frame, now) : stepWithoutFrame(now);
    } catch (const std::exception& e) {
      // A fault outside the stages (a driver): stop first, then record it.
      stopBase();
      record = CycleRecord{};
      record.t = seconds(devices_.clock.now());
      record.tracked = tracked_;
      record.decision = Decision::Stop;
      record.stop_reason = StopReason::Fault;
      record.stop_detail = std::string("fault: ") + e.what();
      if (hooks_.log) hooks_.log(record.stop_detail);
      ++safety_stops_;
    }
    if (record.frame) ++outcome.frames;
    outcome.frames_dropped = record.frames_dropped;
    if (hooks_.telemetry) hooks_.telemetry(record);
    if (record.stop_reason == StopReason::Fault) {
      outcome.status = RepeatStatus::Fault;
      outcome.fault = record.stop_detail;
      break;
    }
    if (arrived_) {
      outcome.status = RepeatStatus::Arrived;
      if (arrived_by_odometry_) outcome.arrived_by_odometry_m = record.bridge_m;
      break;
    }
  }
  outcome.duration_s = seconds(devices_.clock.now() - start_t_);
  outcome.final_keyframe = tracked_;
  outcome.safety_stops = safety_stops_;
  return outcome;
}

}  // namespace ffi::repeat
