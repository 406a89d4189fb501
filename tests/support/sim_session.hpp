#pragma once
// Records a session in the simulator for test fixtures: the robot is opened through the driver factory
// (as ffi-teach opens it) and the teach recorder writes camera frames (PNG), scans, odometry, commands
// and ground truth while the scripted operator drives the given waypoints.

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "ffi/mapformat/session_store.hpp"
#include "ffi/robot/robot_factory.hpp"
#include "ffi/sim/scripted_operator.hpp"
#include "ffi/sim/simulation.hpp"
#include "ffi/sim/world_loader.hpp"
#include "ffi/teach/teach_recorder.hpp"

namespace ffi::test {

struct SimSessionRequest {
  std::string world_file;
  std::string scenario = "static";
  std::vector<sim::Vec2> path;     // waypoints to drive; empty: the world's teach path
  double camera_rate_hz = 5.0;
  unsigned seed = 1;
};

// Returns the number of frames recorded.
inline int recordSimSession(const SimSessionRequest& request, const std::filesystem::path& output) {
  robot::SimulatorRobot spec;
  spec.world = request.world_file;
  spec.scenario = request.scenario;
  spec.seed = request.seed;
  spec.camera_rate_hz = request.camera_rate_hz;
  std::vector<sim::Vec2> path = request.path;
  if (path.empty()) path = sim::loadWorld(request.world_file, request.scenario).teach_path;
  spec.start = sim::Pose{path[0].x, path[0].y, std::atan2(path[1].y - path[0].y, path[1].x - path[0].x)};
  const auto robot = robot::openRobot(spec);
  sim::Simulation& simulation = *robot->simulation();
  mapformat::SessionInfo info;
  info.driver = robot->describe();
  info.robot = robot->robotName();
  info.camera = robot->camera().intrinsics();
  mapformat::SessionWriter writer(output, info);
  sim::ScriptedOperator op(path);
  teach::TeachRecorder recorder(writer, robot->camera(), robot->lidar(), robot->base(), robot->clock(), nullptr, {});
  const teach::TeachStatus status = recorder.run(
      [&]() -> std::optional<teach::OperatorInput> {
        const auto cmd = op.next(simulation.truePose());
        if (cmd.done) return std::nullopt;
        return teach::OperatorInput{cmd.v, cmd.omega, "scripted"};
      },
      [&] { return std::optional(simulation.groundTruth()); }, nullptr);
  return status.frames;
}

}  // namespace ffi::test
