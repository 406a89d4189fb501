// ffi-sim: look at simulator worlds, and make random ones.
//   ffi-sim render WORLD -o DIR [--pose X Y THETA_DEG] [--scenario NAME] [--time T]
//   ffi-sim scenarios WORLD
//   ffi-sim generate -o WORLD.yaml [--kind outdoor|indoor] [--seed N] [--length M] [--people N] [--config FILE] [--force] [--json]
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <optional>
#include <iostream>

#include "ffi/cli/command_line.hpp"
#include "ffi/sim/simulation.hpp"
#include "ffi/sim/world_drawing.hpp"
#include "ffi/sim/world_generator.hpp"
#include "ffi/sim/world_loader.hpp"

namespace {

struct GenerateOptions {
  std::string output, kind = "outdoor", config_file;
  std::optional<int> seed, people;
  std::optional<double> length_m;
  bool force = false, json = false;
};

// Lays a random world (ffi/sim/world_generator.hpp), checks that it loads in every scenario, writes it to
// OUTPUT.partial and renames it (an existing file is kept unless --force).
int generate(const GenerateOptions& o) {
  namespace fs = std::filesystem;
  ffi::sim::WorldGeneratorConfig config = !o.config_file.empty() ? ffi::sim::loadWorldGeneratorConfig(o.config_file)
                                          : ffi::sim::WorldGeneratorConfig::forKind(o.kind == "indoor" ? ffi::sim::GeneratedKind::indoor
                                                                                                   : ffi::sim::GeneratedKind::outdoor);
  if (o.seed) config.seed = *o.seed;
  if (o.people) config.people = *o.people;
  if (o.length_m) config.length_m = *o.length_m;
  const ffi::sim::GeneratedWorld world = ffi::sim::generateWorld(config);
  const bool indoor = config.kind == ffi::sim::GeneratedKind::indoor;
  for (const std::string scenario : {"", "static", "dynamic", indoor ? "dim" : "evening"}) ffi::sim::loadWorldFromString(world.yaml, o.output, scenario);
  if (fs::exists(o.output) && !o.force) {
    std::cerr << "ffi-sim: " << o.output << " exists; give --force to replace it\n";
    return ffi::cli::kExitUsage;
  }
  const std::string partial = o.output + ".partial";
  {
    std::ofstream out(partial, std::ios::trunc | std::ios::binary);
    out << world.yaml;
    out.close();
    if (!out) {
      std::error_code ignored;
      fs::remove(partial, ignored);
      std::cerr << "ffi-sim: cannot write " << partial << "\n";
      return ffi::cli::kExitUsage;
    }
  }
  std::error_code renamed;
  fs::rename(partial, o.output, renamed);
  if (renamed) {
    std::error_code ignored;
    fs::remove(partial, ignored);
    std::cerr << "ffi-sim: cannot rename " << partial << " to " << o.output << ": " << renamed.message() << "\n";
    return ffi::cli::kExitUsage;
  }
  if (o.json) {
    std::cout << nlohmann::json{{"file", o.output},
                                {"kind", indoor ? "indoor" : "outdoor"},
                                {"seed", config.seed},
                                {"route_length_m", world.route_length_m},
                                {"straights", world.straights},
                                {"sharpest_turn_deg", world.sharpest_turn_deg},
                                {"walls", world.walls},
                                {"boxes", world.boxes},
                                {"boxes_asked", world.boxes_asked},
                                {"pillars", world.pillars},
                                {"pillars_asked", world.pillars_asked},
                                {"people", world.people},
                                {"people_asked", config.people}}
                     .dump()
              << "\n";
  } else {
    std::cout << "wrote " << o.output << ": a route of " << std::fixed << std::setprecision(1) << world.route_length_m << " m in "
              << world.straights << " straights (sharpest turn " << std::setprecision(0) << world.sharpest_turn_deg << " degrees), "
              << world.walls << " wall pieces, " << world.pillars << " of " << world.pillars_asked << (indoor ? " pillars, " : " trees, ")
              << world.boxes << " of " << world.boxes_asked << " boxes, " << world.people << " of " << config.people
              << " people (scenario dynamic; what found no room beside the path was left out)\nlook at it with: ffi-sim render " << o.output << " -o DIR\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  CLI::App app{"ffi-sim: render simulator worlds (top-down plan, camera image, LiDAR scan), list their scenarios, generate random ones"};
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
  GenerateOptions gen;
  CLI::App* generate_cmd = app.add_subcommand("generate", "Write a random world (a route lined with facades or corridor walls, trees, boxes, people crossing) to test on places nobody tuned for");
  generate_cmd->add_option("-o,--output", gen.output, "world file to write (YAML)")->required();
  CLI::Option* kind_option = generate_cmd->add_option("--kind", gen.kind, "outdoor or indoor (sets the other defaults; docs/simulator.md)")->capture_default_str()->check(CLI::IsMember({"outdoor", "indoor"}));
  generate_cmd->add_option("--seed", gen.seed, "random seed (default 1): the same seed and parameters give the same file")->check(CLI::Range(0, 9999999));
  generate_cmd->add_option("--length", gen.length_m, "route length to reach, m (default 80 outdoors, 35 indoors)")->check(ffi::cli::finiteIn(10, 1000));
  generate_cmd->add_option("--people", gen.people, "people who cross the path and stop in it (scenario dynamic)")->check(CLI::Range(0, 20));
  generate_cmd->add_option("--config", gen.config_file, "YAML file with a `generate:` section (every parameter, its `kind` included; --seed, --length and --people override it)")
      ->check(CLI::ExistingFile)
      ->excludes(kind_option);
  generate_cmd->add_flag("--force", gen.force, "replace an existing output file");
  generate_cmd->add_flag("--json", gen.json, "print a JSON summary instead of text");
  if (const auto exit_code = ffi::cli::parseCommandLine(app, argc, argv)) return *exit_code;
  try {
    if (*generate_cmd) return generate(gen);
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
