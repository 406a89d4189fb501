// ffi-repeat: repeat a taught route from a map file.
//   ffi-repeat --map MAP [--route NAME] --world WORLD [--scenario S]     closed loop in the simulator
//   ffi-repeat --map MAP --replay SESSION                                shadow mode on a recording
// Exit status: 0 arrived (shadow mode: the recording ended), 1 not arrived (timed out, interrupted),
// 2 bad input (map, configuration, options), 3 fault while driving (the base was stopped first).
#include <CLI/CLI.hpp>
#include <opencv2/core/utils/logger.hpp>

#include <csignal>
#ifdef FFI_HAVE_ROS
#include "ffi/ros/repeat_status_topics.hpp"
#include "ffi/ros/ros_robot.hpp"
#endif
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>

#include "ffi/cli/command_line.hpp"
#include "ffi/config/yaml_section.hpp"
#include "ffi/drivers/base_watchdog.hpp"
#include "ffi/mapformat/map_store.hpp"
#include "ffi/repeat/map_vision.hpp"
#include "ffi/repeat/repeat_loop.hpp"
#include "ffi/repeat/route_keyframes.hpp"
#include "ffi/repeat/odometry_replay.hpp"
#include "ffi/repeat/path_deviation.hpp"
#include "ffi/repeat/tracking_lag.hpp"
#include "ffi/robot/robot_factory.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

constexpr int kExitArrived = 0, kExitNotArrived = 1, kExitBadInput = 2, kExitFault = 3;

// The robot's geometry, where the driver knows it, replaces the configuration's.
void applyGeometry(ffi::repeat::RepeatConfig& config, const ffi::robot::RobotGeometry& g) {
  config.grid.robot_radius_m = g.radius_m;
  config.grid.lidar_x_m = g.lidar_x_m;
  config.grid.lidar_y_m = g.lidar_y_m;
  config.candidates.max_accel = g.max_accel;
  config.candidates.max_turn_accel = g.max_turn_accel;
  config.candidates.speed = std::min(config.candidates.speed, g.max_speed);
  config.candidates.max_speed = std::min(config.candidates.max_speed, g.max_speed);
  config.candidates.slow_speed = std::min(config.candidates.slow_speed, config.candidates.speed);
  config.candidates.max_turn_rate = std::min(config.candidates.max_turn_rate, g.max_turn_rate);
}

}  // namespace

int main(int argc, char** argv) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  const auto remappings = ffi::robot::takeRosRemappings(argc, argv);  // from:=to, for ROS
  CLI::App app{"ffi-repeat: drive a taught route from a map (.ffimap): in the simulator, on a ROS 1 robot, or in shadow mode on a recording"};
  std::string map_file, route, config_file, world_file, scenario, replay, out_dir = "repeat-output", features;
  unsigned seed = 1;
  std::vector<double> offset;
  double camera_stops_at = -1.0, lidar_stops_at = -1.0, replay_rate = 0.0, extra_latency = 0.0, compute_slowdown = 1.0, agent_delay = 0.0;
  bool no_lidar = false, frozen_time = false, config_reference = false, use_ros = false;
  std::string ros_config;
  app.add_option("--map", map_file, "map file");
  app.add_option("--route", route, "route (default: the map's only route or segment)");
  app.add_option("--config", config_file, "YAML configuration (repeat: and vision: sections)")->check(CLI::ExistingFile);
  app.add_option("--world", world_file, "simulator world: closed loop")->check(CLI::ExistingFile);
  app.add_option("--scenario", scenario, "scenario of the world");
  app.add_option("--seed", seed, "simulator seed")->capture_default_str();
  app.add_option("--start-offset", offset, "start LATERAL_M HEADING_DEG away from the taught start (simulator; within 5 m and 180 degrees)")
      ->expected(2)
      ->check(ffi::cli::finiteIn(-180.0, 180.0));
  app.add_option("--camera-stops-at", camera_stops_at, "fault injection: the simulated camera stops at this time (s)")->check(ffi::cli::finiteIn(0.0, 1e6));
  app.add_option("--lidar-stops-at", lidar_stops_at, "fault injection: the simulated LiDAR stops at this time (s)")->check(ffi::cli::finiteIn(0.0, 1e6));
  app.add_flag("--frozen-time", frozen_time,
               "simulator: do not charge the loop's compute time to simulated time (the default charges it, as a robot would see it)");
  app.add_option("--extra-latency", extra_latency, "simulator: extra delay of every command on top of the compute time (s)")
      ->capture_default_str()
      ->check(ffi::cli::finiteIn(0.0, 10.0));
  app.add_option("--compute-slowdown", compute_slowdown,
                 "simulator: charge the compute time this many times over, as on a computer that many times slower (>= 1)")
      ->capture_default_str()
      ->check(ffi::cli::finiteIn(1.0, 100.0));
  app.add_option("--agent-delay", agent_delay,
                 "simulator: every person or moving obstacle starts up to this many seconds late, drawn from --seed (varies encounters; soak runs)")
      ->capture_default_str()
      ->check(ffi::cli::finiteIn(0.0, 3600.0));
  app.add_flag("--ros", use_ros, "repeat on a ROS 1 robot: camera, LiDAR and odometry from topics, cmd_vel out (docs/ros.md)");
  app.add_option("--ros-config", ros_config, "ROS robot file: topics, body and limits (samples/ros/ros.yaml; default: its defaults)")
      ->check(CLI::ExistingFile);
  app.add_option("--replay", replay, "a recorded session: shadow mode (nothing is commanded)")->check(CLI::ExistingFile);
  app.add_option("--replay-rate", replay_rate, "replay speed: 1 recorded rate, 0 as fast as possible")
      ->capture_default_str()
      ->check(ffi::cli::finiteIn(0.0, 1000.0));
  app.add_option("--features", features, "check the feature backend (must match the map's)");
  app.add_flag("--no-lidar", no_lidar, "repeat without a LiDAR: no obstacle avoidance, speed capped at repeat.safety.no_lidar_max_speed");
  app.add_flag("--config-reference", config_reference, "print every vision and repeat parameter (default, unit, range, meaning) as Markdown and exit");
  app.add_option("-o,--out", out_dir, "folder for telemetry.jsonl, config.yaml, repeat.log, summary.json")->capture_default_str();
  if (const auto exit_code = ffi::cli::parseCommandLine(app, argc, argv)) return *exit_code;
  if (!offset.empty() && std::abs(offset[0]) > 5.0) {
    std::cerr << "ffi-repeat: --start-offset " << offset[0] << " m is more than 5 m from the taught start (the lateral offset is in metres, the heading in degrees)\n";
    return kExitBadInput;
  }
  if (config_reference) {
    std::cout << "| key | default | unit | range | meaning |\n|---|---|---|---|---|\n" << ffi::vision::visionConfigMarkdown() << ffi::repeat::repeatConfigMarkdown();
    return 0;
  }
  if (map_file.empty()) {
    std::cerr << "ffi-repeat: --map is required (see --help)\n";
    return kExitBadInput;
  }
  if ((world_file.empty() ? 0 : 1) + (replay.empty() ? 0 : 1) + (use_ros ? 1 : 0) != 1) {
    std::cerr << "ffi-repeat: give one of --world (simulator), --ros (a ROS 1 robot) or --replay SESSION (shadow mode)\n";
    return kExitBadInput;
  }
  if (!ros_config.empty() && !use_ros) {
    std::cerr << "ffi-repeat: --ros-config needs --ros\n";
    return kExitBadInput;
  }
  if (!remappings.empty() && !use_ros) {
    std::cerr << "ffi-repeat: " << remappings.front().first << ":=" << remappings.front().second
              << " is a ROS remapping, which needs --ros (or a mistyped option)\n";
    return kExitBadInput;
  }
#ifdef FFI_HAVE_ROS
  ffi::ros1::registerRosRobot();
#endif
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  // Everything that can be refused is checked before anything moves.
  ffi::repeat::RepeatConfig config;
  std::unique_ptr<ffi::mapformat::MapStore> map;
  std::unique_ptr<ffi::repeat::RouteKeyframes> keyframes;
  std::unique_ptr<ffi::vision::FeatureExtractor> extractor;
  std::unique_ptr<ffi::robot::RobotConnection> robot;
  ffi::robot::RosRobot ros_spec;
  try {
    YAML::Node user_yaml;
    if (!config_file.empty()) {
      user_yaml = ffi::config::loadYamlFile(config_file);
      config = ffi::repeat::repeatConfigFromYaml(user_yaml, config_file);
    }
    if (no_lidar) config.safety.use_lidar = false;
    map = std::make_unique<ffi::mapformat::MapStore>(ffi::mapformat::MapStore::open(map_file));
    if (!features.empty() && features != map->info().features.name) {
      std::cerr << "ffi-repeat: the map was built with " << map->info().features.name << " features, not " << features << "\n";
      return kExitBadInput;
    }
    config.vision = ffi::repeat::visionForMap(config.vision, user_yaml, map->info(), map_file);
    keyframes = std::make_unique<ffi::repeat::RouteKeyframes>(*map, route);
    if (!world_file.empty()) {
      ffi::robot::SimulatorRobot spec;
      spec.world = world_file;
      spec.scenario = scenario;
      spec.seed = seed;
      spec.charge_compute_time = !frozen_time;
      spec.extra_latency_s = extra_latency;
      spec.compute_slowdown = compute_slowdown;
      spec.agent_delay_max_s = agent_delay;
      // The taught start is the first keyframe's ground truth where the map has it (placing the simulated
      // robot; the loop never sees it).
      if (const auto& g = keyframes->header(0).ground_truth) {
        ffi::sim::Pose start{g->x, g->y, g->theta};
        if (!offset.empty()) {
          start.x += -std::sin(start.theta) * offset[0];
          start.y += std::cos(start.theta) * offset[0];
          start.theta += offset[1] * M_PI / 180.0;
        }
        spec.start = start;
      } else if (!offset.empty()) {
        std::cerr << "ffi-repeat: --start-offset needs a map with ground truth at its first keyframe (a simulator-taught map)\n";
        return kExitBadInput;
      }
      if (camera_stops_at >= 0) spec.camera_stops_at_s = camera_stops_at;
      if (lidar_stops_at >= 0) spec.lidar_stops_at_s = lidar_stops_at;
      robot = ffi::robot::openRobot(spec);
    } else if (use_ros) {
      if (!ros_config.empty()) ros_spec = ffi::robot::loadRosRobot(ros_config);
      ros_spec.remappings = remappings;
      robot = ffi::robot::openRobot(ros_spec);
    } else {
      robot = ffi::robot::openRobot(ffi::robot::ReplayRobot{replay, replay_rate});
    }
    if (const auto geometry = robot->geometry()) applyGeometry(config, *geometry);
    if (config.safety.use_lidar && !robot->lidar()) {
      throw ffi::config::ConfigError(robot->describe() + " has no LiDAR: give --no-lidar to repeat without obstacle avoidance");
    }
    if (!robot->base()) throw ffi::config::ConfigError(robot->describe() + " has no base to drive");
    ffi::repeat::validate(config);
    if (config.method == ffi::repeat::RepeatMethod::OdometryReplay || config.method == ffi::repeat::RepeatMethod::Bearnav) {
      ffi::repeat::OdometryReplay::checkRoute(*keyframes);  // one segment only: bad input, before anything moves
    }
    extractor = ffi::vision::makeExtractor(config.vision);
    ffi::repeat::checkExtractorForMap(extractor->identity(), map->info(), map_file);
    keyframes->verifyAll();  // a damaged keyframe is refused here, before anything moves
  } catch (const std::exception& e) {
    std::cerr << "ffi-repeat: " << e.what() << "\n";
    return kExitBadInput;
  }

  std::filesystem::create_directories(out_dir);
  const auto path = [&](const char* name) { return (std::filesystem::path(out_dir) / name).string(); };
  {
    // Exactly what runs: after the map's descriptor settings and the robot's geometry were applied.
    YAML::Emitter yaml;
    yaml << ffi::repeat::toYaml(config);
    std::ofstream(path("config.yaml")) << "# effective ffi-repeat configuration (what ran)\n" << yaml.c_str() << "\n";
  }
  std::ofstream telemetry(path("telemetry.jsonl")), log(path("repeat.log"));
  std::mutex log_mutex;  // the base watchdog logs from its own thread
  const auto logLine = [&](const std::string& line) {
    std::lock_guard lock(log_mutex);
    log << line << "\n" << std::flush;
    std::cerr << line << "\n";
  };
  ffi::sim::Simulation* sim = robot->simulation();
  // The closest the footprint came to a surface; none in a world without surfaces within reach (the
  // simulator's 1e9 m then is a sentinel, never a clearance to print).
  std::optional<double> min_clearance;
  // Evaluation in the simulator: the tracked keyframe against the one nearest the true pose.
  std::vector<std::optional<ffi::repeat::TruePose>> keyframe_truth;
  for (std::size_t i = 0; i < keyframes->size(); ++i) {
    const auto& g = keyframes->header(i).ground_truth;
    keyframe_truth.push_back(g ? std::optional(ffi::repeat::TruePose{g->x, g->y, g->theta}) : std::nullopt);
  }
  // ... and the true position against the taught path (the keyframes' true positions).
  std::vector<std::array<double, 2>> taught_path;
  for (const auto& k : keyframe_truth) {
    if (k) taught_path.push_back({(*k)[0], (*k)[1]});
  }
  ffi::repeat::PathDeviationMeter deviation_meter(std::move(taught_path));
  ffi::repeat::TrackingLagMeter lag_meter(std::move(keyframe_truth));
  // Safety stops counted by reason, once per stop (consecutive cycles stopped for one reason are one stop).
  std::map<std::string, int> stops_by_reason;
  ffi::repeat::StopReason previous_stop = ffi::repeat::StopReason::None;
  [[maybe_unused]] bool paused_by_operator = false;
  ffi::repeat::RepeatHooks hooks;
  hooks.telemetry = [&](ffi::repeat::CycleRecord r) {
    if (sim) {  // evaluation only: written next to what the loop decided, never read by it
      const auto p = sim->truePose();
      r.ground_truth = ffi::repeat::GroundTruthSample{p.x, p.y, p.theta, sim->clearance()};
      if (const double c = r.ground_truth->clearance_m; std::isfinite(c) && c < 1e8) min_clearance = std::min(min_clearance.value_or(c), c);
      if (r.frame) lag_meter.add(r.tracked, p.x, p.y, p.theta);
      deviation_meter.add(p.x, p.y);
    }
    if (r.decision == ffi::repeat::Decision::Stop && r.stop_reason != previous_stop) ++stops_by_reason[ffi::repeat::toString(r.stop_reason)];
    previous_stop = r.decision == ffi::repeat::Decision::Stop ? r.stop_reason : ffi::repeat::StopReason::None;
    telemetry << ffi::repeat::toJson(r).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n" << std::flush;
  };
  hooks.log = logLine;
  [[maybe_unused]] ffi::repeat::RepeatLoop* running_loop = nullptr;  // set once the loop exists (pause requests reach it)
#ifdef FFI_HAVE_ROS
  // On a ROS robot: the status, the chosen path and the pause input (ffi/ros/repeat_status_topics.hpp).
  std::unique_ptr<ffi::ros1::RepeatStatusTopics> ros_status;
  if (use_ros) {
    ros_status = std::make_unique<ffi::ros1::RepeatStatusTopics>(
        ffi::ros1::RosNode::start(ros_spec.node_name),
        ffi::ros1::RepeatStatusTopicNames{ros_spec.status_topic, ros_spec.path_topic, ros_spec.pause_topic, ros_spec.base_frame}, robot->robotName());
    hooks.telemetry = [&, write = hooks.telemetry](const ffi::repeat::CycleRecord& r) {
      write(r);
      ffi::ros1::RepeatStatus s;
      s.route = keyframes->name();
      s.tracked = r.tracked;
      s.keyframes = keyframes->size();
      s.state = r.state ? ffi::repeat::toString(*r.state) : "";
      s.decision = ffi::repeat::toString(r.decision);
      s.stop_reason = ffi::repeat::toString(r.stop_reason);
      s.stop_detail = r.stop_detail;
      s.fault = r.stop_reason == ffi::repeat::StopReason::Fault;
      s.v = r.command.v;
      s.omega = r.command.omega;
      s.inliers = r.trackedInliers();
      s.p_straight = r.probability[0];
      s.detouring = r.detouring;
      s.frames_dropped = r.frames_dropped;
      ros_status->publish(s, config.candidates.horizon_s);
      if (running_loop) {
        const bool pause = ros_status->pauseRequested();
        if (pause != paused_by_operator) logLine(pause ? "paused by the operator (" + ros_spec.pause_topic + ")" : "resumed by the operator");
        paused_by_operator = pause;
        running_loop->setPaused(pause);
      }
    };
  }
#endif

  // On a real-time robot a watchdog thread stops the base when the loop stops commanding it.
  std::unique_ptr<ffi::drivers::BaseWatchdog> watchdog;
  ffi::drivers::Base* base = robot->base();
  if (robot->realTime()) {
    watchdog = std::make_unique<ffi::drivers::BaseWatchdog>(
        *base, std::chrono::milliseconds(static_cast<long>(config.safety.command_timeout_s * 1000.0)),
        [&](std::chrono::milliseconds since) { logLine("watchdog: no command for " + std::to_string(since.count()) + " ms: base stopped"); });
    base = watchdog.get();
  }
  const bool shadow = !robot->drivesABase();
  const std::string backend = map->info().features.name;
  const ffi::vision::FeatureExtractor::Runtime features_runtime = extractor->runtime();
  if (!features_runtime.note.empty()) std::cerr << "ffi-repeat: " << features_runtime.note << "\n";
  std::cout << "repeating route '" << keyframes->name() << "' (" << keyframes->size() << " keyframes) with " << backend << " features"
            << (features_runtime.engine.empty() ? "" : " (network on " + features_runtime.engine + ")") << " on "
            << robot->robotName() << (shadow ? " (shadow mode)" : "") << (sim && !frozen_time ? ", compute time charged to simulated time" : "")
            << "\n";
  nlohmann::json summary = {{"map", map_file}, {"route", keyframes->name()}, {"keyframes", keyframes->size()}, {"features", backend},
                            {"features_engine", features_runtime.engine}, {"driver", robot->describe()}};
  ffi::repeat::RepeatOutcome outcome;
  try {
    ffi::repeat::RepeatLoop loop(*keyframes, *extractor, config, {robot->camera(), config.safety.use_lidar ? robot->lidar() : nullptr, *base, robot->clock()},
                                 hooks, shadow);
    running_loop = &loop;
    outcome = loop.run(&g_stop);
    running_loop = nullptr;
  } catch (const std::exception& e) {
    running_loop = nullptr;
    base->stop();
    logLine(std::string("fault: ") + e.what());
    outcome.status = ffi::repeat::RepeatStatus::Fault;
    outcome.fault = e.what();
  }
  watchdog.reset();
  if (sim) {
    sim->advanceTo(sim->time() + 1.0);  // let the robot come to rest
    const auto& last = keyframes->header(keyframes->size() - 1);
    const ffi::sim::Vec2 taught_end = last.ground_truth ? ffi::sim::Vec2{last.ground_truth->x, last.ground_truth->y} : sim->world().teach_path.back();
    const auto p = sim->truePose();
    const double end_distance = std::hypot(p.x - taught_end.x, p.y - taught_end.y);
    if (std::isfinite(end_distance)) summary["end_point_distance_m"] = end_distance;  // absent: not measured
    summary["collisions"] = sim->collisions();
    if (min_clearance) summary["min_clearance_m"] = *min_clearance;
    summary["final_pose"] = {{"x", p.x}, {"y", p.y}, {"theta", p.theta}};
    summary["compute_time_charged"] = !frozen_time;
    if (const auto lag = lag_meter.summary(); lag.frames > 0) {
      summary["tracking_within_2_keyframes"] = lag.within_fraction;
      summary["tracking_max_ahead_keyframes"] = lag.max_ahead;
      summary["tracking_max_behind_keyframes"] = lag.max_behind;
      summary["tracking_mean_abs_lag_keyframes"] = lag.mean_abs_lag;
      summary["tracking_within_2_keyframes_by_position"] = lag.position_within_fraction;
      std::printf("tracking: within 2 keyframes of the nearest pose on %.1f %% of frames (at most %d ahead, %d behind; by position alone %.1f %%)\n",
                  100.0 * lag.within_fraction, lag.max_ahead, lag.max_behind, 100.0 * lag.position_within_fraction);
    }
    if (const auto dev = deviation_meter.summary(); dev.samples > 0) {
      summary["lateral_rmse_m"] = dev.rmse_m;
      summary["lateral_max_m"] = dev.max_m;
      std::printf("lateral deviation from the taught path: RMSE %.3f m, max %.3f m\n", dev.rmse_m, dev.max_m);
    }
    const auto metres = [](double v, const char* format) {
      char text[32];
      std::snprintf(text, sizeof text, format, v);
      return std::string(text);
    };
    const std::string distance_text = std::isfinite(end_distance) ? metres(end_distance, "%.3f m") : "not measured (the simulated pose is not finite)";
    const std::string clearance_text = min_clearance ? metres(*min_clearance, "%.2f m") : "not measured (no surface within reach)";
    std::printf("end-point distance: %s (collisions %d, min clearance %s)\n", distance_text.c_str(), sim->collisions(), clearance_text.c_str());
  }
  if (shadow) summary["shadow"] = true;
  summary["status"] = ffi::repeat::toString(outcome.status);
  summary["frames"] = outcome.frames;
  summary["frames_dropped"] = outcome.frames_dropped;
  summary["duration_s"] = outcome.duration_s;
  summary["decisions_per_s"] = outcome.duration_s > 0 ? outcome.frames / outcome.duration_s : 0.0;
  summary["taught_duration_s"] = keyframes->taughtDurationS();
  if (keyframes->taughtDurationS() > 0) summary["duration_ratio"] = outcome.duration_s / keyframes->taughtDurationS();
  summary["final_keyframe"] = outcome.final_keyframe;
  summary["safety_stops"] = outcome.safety_stops;
  summary["safety_stops_by_reason"] = stops_by_reason;
  // How arrival was declared: "images" (the end-of-route test on the last keyframe) or "odometry" (the
  // bridge, over arrived_by_odometry_m since the last confident match).
  if (outcome.status == ffi::repeat::RepeatStatus::Arrived) {
    summary["arrival"] = outcome.arrived_by_odometry_m ? "odometry" : "images";
    if (outcome.arrived_by_odometry_m) summary["arrived_by_odometry_m"] = *outcome.arrived_by_odometry_m;
  }
  if (!outcome.fault.empty()) summary["fault"] = outcome.fault;
  std::ofstream(path("summary.json")) << summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  std::cout << "status: " << ffi::repeat::toString(outcome.status) << " after " << outcome.frames << " frames (" << outcome.frames_dropped
            << " dropped), " << outcome.duration_s << " s; tracked keyframe " << outcome.final_keyframe << " of " << keyframes->size() - 1
            << "\nwrote " << out_dir << "/{summary.json, telemetry.jsonl, config.yaml, repeat.log}; pictures: ffi-map telemetry " << out_dir
            << " -o plot.png --map " << map_file << "\n";
  if (outcome.status == ffi::repeat::RepeatStatus::Fault) return kExitFault;
  if (outcome.status == ffi::repeat::RepeatStatus::Arrived) return kExitArrived;
  return shadow ? kExitArrived : kExitNotArrived;  // shadow mode: the recording was evaluated
}
