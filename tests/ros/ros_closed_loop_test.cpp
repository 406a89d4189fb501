// Closed loop through ROS 1, with a real rosmaster and the real executables: ffi-sim-ros puts the
// simulator behind topics (camera Image and CompressedImage, CameraInfo, LaserScan, Odometry; cmd_vel
// drives its base); its scripted operator drives with cmd_vel as a joystick would, while ffi-teach --ros
// and Debian's own `rosbag record` record it. ffi-map builds the map; ffi-repeat --ros repeats it through
// the same topics. Everything runs in wall time, as on a robot: the loop's compute time is what a robot
// would see.
// The teach and the bag: the whole office route (30.5 m, four corners and a 1.2 m walkway). The repeat,
// camera-stop and pause tests: the office's second corridor (waypoints 1-2, 7.5 m). The whole route's
// repeat through ROS arrived 0.043 m off on an idle machine but stalled in the walkway in a CI run
// (docs/ros.md): that is the repeat controller's corner weakness (issue 13), not the ROS plumbing.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <csignal>
#include <fstream>
#include <memory>

#include "background_process.hpp"
#include "ffi/mapformat/session_store.hpp"
#include "ros_master.hpp"
#include "run_command.hpp"
#include "shared_data.hpp"
#include "shared_fixture.hpp"
#include "temp_dir.hpp"

using namespace std::chrono_literals;
using ffi::test::BackgroundProcess;
using ffi::test::runCommand;

namespace {

std::string backend() { return ffi::test::haveXFeatModel() ? "xfeat" : "orb"; }
std::string officeWorld() { return std::string(FFI_SOURCE_DIR) + "/samples/worlds/office.yaml"; }
const std::string kWholeRoute = " --scenario static --camera-rate 10";
const std::string kCorridor = " --scenario static --camera-rate 10 --path-part 1 2";

ffi::test::RosMaster& master() {
  static ffi::test::TempDir home;
  static ffi::test::RosMaster m(home / "ros");
  return m;
}

nlohmann::json readJson(const std::filesystem::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

std::string readText(const std::filesystem::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), {}};
}

// A teach through ROS, made once per build folder: teach.ffisession (ffi-teach --ros), teach.bag
// (rosbag record), teach_report.json (the bridge's ground truth), ros.ffimap (built from the session).
std::filesystem::path rosTeach(const std::string& name, const std::string& bridge_args) {
  return ffi::test::sharedFixture(name + "-" + backend(), [&bridge_args](const std::filesystem::path& d) {
    master();
    BackgroundProcess teach(std::string(FFI_TEACH_EXE) + " --ros -o " + (d / "teach.ffisession").string(), d / "teach.log");
    BackgroundProcess bag("rosbag record -O " + (d / "teach.bag").string() +
                              " /camera/image_raw/compressed /camera/camera_info /odom /scan /cmd_vel __name:=ffi_test_record",
                          d / "rosbag.log");
    // The bridge starts its clock once both recorders subscribe to the camera.
    BackgroundProcess bridge(std::string(FFI_SIM_ROS_EXE) + " --world " + officeWorld() + bridge_args + " --operator --wait-for-subscribers 2 --wait-timeout 30 --report " +
                                 (d / "teach_report.json").string(),
                             d / "bridge.log");
    const auto bridge_exit = bridge.waitFor(300s);
    ASSERT_TRUE(bridge_exit) << "the operator did not finish: " << readText(d / "bridge.log");
    ASSERT_EQ(*bridge_exit, 0) << readText(d / "bridge.log");
    std::this_thread::sleep_for(500ms);
    teach.signal(SIGINT);  // Ctrl-C ends the session cleanly
    bag.signal(SIGINT);
    const auto teach_exit = teach.waitFor(30s);
    ASSERT_TRUE(teach_exit && *teach_exit == 0) << readText(d / "teach.log");
    ASSERT_TRUE(bag.waitFor(30s)) << readText(d / "rosbag.log");
    const auto r = runCommand(std::string(FFI_MAP_EXE) + " build " + (d / "teach.ffisession").string() + " -o " + (d / "ros.ffimap").string() +
                                  " --features " + backend(),
                              d);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  });
}

std::filesystem::path wholeRouteTeach() { return rosTeach("office-ros-whole-route-teach", kWholeRoute); }
std::filesystem::path corridorTeach() { return rosTeach("office-ros-corridor-teach", kCorridor); }

// The simulated robot behind the topics, starting where the teach of `route` (kWholeRoute or kCorridor)
// started; `extra`: more ffi-sim-ros options.
std::unique_ptr<BackgroundProcess> startBridge(const std::string& route, const std::string& extra, const ffi::test::TempDir& dir) {
  return std::make_unique<BackgroundProcess>(std::string(FFI_SIM_ROS_EXE) + " --world " + officeWorld() + route +
                                                 " --wait-for-subscribers 1 --wait-timeout 60 " + extra,
                                             dir / "bridge.log");
}

// ffi-repeat --ros on the taught map, with repeat.max_duration_s = `max_duration_s`, output in dir/out.
std::unique_ptr<BackgroundProcess> startRepeat(const std::filesystem::path& map, int max_duration_s, const ffi::test::TempDir& dir) {
  std::ofstream(dir / "repeat.yaml") << "repeat: {max_duration_s: " << max_duration_s << "}\n";
  return std::make_unique<BackgroundProcess>(std::string(FFI_REPEAT_EXE) + " --map " + map.string() + " --ros --config " + (dir / "repeat.yaml").string() +
                                                 " -o " + (dir / "out").string(),
                                             dir / "repeat.log");
}

int keyframes(const std::filesystem::path& map, const std::filesystem::path& dir) {
  const auto i = runCommand(std::string(FFI_MAP_EXE) + " inspect " + map.string() + " --json", dir);
  return nlohmann::json::parse(i.out)["keyframes"].get<int>();
}

double distance(const nlohmann::json& a, const nlohmann::json& b) {
  return std::hypot(a["x"].get<double>() - b["x"].get<double>(), a["y"].get<double>() - b["y"].get<double>());
}

}  // namespace

// ffi-teach --ros records what the robot's drivers publish and the operator's cmd_vel; Ctrl-C ends it
// with everything saved. Debian's rosbag recorded the same drive: imported, it builds a map with the
// keyframes (within 10 %) of the map from ffi-teach's session, and shadow-mode repeat runs on it.
TEST(RosClosedLoop, TeachThroughRosRecordsTheDriveAndItsBagBuildsTheSameMap) {
  master();
  const auto d = wholeRouteTeach();
  const ffi::mapformat::SessionReader session(d / "teach.ffisession");
  const auto report = readJson(d / "teach_report.json");
  std::printf("[ info ] teach through ROS: %lld frames, %lld scans, %lld odometry, %lld commands; bridge published %d frames in %.1f s\n",
              static_cast<long long>(session.counts().frames), static_cast<long long>(session.counts().scans),
              static_cast<long long>(session.counts().odometry), static_cast<long long>(session.counts().commands),
              report["frames_published"].get<int>(), report["sim_time_s"].get<double>());
  EXPECT_TRUE(report["operator_done"].get<bool>());
  EXPECT_EQ(report["collisions"].get<int>(), 0);
  // Frames at the camera's 10 Hz (a few lost at the ends and to a busy recorder), every 10 Hz scan,
  // odometry, and the 20 Hz joystick.
  const double seconds = report["sim_time_s"].get<double>();
  EXPECT_GT(session.counts().frames, 0.8 * 10 * seconds);
  EXPECT_GT(session.counts().scans, 0.8 * 10 * seconds);
  EXPECT_GT(session.counts().odometry, 0.8 * 10 * seconds);
  EXPECT_GT(session.counts().commands, 0.8 * 20 * seconds);
  ASSERT_TRUE(session.info().camera) << "no intrinsics from CameraInfo";
  EXPECT_EQ(session.info().camera->fx, 500.0);
  EXPECT_EQ(session.info().driver, "ros");

  ffi::test::TempDir dir;
  auto r = runCommand(std::string(FFI_MAP_EXE) + " import-bag " + (d / "teach.bag").string() + " -o " + (dir / "bag.ffisession").string() +
                          " --image-topic /camera/image_raw/compressed --odom-topic /odom --scan-topic /scan --cmd-topic /cmd_vel --json",
                      dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto imported = nlohmann::json::parse(r.out);
  EXPECT_NEAR(imported["frames"].get<double>(), static_cast<double>(session.counts().frames), 0.1 * static_cast<double>(session.counts().frames));
  r = runCommand(std::string(FFI_MAP_EXE) + " build " + (dir / "bag.ffisession").string() + " -o " + (dir / "bag.ffimap").string() + " --features " +
                     backend(),
                 dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const int from_session = keyframes(d / "ros.ffimap", dir.path()), from_bag = keyframes(dir / "bag.ffimap", dir.path());
  std::printf("[ info ] keyframes (%s): %d from ffi-teach --ros, %d from rosbag record + import-bag\n", backend().c_str(), from_session, from_bag);
  EXPECT_NEAR(from_bag, from_session, 0.1 * from_session);

  r = runCommand(std::string(FFI_REPEAT_EXE) + " --map " + (d / "ros.ffimap").string() + " --replay " + (dir / "bag.ffisession").string() + " -o " +
                     (dir / "shadow").string(),
                 dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto shadow = readJson(dir / "shadow" / "summary.json");
  EXPECT_TRUE(shadow["shadow"].get<bool>());
  EXPECT_GT(shadow["frames"].get<int>(), 0);
}

// ffi-repeat --ros drives the simulated robot round the whole office route (the walkway included)
// through the topics to within 0.3 m of where the teach ended, without a collision.
TEST(RosClosedLoop, RepeatThroughRosArrivesWithin30Centimetres) {
  master();
  const auto d = wholeRouteTeach();
  ffi::test::TempDir dir;
  const auto bridge = startBridge(kWholeRoute, "--report " + (dir / "report.json").string(), dir);
  const auto repeat = startRepeat(d / "ros.ffimap", 300, dir);
  const auto exit = repeat->waitFor(360s);
  ASSERT_TRUE(exit) << "ffi-repeat did not end";
  bridge->signal(SIGINT);
  ASSERT_TRUE(bridge->waitFor(20s)) << readText(dir / "bridge.log");
  EXPECT_EQ(*exit, 0) << readText(dir / "repeat.log");
  const auto report = readJson(dir / "report.json"), taught = readJson(d / "teach_report.json");
  const auto summary = readJson(dir / "out" / "summary.json");
  std::printf("[ info ] repeat through ROS: %s\n[ info ] bridge: %s\n", summary.dump().c_str(), report.dump().c_str());
  EXPECT_EQ(summary["status"], "arrived");
  EXPECT_EQ(report["collisions"].get<int>(), 0);
  const double end = distance(report["final_pose"], taught["final_pose"]);
  std::printf("[ info ] end-point distance through ROS: %.3f m (%.1f s, taught in %.1f s)\n", end, summary["duration_s"].get<double>(),
              taught["sim_time_s"].get<double>());
  EXPECT_LT(end, 0.3);
  EXPECT_GT(report["distance_m"].get<double>(), 0.9 * taught["distance_m"].get<double>());  // it drove the route, not a part of it
}

// The camera topic goes quiet: ffi-repeat commands zero within 0.2 s of the last frame and keeps the
// robot stopped.
TEST(RosClosedLoop, CameraTopicThatStopsStopsTheRobotWithin200Milliseconds) {
  master();
  const auto d = corridorTeach();
  ffi::test::TempDir dir;
  const auto bridge = startBridge(kCorridor, "--camera-stops-at 6 --duration 12 --report " + (dir / "report.json").string(), dir);
  const auto repeat = startRepeat(d / "ros.ffimap", 9, dir);
  const auto exit = repeat->waitFor(60s);
  ASSERT_TRUE(exit) << "ffi-repeat did not end";
  EXPECT_EQ(*exit, 1) << readText(dir / "repeat.log");  // not arrived
  ASSERT_TRUE(bridge->waitFor(30s)) << readText(dir / "bridge.log");
  const auto report = readJson(dir / "report.json");
  std::printf("[ info ] bridge: %s\n", report.dump().c_str());
  EXPECT_NE(readText(dir / "repeat.log").find("camera_stale"), std::string::npos);
  ASSERT_FALSE(report["last_motion_command_s"].is_null()) << "the robot never drove";
  const double last_frame = report["last_frame_s"].get<double>(), last_motion = report["last_motion_command_s"].get<double>();
  EXPECT_LT(last_frame, 6.0 + 1e-6);
  std::printf("[ info ] last frame at %.3f s, last motion command at %.3f s: stopped %.3f s after the camera\n", last_frame, last_motion,
              last_motion - last_frame);
  EXPECT_GE(last_motion, last_frame - 0.15) << "the robot was not driving when the camera stopped: nothing was tested";
  EXPECT_LE(last_motion - last_frame, 0.2);
  EXPECT_GT(report["zero_commands_after_last_motion"].get<int>(), 3);  // it went on commanding zero
}

// What operators see and do through ROS while the robot repeats: the DiagnosticArray status and the
// chosen arc (nav_msgs/Path, base frame) as Debian's rostopic reads them, and a std_msgs/Bool on the
// pause topic that stops the robot (zero commands, stop reason "paused") until false resumes it.
TEST(RosClosedLoop, StatusPathAndPauseOnTopics) {
  master();
  const auto d = corridorTeach();
  ffi::test::TempDir dir;
  const auto bridge = startBridge(kCorridor, "--duration 20", dir);
  const auto repeat = startRepeat(d / "ros.ffimap", 16, dir);
  BackgroundProcess status("rostopic echo -n 3 /ffi_vtr/status", dir / "status.txt");
  BackgroundProcess path("rostopic echo -n 3 /ffi_vtr/path", dir / "path.txt");
  std::this_thread::sleep_for(5s);
  auto r = runCommand("rostopic pub -1 /ffi_vtr/pause std_msgs/Bool 'data: true'", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::this_thread::sleep_for(3s);
  r = runCommand("rostopic pub -1 /ffi_vtr/pause std_msgs/Bool 'data: false'", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(repeat->waitFor(60s)) << "ffi-repeat did not end";
  EXPECT_TRUE(status.waitFor(5s)) << "no status messages";
  EXPECT_TRUE(path.waitFor(5s)) << "no path messages";

  const std::string status_text = readText(dir / "status.txt"), path_text = readText(dir / "path.txt"), log = readText(dir / "repeat.log");
  EXPECT_NE(status_text.find("ffi_vtr repeat"), std::string::npos) << status_text;
  EXPECT_NE(status_text.find("tracked_keyframe"), std::string::npos) << status_text;
  EXPECT_NE(status_text.find("stop_reason"), std::string::npos) << status_text;
  EXPECT_NE(path_text.find("frame_id: \"base_link\""), std::string::npos) << path_text;
  EXPECT_NE(path_text.find("poses:"), std::string::npos) << path_text;
  EXPECT_NE(log.find("paused by the operator"), std::string::npos) << log;
  EXPECT_NE(log.find("resumed by the operator"), std::string::npos) << log;

  // In the telemetry: cycles stopped as "paused" commanding zero, and driving again after them.
  std::ifstream telemetry(dir / "out" / "telemetry.jsonl");
  int paused = 0, drove_after = 0;
  for (std::string line; std::getline(telemetry, line);) {
    const auto j = nlohmann::json::parse(line);
    if (j["stop_reason"] == "paused") {
      ++paused;
      EXPECT_EQ(j["command"]["v"].get<double>(), 0.0);
      EXPECT_EQ(j["command"]["omega"].get<double>(), 0.0);
    } else if (paused > 0 && j["decision"] == "drive") {
      ++drove_after;
    }
  }
  std::printf("[ info ] %d cycles paused, %d driving after the resume\n", paused, drove_after);
  EXPECT_GT(paused, 10);  // about 3 s at 10 Hz
  EXPECT_GT(drove_after, 10);
}

// /use_sim_time: with the parameter set, ffi-teach's clock is the simulated time ffi-sim-ros publishes on
// /clock (it starts at 1 s), not the wall clock (wall time: it holds the closed-loop lock): the session's frames and the commands it stamped on
// arrival are seconds, not 1.7e9 s, since the epoch.
TEST(RosClosedLoop, UseSimTimeIsRespectedByTheRecorder) {
  master();
  ffi::test::TempDir dir;
  ASSERT_EQ(runCommand("rosparam set /use_sim_time true", dir.path()).exit_code, 0);
  {
    BackgroundProcess teach(std::string(FFI_TEACH_EXE) + " --ros -o " + (dir / "t.ffisession").string() + " __name:=sim_time_teach", dir / "teach.log");
    BackgroundProcess bridge(std::string(FFI_SIM_ROS_EXE) + " --world " + FFI_SOURCE_DIR +
                                            "/samples/worlds/office.yaml --scenario static --camera-rate 10 --path-part 1 2 --operator --clock --duration 4"
                                            " --wait-for-subscribers 1 --wait-timeout 30",
                                        dir / "bridge.log");
    ASSERT_TRUE(bridge.waitFor(60s));
    teach.signal(SIGINT);
    const auto exit = teach.waitFor(20s);
    ASSERT_TRUE(exit);
    EXPECT_EQ(*exit, 0);
  }
  runCommand("rosparam delete /use_sim_time", dir.path());
  const ffi::mapformat::SessionReader session(dir / "t.ffisession");
  std::vector<std::int64_t> frames, commands;
  for (const auto& f : session.frames()) frames.push_back(f.stamp_ns);
  for (const auto& c : session.commands()) commands.push_back(c.stamp_ns);
  ASSERT_GT(frames.size(), 20u);
  ASSERT_GT(commands.size(), 20u);
  EXPECT_GE(frames.front(), 1'000'000'000);
  EXPECT_LT(frames.back(), 10'000'000'000);
  EXPECT_GE(commands.front(), 1'000'000'000);  // stamped with ros::Time::now(): simulated time
  EXPECT_LT(commands.back(), 10'000'000'000);
}
