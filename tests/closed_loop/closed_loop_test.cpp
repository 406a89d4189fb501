// Closed loop in the simulator, through the real executables: ffi-teach records the office route,
// ffi-map builds the map, ffi-repeat drives it. XFeat where the model is present, ORB otherwise.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

#include "run_command.hpp"
#include "shared_data.hpp"
#include "shared_fixture.hpp"
#include "temp_dir.hpp"

using ffi::test::runCommand;

namespace {

std::string backend() { return ffi::test::haveXFeatModel() ? "xfeat" : "orb"; }
std::string world() { return std::string(FFI_SOURCE_DIR) + "/samples/worlds/office.yaml"; }

// The taught office route and its map, made once per build folder.
std::filesystem::path officeMap() {
  const auto dir = ffi::test::sharedFixture("office-closed-loop-" + backend(), [](const std::filesystem::path& d) {
    auto r = runCommand(std::string(FFI_TEACH_EXE) + " --world " + world() + " --scenario static --camera-rate 10 -o " +
                            (d / "teach.ffisession").string(), d);
    if (r.exit_code != 0) throw std::runtime_error("ffi-teach failed: " + r.err);
    r = runCommand(std::string(FFI_MAP_EXE) + " build " + (d / "teach.ffisession").string() + " -o " + (d / "office.ffimap").string() +
                       " --features " + backend(),
                   d);
    if (r.exit_code != 0) throw std::runtime_error("ffi-map build failed: " + r.err);
  });
  return dir / "office.ffimap";
}

nlohmann::json readJson(const std::filesystem::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

std::vector<nlohmann::json> readTelemetry(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<nlohmann::json> out;
  for (std::string line; std::getline(in, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

}  // namespace

TEST(ClosedLoop, OfficeRouteEndsWithin30Centimetres) {
  std::printf("[ info ] closed loop with %s features\n", backend().c_str());
  const auto map = officeMap();
  ffi::test::TempDir out;
  const auto r = runCommand(std::string(FFI_REPEAT_EXE) + " --map " + map.string() + " --world " + world() +
                                " --scenario static -o " + out.path().string(), out.path());
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto summary = readJson(out / "summary.json");
  std::printf("[ info ] %s\n", summary.dump().c_str());
  EXPECT_EQ(summary["status"], "arrived");
  EXPECT_LT(summary["end_point_distance_m"].get<double>(), 0.3);
  EXPECT_EQ(summary["collisions"].get<int>(), 0);
  EXPECT_EQ(summary["final_keyframe"].get<int>() + 1, summary["keyframes"].get<int>());  // the last keyframe, not early
  for (const char* file : {"telemetry.jsonl", "telemetry.png", "trajectory.png", "config.yaml", "repeat.log"}) {
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
  }
  // Every camera frame was processed: one telemetry record per frame.
  const auto records = readTelemetry(out / "telemetry.jsonl");
  int frames = 0;
  for (const auto& rec : records) frames += rec.contains("frame");
  EXPECT_EQ(frames, summary["frames"].get<int>());
}

TEST(ClosedLoop, StartOffsetOfHalfAMetreAndTenDegreesStillCompletes) {
  const auto map = officeMap();
  ffi::test::TempDir out;
  const auto r = runCommand(std::string(FFI_REPEAT_EXE) + " --map " + map.string() + " --world " + world() +
                                " --scenario static --start-offset 0.5 10 -o " + out.path().string(), out.path());
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto summary = readJson(out / "summary.json");
  std::printf("[ info ] %s\n", summary.dump().c_str());
  EXPECT_EQ(summary["status"], "arrived");
  EXPECT_EQ(summary["collisions"].get<int>(), 0);
  EXPECT_LT(summary["end_point_distance_m"].get<double>(), 0.5);
}

TEST(ClosedLoop, CameraThatStopsStopsTheRobotWithinAControlCycle) {
  const auto map = officeMap();
  ffi::test::TempDir out;
  std::ofstream(out / "short.yaml") << "repeat: {max_duration_s: 25}\n";
  const double stops_at = 15.0;
  const auto r = runCommand(std::string(FFI_REPEAT_EXE) + " --map " + map.string() + " --world " + world() +
                                " --scenario static --camera-stops-at " + std::to_string(stops_at) + " --config " +
                                (out / "short.yaml").string() + " -o " + out.path().string(),
                            out.path());
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;  // not arrived
  const auto records = readTelemetry(out / "telemetry.jsonl");
  double last_frame_t = 0.0, stop_t = -1.0;
  nlohmann::json at_stop;
  for (const auto& rec : records) {
    if (rec.contains("frame")) last_frame_t = rec["t"].get<double>();
    if (stop_t < 0 && rec.value("stop_reason", std::string()).find("camera stale") != std::string::npos) {
      stop_t = rec["t"].get<double>();
      at_stop = rec;
    }
  }
  ASSERT_GT(stop_t, 0.0) << "no camera-stale stop in the telemetry";
  EXPECT_LT(last_frame_t, stops_at + 1e-6);
  EXPECT_LE(stop_t - last_frame_t, 0.2);  // stopped within 0.2 s of simulated time after the last frame
  // The robot then stands still.
  const auto& last = records.back();
  const auto& gt0 = at_stop["ground_truth"];
  const auto& gt1 = last["ground_truth"];
  EXPECT_LT(std::hypot(gt1["x"].get<double>() - gt0["x"].get<double>(), gt1["y"].get<double>() - gt0["y"].get<double>()), 0.2);  // braking at 0.8 m/s^2 from 0.4 m/s after 50 ms latency: 0.12 m
  std::ifstream log(out / "repeat.log");
  std::stringstream text;
  text << log.rdbuf();
  EXPECT_NE(text.str().find("camera stale"), std::string::npos) << text.str();
}
