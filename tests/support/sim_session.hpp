#pragma once
// Records a session in the simulator: the scripted operator drives part of a world's teach path while
// camera frames (PNG), scans, odometry, commands and ground truth are written. (ffi-teach does the same
// with any driver; this is the minimal loop tests need for fixtures.)

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <string>

#include "ffi/mapformat/message_rows.hpp"
#include "ffi/mapformat/session_store.hpp"
#include "ffi/sim/scripted_operator.hpp"
#include "ffi/sim/simulation.hpp"
#include "ffi/sim/world_loader.hpp"

namespace ffi::test {

struct SimSessionRequest {
  std::string world_file;
  std::string scenario = "static";
  std::vector<sim::Vec2> path;     // waypoints to drive; empty: the world's teach path
  double camera_rate_hz = 5.0;
  unsigned seed = 1;
};

inline int recordSimSession(const SimSessionRequest& request, const std::filesystem::path& output) {
  sim::World world = sim::loadWorld(request.world_file, request.scenario);
  world.camera.rate_hz = request.camera_rate_hz;
  const std::vector<sim::Vec2> path = request.path.empty() ? world.teach_path : request.path;
  sim::SimulationConfig config;
  config.seed = request.seed;
  config.start = sim::Pose{path[0].x, path[0].y, std::atan2(path[1].y - path[0].y, path[1].x - path[0].x)};
  sim::Simulation simulation(world, config);
  sim::ScriptedOperator op(path);
  mapformat::SessionInfo info;
  info.driver = "sim";
  info.robot = "simulated " + world.name;
  info.camera = simulation.camera().intrinsics();
  mapformat::SessionWriter writer(output, info);
  drivers::TimedImage frame;
  msg::LaserScan scan;
  int frames = 0;
  for (int i = 0; i < 100000; ++i) {
    const auto cmd = op.next(simulation.truePose());
    if (cmd.done) break;
    simulation.base().command(cmd.v, cmd.omega);
    writer.addCommand({0, simulation.clock().now(), cmd.v, cmd.omega, "scripted"});
    if (simulation.camera().read(frame, std::chrono::milliseconds(1000)) != drivers::ReadStatus::Ok) break;
    std::vector<std::uint8_t> png;
    cv::imencode(".png", frame.image, png);
    writer.addFrame({0, frame.stamp_ns, frame.image.cols, frame.image.rows, "png", png});
    ++frames;
    if (auto odom = simulation.base().odometry()) writer.addOdometry(mapformat::toRow(*odom));
    writer.addGroundTruth(simulation.groundTruth());
    while (simulation.lidar().read(scan, std::chrono::milliseconds(0)) == drivers::ReadStatus::Ok) writer.addScan(mapformat::toRow(scan));
  }
  return frames;
}

}  // namespace ffi::test
