// ffi-sim: look at simulator worlds.
//   ffi-sim render WORLD -o DIR [--pose X Y THETA_DEG] [--scenario NAME] [--time T]
//   ffi-sim scenarios WORLD
#include <CLI/CLI.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <iostream>

#include "ffi/cli/command_line.hpp"
#include "ffi/sim/simulation.hpp"
#include "ffi/sim/world_drawing.hpp"
#include "ffi/sim/world_loader.hpp"

int main(int argc, char** argv) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  CLI::App app{"ffi-sim: render simulator worlds (top-down plan, camera image, LiDAR scan)"};
  app.require_subcommand(1);
  std::string world_file, out_dir = "sim-render", scenario;
  std::vector<double> pose;
  double at_time = 0.0;
  CLI::App* render = app.add_subcommand("render", "Write topdown.png, camera.png and lidar.png of WORLD at the start pose or --pose");
  render->add_option("world", world_file, "world file (YAML)")->required()->check(CLI::ExistingFile);
  render->add_option("-o,--output", out_dir, "output folder")->capture_default_str();
  render->add_option("--pose", pose, "robot pose: X Y THETA_DEG (default: the world's start)")->expected(3)->check(ffi::cli::finiteIn(-1e5, 1e5));
  render->add_option("--scenario", scenario, "scenario of the world file to apply");
  render->add_option("--time", at_time, "simulated time (s) at which to show the agents")->capture_default_str()->check(ffi::cli::finiteIn(0.0, 1e6));
  CLI::App* list = app.add_subcommand("scenarios", "List the scenarios a world file defines");
  list->add_option("world", world_file, "world file (YAML)")->required()->check(CLI::ExistingFile);
  if (const auto exit_code = ffi::cli::parseCommandLine(app, argc, argv)) return *exit_code;
  try {
    if (*list) {
      for (const auto& name : ffi::sim::worldScenarios(world_file)) std::cout << name << "\n";
      return 0;
    }
    ffi::sim::World world = ffi::sim::loadWorld(world_file, scenario);
    ffi::sim::Simulation sim(world);
    sim.advanceTo(at_time);  // agents move; the robot has no command and stays
    const ffi::sim::Pose p = pose.empty() ? sim.truePose() : ffi::sim::Pose{pose[0], pose[1], pose[2] * M_PI / 180.0};
    std::filesystem::create_directories(out_dir);
    const auto top = ffi::sim::drawTopDown(sim.world(), sim.agentStates(), p);
    const auto path = [&](const char* name) { return (std::filesystem::path(out_dir) / name).string(); };
    bool ok = cv::imwrite(path("topdown.png"), top.image);
    ok = cv::imwrite(path("camera.png"), sim.renderAt(p)) && ok;
    ok = cv::imwrite(path("lidar.png"), ffi::sim::drawScan(sim.scanAt(p))) && ok;
    if (!ok) {
      std::cerr << "ffi-sim: cannot write into " << out_dir << "\n";
      return 2;
    }
    std::cout << "world '" << world.name << "'" << (scenario.empty() ? "" : " scenario '" + scenario + "'") << ": "
              << world.walls.size() << " wall segments, " << world.boxes.size() << " boxes, " << world.pillars.size()
              << " pillars, " << world.agents.size() << " agents, teach path of " << world.teach_path.size() << " waypoints\n"
              << "wrote " << path("topdown.png") << ", " << path("camera.png") << ", " << path("lidar.png") << "\n";
  } catch (const std::exception& e) {
    std::cerr << "ffi-sim: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
