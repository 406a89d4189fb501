// ffi-sim-ros: the simulator behind ROS 1 topics, as a robot's own drivers would publish them. Try
// ffi-teach --ros and ffi-repeat --ros without a robot, or test the bridge closed loop:
//   ffi-sim-ros --world office.yaml --operator         the scripted operator drives the teach path with
//                                                       cmd_vel (a joystick), then the bridge exits
//   ffi-sim-ros --world office.yaml                    the base follows whatever cmd_vel says
// Time is the wall clock: the world moves on while the consumers compute (their compute time is
// charged as on a robot). Stamps are ROS time: the wall clock's, or with --clock the simulated time it
// publishes on /clock (for nodes started with /use_sim_time true). Ground truth goes only into --report, for evaluation.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/core/utils/logger.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <iostream>
#include <thread>

#include "ffi/cli/command_line.hpp"
#include "ffi/robot/robot_factory.hpp"
#include "ffi/ros/robot_side_topics.hpp"
#include "ffi/sim/scripted_operator.hpp"

namespace {
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  auto remappings = ffi::robot::takeRosRemappings(argc, argv);
  CLI::App app{"ffi-sim-ros: the simulator as a ROS 1 robot (camera Image and CompressedImage, CameraInfo, LaserScan, Odometry out; cmd_vel in)"};
  std::string world_file, scenario, ros_config, report_file;
  unsigned seed = 1;
  std::vector<int> path_part;
  std::vector<double> offset;
  double camera_stops_at = -1.0, lidar_stops_at = -1.0, duration = 0.0, camera_rate = 0.0, wait_s = 10.0;
  int wait_subscribers = 0;
  bool drive_operator = false, publish_clock = false;
  app.add_option("--world", world_file, "simulator world (YAML)")->required()->check(CLI::ExistingFile);
  app.add_option("--scenario", scenario, "scenario of the world");
  app.add_option("--seed", seed, "simulator seed")->capture_default_str();
  app.add_option("--path-part", path_part, "only waypoints FIRST..LAST of the teach path: the robot starts at FIRST")->expected(2);
  app.add_option("--start-offset", offset, "start LATERAL_M HEADING_DEG away from the start")->expected(2)->check(ffi::cli::finiteIn(-180.0, 180.0));
  app.add_option("--camera-rate", camera_rate, "override the world's camera rate (Hz)")->check(ffi::cli::finiteIn(0.1, 200.0));
  app.add_flag("--operator", drive_operator, "the scripted operator drives the teach path, publishing cmd_vel as a joystick would; exit at its end");
  app.add_option("--camera-stops-at", camera_stops_at, "fault injection: the camera publishes nothing after this time (s)")->check(ffi::cli::finiteIn(0.0, 1e6));
  app.add_option("--lidar-stops-at", lidar_stops_at, "fault injection: the LiDAR publishes nothing after this time (s)")->check(ffi::cli::finiteIn(0.0, 1e6));
  app.add_option("--duration", duration, "stop after this many seconds (0: until Ctrl-C, or the operator's end)")
      ->capture_default_str()
      ->check(ffi::cli::finiteIn(0.0, 1e6));
  app.add_option("--wait-for-subscribers", wait_subscribers, "start the clock once this many nodes subscribe to the camera (raw and compressed together)")
      ->capture_default_str();
  app.add_option("--wait-timeout", wait_s, "give up waiting for subscribers after this long (s)")->capture_default_str()->check(ffi::cli::finiteIn(0.0, 3600.0));
  app.add_flag("--clock", publish_clock,
               "publish simulated time on /clock (for nodes with /use_sim_time true; it starts at 1 s) and stamp with it, instead of the wall clock's ROS time");
  app.add_option("--ros-config", ros_config, "ROS robot file: the topic names (samples/ros/ros.yaml)")->check(CLI::ExistingFile);
  app.add_option("--report", report_file, "write the run's ground truth here at the end (JSON: final pose, collisions, clearance, timings)");
  if (const auto exit_code = ffi::cli::parseCommandLine(app, argc, argv)) return *exit_code;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  try {
    ffi::robot::RosRobot topics_spec;
    if (!ros_config.empty()) topics_spec = ffi::robot::loadRosRobot(ros_config);
    ffi::robot::SimulatorRobot spec;
    spec.world = world_file;
    spec.scenario = scenario;
    spec.seed = seed;
    if (camera_rate > 0) spec.camera_rate_hz = camera_rate;
    if (!path_part.empty()) spec.path_part = std::pair{path_part[0], path_part[1]};
    if (camera_stops_at >= 0) spec.camera_stops_at_s = camera_stops_at;
    if (lidar_stops_at >= 0) spec.lidar_stops_at_s = lidar_stops_at;
    if (!offset.empty()) {
      // The start of the (part of the) teach path, moved sideways and turned.
      auto probe = ffi::robot::openRobot(spec);
      auto start = probe->simulation()->truePose();
      start.x += -std::sin(start.theta) * offset[0];
      start.y += std::cos(start.theta) * offset[0];
      start.theta += offset[1] * M_PI / 180.0;
      spec.start = start;
    }
    auto robot = ffi::robot::openRobot(spec);
    ffi::sim::Simulation& sim = *robot->simulation();

    auto& node = ffi::ros1::RosNode::start("ffi_sim", topics_spec.master_timeout_s, remappings);
    ffi::ros1::RobotSideTopicNames names;
    names.image_topic = topics_spec.image_topic;
    names.camera_info_topic = topics_spec.camera_info_topic;
    names.scan_topic = topics_spec.scan_topic;
    names.odom_topic = topics_spec.odom_topic;
    names.cmd_topic = topics_spec.cmd_topic;
    names.base_frame = topics_spec.base_frame;
    ffi::ros1::RobotSideTopics topics(node, names);
    ffi::ros1::RosCommandListener commands(node, topics_spec.cmd_topic);

    const auto wait_start = std::chrono::steady_clock::now();
    while (topics.imageSubscribers() < wait_subscribers && !g_stop) {
      if (std::chrono::steady_clock::now() - wait_start > std::chrono::duration<double>(wait_s)) {
        std::cerr << "ffi-sim-ros: only " << topics.imageSubscribers() << " of " << wait_subscribers << " camera subscribers after " << wait_s << " s\n";
        return 2;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    std::cerr << "ffi-sim-ros: " << robot->robotName() << " on " << names.image_topic << ", " << names.scan_topic << ", " << names.odom_topic
              << " (cmd_vel: " << topics_spec.cmd_topic << ")" << (drive_operator ? "; the operator drives the teach path" : "") << "\n";

    ffi::sim::ScriptedOperator op(sim.world().teach_path);
    const auto intrinsics = robot->camera().intrinsics();
    const auto wall0 = std::chrono::steady_clock::now();
    // ROS time of simulated time 0: now on the wall clock, or 1 s on our own /clock (0 means "no time yet").
    const ffi::msg::Nanoseconds ros0 = publish_clock ? 1'000'000'000 : topics.rosNow();
    const auto sim0 = sim.time();
    double next_operator = 0.0, next_odom = 0.0, operator_done_at = -1.0;
    double last_frame_t = -1.0, last_motion_command_t = -1.0, min_clearance = 1e9;
    int frames = 0, scans = 0, commands_received = 0, zero_commands_after_motion = 0;
    const auto stamp = [&](ffi::msg::Nanoseconds sim_ns) { return ros0 + sim_ns - static_cast<ffi::msg::Nanoseconds>(sim0 * 1e9); };
    for (int tick = 1; !g_stop; ++tick) {
      const double t = sim0 + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      if (duration > 0 && t - sim0 > duration) break;
      for (const auto& c : commands.take()) {
        robot->base()->command(c.v, c.omega);
        ++commands_received;
        if (c.v != 0.0 || c.omega != 0.0) {
          last_motion_command_t = sim.time();
          zero_commands_after_motion = 0;
        } else {
          ++zero_commands_after_motion;
        }
      }
      sim.advanceTo(t);
      if (publish_clock) topics.publishClock(stamp(static_cast<ffi::msg::Nanoseconds>(sim.time() * 1e9)));
      ffi::msg::TimedImage frame;
      if (robot->camera().read(frame, std::chrono::milliseconds(0)) == ffi::drivers::ReadStatus::Ok) {
        last_frame_t = frame.stamp_ns / 1e9;
        frame.stamp_ns = stamp(frame.stamp_ns);
        topics.publishImage(frame);
        if (intrinsics) topics.publishCameraInfo(*intrinsics, frame.stamp_ns);
        ++frames;
      }
      ffi::msg::LaserScan scan;
      while (robot->lidar()->read(scan, std::chrono::milliseconds(0)) == ffi::drivers::ReadStatus::Ok) {
        scan.stamp_ns = stamp(scan.stamp_ns);
        topics.publishScan(scan);
        ++scans;
      }
      if (t >= next_odom) {
        if (auto o = robot->base()->odometry()) {
          o->stamp_ns = stamp(o->stamp_ns);
          topics.publishOdometry(*o);
        }
        next_odom = t + 0.02;  // 50 Hz, as a typical base publishes
      }
      if (drive_operator && t >= next_operator) {
        next_operator = t + 0.05;  // a joystick at 20 Hz
        const auto cmd = op.next(sim.truePose());
        if (cmd.done) {
          topics.publishOperatorCommand(0.0, 0.0);
          if (operator_done_at < 0) operator_done_at = t;
          if (t - operator_done_at > 1.0) break;  // at rest, and the last frames are out
        } else {
          topics.publishOperatorCommand(cmd.v, cmd.omega);
        }
      }
      min_clearance = std::min(min_clearance, sim.clearance());
      std::this_thread::sleep_until(wall0 + std::chrono::microseconds(5000L * tick));
    }
    const auto p = sim.truePose();
    nlohmann::json report = {{"world", world_file},
                             {"scenario", scenario},
                             {"seed", seed},
                             {"sim_time_s", sim.time() - sim0},
                             {"final_pose", {{"x", p.x}, {"y", p.y}, {"theta", p.theta}}},
                             {"teach_path_end", {{"x", sim.world().teach_path.back().x}, {"y", sim.world().teach_path.back().y}}},
                             {"distance_m", sim.distanceTravelled()},
                             {"collisions", sim.collisions()},
                             {"min_clearance_m", min_clearance < 1e8 ? nlohmann::json(min_clearance) : nlohmann::json()},  // null: no surface within reach
                             {"frames_published", frames},
                             {"scans_published", scans},
                             {"commands_received", commands_received},
                             {"last_frame_s", last_frame_t - sim0},
                             {"last_motion_command_s", last_motion_command_t < 0 ? nlohmann::json() : nlohmann::json(last_motion_command_t - sim0)},
                             {"zero_commands_after_last_motion", zero_commands_after_motion},
                             {"operator_done", operator_done_at >= 0}};
    if (!report_file.empty()) std::ofstream(report_file) << report.dump(2) << "\n";
    std::cerr << "ffi-sim-ros: " << frames << " frames, " << scans << " scans, " << commands_received << " commands in " << sim.time() - sim0
              << " s; at (" << p.x << ", " << p.y << "), " << sim.collisions() << " collision(s)\n";
  } catch (const std::exception& e) {
    std::cerr << "ffi-sim-ros: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
