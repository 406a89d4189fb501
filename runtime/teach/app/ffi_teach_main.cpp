// ffi-teach: record a teach session from a driver.
//   ffi-teach --world WORLD [--scenario S] -o teach.ffisession     the simulator; its scripted operator drives
//   ffi-teach --camera SOURCE -o teach.ffisession                  a camera (device, video, image folder)
//   ffi-teach --ros [--ros-config ros.yaml] -o teach.ffisession    a ROS 1 robot driven by its operator's
//                                                                  joystick (cmd_vel is recorded, not sent)
#include <CLI/CLI.hpp>
#include <opencv2/core/utils/logger.hpp>

#include <unistd.h>

#include <csignal>
#include <iostream>
#include <memory>
#include <thread>
#ifdef FFI_HAVE_ROS
#include "ffi/ros/ros_drivers.hpp"
#include "ffi/ros/ros_robot.hpp"
#endif

#include "ffi/cli/command_line.hpp"
#include "ffi/mapformat/errors.hpp"
#include "ffi/robot/robot_factory.hpp"
#include "ffi/sim/scripted_operator.hpp"
#include "ffi/teach/teach_recorder.hpp"
#include "ffi/vision/orb_extractor.hpp"

namespace {
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  const auto remappings = ffi::robot::takeRosRemappings(argc, argv);  // from:=to, for ROS
  CLI::App app{"ffi-teach: record a teach session (camera, LiDAR, odometry, commands) into a .ffisession file"};
  std::string world_file, scenario, camera_source, output = "teach.ffisession", ros_config;
  bool use_ros = false;
  unsigned seed = 1;
  double rate = 0.0;
  bool force = false;
  std::vector<int> path_part;
  ffi::teach::TeachConfig config;
  app.add_option("--world", world_file, "simulator world (YAML): the scripted operator drives its teach path")->check(CLI::ExistingFile);
  app.add_option("--scenario", scenario, "scenario of the world");
  app.add_option("--seed", seed, "simulator seed")->capture_default_str();
  app.add_option("--camera", camera_source, "camera: device index, /dev/videoN, video file or image folder");
  app.add_flag("--ros", use_ros, "a ROS 1 robot: camera, LiDAR, odometry and the operator's cmd_vel from topics (docs/ros.md); Ctrl-C ends the session");
  app.add_option("--ros-config", ros_config, "ROS robot file: topics, body and limits (samples/ros/ros.yaml; default: its defaults)")
      ->check(CLI::ExistingFile);
  app.add_option("--camera-rate", rate, "override the simulated camera rate (Hz)")->check(ffi::cli::finiteIn(0.1, 200.0));
  app.add_option("-o,--output", output, "session file to write")->capture_default_str();
  app.add_option("--encoding", config.encoding, "frame encoding: jpeg (83 to 92 kB per simulated 640x480 frame at quality 85) or png (lossless, about 7x larger)")
      ->check(CLI::IsMember({"png", "jpeg"}))
      ->capture_default_str();
  app.add_option("--jpeg-quality", config.jpeg_quality, "JPEG quality of recorded frames")->check(CLI::Range(1, 100))->capture_default_str();
  app.add_option("--max-duration", config.max_duration_s, "stop after this many seconds")->capture_default_str()->check(ffi::cli::finiteIn(0.1, 86400.0));
  app.add_flag("--force", force, "replace an existing session file");
  app.add_option("--path-part", path_part, "drive only waypoints FIRST..LAST of the world's teach path (0-based, inclusive): one segment of a multi-segment route")
      ->expected(2);
  if (const auto exit_code = ffi::cli::parseCommandLine(app, argc, argv)) return *exit_code;
  if ((world_file.empty() ? 0 : 1) + (camera_source.empty() ? 0 : 1) + (use_ros ? 1 : 0) != 1) {
    std::cerr << "ffi-teach: give one of --world (simulator), --camera SOURCE or --ros (a ROS 1 robot)\n";
    return 2;
  }
  if (!ros_config.empty() && !use_ros) {
    std::cerr << "ffi-teach: --ros-config needs --ros\n";
    return 2;
  }
  if (!remappings.empty() && !use_ros) {
    std::cerr << "ffi-teach: " << remappings.front().first << ":=" << remappings.front().second
              << " is a ROS remapping, which needs --ros (or a mistyped option)\n";
    return 2;
  }
#ifdef FFI_HAVE_ROS
  ffi::ros1::registerRosRobot();
#endif
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    ffi::mapformat::SessionInfo info;
    ffi::mapformat::SessionWriterOptions options;
    options.overwrite = force;
    ffi::vision::OrbExtractor checker;  // only counts features for the warnings
    ffi::teach::TeachStatus status;
    // On a terminal the status line is rewritten in place; into a log, one line every 10 s.
    const bool tty = ::isatty(STDERR_FILENO) != 0;
    int status_calls = 0;
    const auto print = [&](const ffi::teach::TeachStatus& s) {
      if (!tty && status_calls++ % 10 != 0) return;
      std::cerr << (tty ? "\r" : "") << "teach: " << s.frames << " frames, " << s.scans << " scans, " << static_cast<int>(s.distance_m * 10) / 10.0
                << " m, " << s.last_features << " features/frame, " << s.warnings << " warnings "
                << (s.last_warning.empty() ? "" : "(" + s.last_warning + ")") << (tty ? "          " : "\n") << std::flush;
    };
    std::unique_ptr<ffi::robot::RobotConnection> robot;
    ffi::robot::RosRobot ros_spec;
#ifdef FFI_HAVE_ROS
    // On a ROS robot the operator drives the base directly; ffi-teach records what was commanded, from
    // the moment the robot is open (before the CameraInfo wait, so the first commands are not lost).
    std::unique_ptr<ffi::ros1::RosCommandListener> operator_commands;
#endif
    if (!world_file.empty()) {
      ffi::robot::SimulatorRobot spec;
      spec.world = world_file;
      spec.scenario = scenario;
      spec.seed = seed;
      if (rate > 0) spec.camera_rate_hz = rate;
      if (!path_part.empty()) spec.path_part = std::pair{path_part[0], path_part[1]};
      try {
        robot = ffi::robot::openRobot(spec);
      } catch (const std::invalid_argument& e) {
        std::cerr << "ffi-teach: " << e.what() << "\n";
        return 2;
      }
    } else if (use_ros) {
      auto& spec = ros_spec;
      try {
        if (!ros_config.empty()) spec = ffi::robot::loadRosRobot(ros_config);
      } catch (const std::invalid_argument& e) {
        std::cerr << "ffi-teach: " << e.what() << "\n";
        return 2;
      }
      spec.remappings = remappings;
      try {
        robot = ffi::robot::openRobot(spec);
      } catch (const std::exception& e) {
        std::cerr << "ffi-teach: " << e.what() << "\n";
        return 2;
      }
#ifdef FFI_HAVE_ROS
      operator_commands = std::make_unique<ffi::ros1::RosCommandListener>(ffi::ros1::RosNode::start(spec.node_name), spec.cmd_topic);
#endif
      // The session's metadata takes the intrinsics: give the CameraInfo a moment to arrive.
      for (int i = 0; i < 30 && !spec.camera_info_topic.empty() && !robot->camera().intrinsics() && !g_stop; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
      if (!spec.camera_info_topic.empty() && !robot->camera().intrinsics()) {
        std::cerr << "ffi-teach: no CameraInfo on " << spec.camera_info_topic << " within 3 s: recording without intrinsics\n";
      }
    } else {
      robot = ffi::robot::openRobot(ffi::robot::CameraOnlyRobot{camera_source});
    }
    info.driver = robot->describe();
    info.robot = robot->robotName();
    info.camera = robot->camera().intrinsics();
    if (const auto g = robot->geometry()) info.robot_footprint_json = "{\"radius\": " + std::to_string(g->radius_m) + "}";
    if (ffi::sim::Simulation* sim = robot->simulation()) {
      info.config_yaml = "world: " + world_file + "\nscenario: " + scenario + "\nseed: " + std::to_string(seed) + "\n" +
                         (path_part.empty() ? "" : "path_part: [" + std::to_string(path_part[0]) + ", " + std::to_string(path_part[1]) + "]\n");
      ffi::mapformat::SessionWriter writer(output, info, options);
      ffi::sim::ScriptedOperator op(sim->world().teach_path);
      ffi::teach::TeachRecorder recorder(writer, robot->camera(), robot->lidar(), robot->base(), robot->clock(), &checker, config);
      status = recorder.run(
          [&]() -> std::optional<ffi::teach::OperatorInput> {
            const auto cmd = op.next(sim->truePose());
            if (cmd.done) return std::nullopt;
            return ffi::teach::OperatorInput{cmd.v, cmd.omega, "scripted"};
          },
          [&] { return std::optional(sim->groundTruth()); }, &g_stop, print);
    } else {
      ffi::mapformat::SessionWriter writer(output, info, options);
      ffi::teach::TeachRecorder recorder(writer, robot->camera(), robot->lidar(), robot->base(), robot->clock(), &checker, config);
#ifdef FFI_HAVE_ROS
      if (operator_commands) {
        recorder.recordObservedCommands([&] {
          std::vector<ffi::teach::ObservedCommand> out;
          for (const auto& c : operator_commands->take()) out.push_back({c.stamp_ns, c.v, c.omega, "cmd_vel"});
          return out;
        });
        std::cerr << "teach: recording " << robot->robotName() << "; drive the route, then Ctrl-C\n";
      }
#endif
      status = recorder.run({}, {}, &g_stop, print);
    }
    std::cerr << "\n";
    std::cout << "recorded " << output << ": " << status.frames << " frames, " << status.scans << " scans, " << status.odometry
              << " odometry samples, " << status.distance_m << " m, " << status.duration_s << " s, " << status.warnings
              << " warning(s)" << (g_stop ? " (interrupted, everything up to now is saved)" : "") << "\n";
  } catch (const std::exception& e) {
    std::cerr << "\nffi-teach: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
