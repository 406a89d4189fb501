// ffi-repeat: repeat a taught route from a map file.
//   ffi-repeat --map MAP [--route NAME] --world WORLD [--scenario S]     closed loop in the simulator
//   ffi-repeat --map MAP --replay SESSION                                shadow mode on a recording
#include <CLI/CLI.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <csignal>
#include <fstream>
#include <iostream>

#include "ffi/config/yaml_section.hpp"
#include "ffi/drivers/session_replay.hpp"
#include "ffi/mapformat/map_store.hpp"
#include "ffi/repeat/repeat_loop.hpp"
#include "ffi/sim/simulation.hpp"
#include "ffi/sim/world_drawing.hpp"
#include "ffi/sim/world_loader.hpp"
#include "ffi/vision/vision_error.hpp"
#include "ffi/toolkit/telemetry_plot.hpp"

namespace {
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  CLI::App app{"ffi-repeat: drive a taught route from a map (.ffimap), in the simulator or in shadow mode on a recording"};
  std::string map_file, route, config_file, world_file, scenario, replay, out_dir = "repeat-output", features;
  unsigned seed = 1;
  std::vector<double> offset;
  double camera_stops_at = -1.0, replay_rate = 0.0;
  app.add_option("--map", map_file, "map file")->required();
  app.add_option("--route", route, "route (default: the map's only route or segment)");
  app.add_option("--config", config_file, "YAML configuration (repeat: and vision: sections)")->check(CLI::ExistingFile);
  app.add_option("--world", world_file, "simulator world: closed loop")->check(CLI::ExistingFile);
  app.add_option("--scenario", scenario, "scenario of the world");
  app.add_option("--seed", seed, "simulator seed")->capture_default_str();
  app.add_option("--start-offset", offset, "start LATERAL_M HEADING_DEG away from the taught start (simulator)")->expected(2);
  app.add_option("--camera-stops-at", camera_stops_at, "fault injection: the simulated camera stops at this time (s)");
  app.add_option("--replay", replay, "a recorded session: shadow mode (nothing is commanded)")->check(CLI::ExistingFile);
  app.add_option("--replay-rate", replay_rate, "replay speed: 1 recorded rate, 0 as fast as possible")->capture_default_str();
  app.add_option("--features", features, "override the feature backend (must match the map's)");
  app.add_option("-o,--out", out_dir, "folder for telemetry.jsonl, config.yaml, repeat.log, summary.json, pictures")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (world_file.empty() == replay.empty()) {
    std::cerr << "ffi-repeat: give either --world (simulator) or --replay SESSION (shadow mode)\n";
    return 2;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    ffi::repeat::RepeatConfig config;
    if (!config_file.empty()) config = ffi::repeat::repeatConfigFromYaml(ffi::config::loadYamlFile(config_file), config_file);
    const auto map = ffi::mapformat::MapStore::open(map_file);
    // The live features must be the map's kind.
    const std::string backend = features.empty() ? map.info().features.name : features;
    config.vision.backend = backend == "xfeat" ? ffi::vision::Backend::XFeat : ffi::vision::Backend::Orb;
    if (backend != map.info().features.name) {
      std::cerr << "ffi-repeat: the map was built with " << map.info().features.name << " features, not " << backend << "\n";
      return 2;
    }
    auto extractor = ffi::vision::makeExtractor(config.vision);
    ffi::repeat::RouteKeyframes keyframes(map, route);
    std::filesystem::create_directories(out_dir);
    const auto path = [&](const char* name) { return (std::filesystem::path(out_dir) / name).string(); };
    {
      YAML::Emitter yaml;
      yaml << ffi::repeat::toYaml(config);
      std::ofstream(path("config.yaml")) << "# effective ffi-repeat configuration\n" << yaml.c_str() << "\n";
    }
    std::ofstream telemetry(path("telemetry.jsonl")), log(path("repeat.log"));
    std::vector<nlohmann::json> records;
    ffi::repeat::RepeatHooks hooks;
    hooks.telemetry = [&](const nlohmann::json& r) {
      telemetry << r.dump() << "\n";
      records.push_back(r);
    };
    hooks.log = [&](const std::string& line) {
      log << line << "\n" << std::flush;
      std::cerr << line << "\n";
    };
    std::cout << "repeating route '" << keyframes.name() << "' (" << keyframes.size() << " keyframes) with " << backend << " features\n";
    nlohmann::json summary = {{"map", map_file}, {"route", keyframes.name()}, {"keyframes", keyframes.size()}, {"features", backend}};
    ffi::repeat::RepeatOutcome outcome;
    if (!world_file.empty()) {
      const auto world = ffi::sim::loadWorld(world_file, scenario);
      ffi::sim::SimulationConfig sim_config;
      sim_config.seed = seed;
      // The taught start is the first keyframe's ground truth where the map has it.
      const auto& first = keyframes.header(0);
      ffi::sim::Pose start = first.ground_truth ? ffi::sim::Pose{first.ground_truth->x, first.ground_truth->y, first.ground_truth->theta}
                                                : ffi::sim::Simulation::defaultStart(world);
      if (!offset.empty()) {
        start.x += -std::sin(start.theta) * offset[0];
        start.y += std::cos(start.theta) * offset[0];
        start.theta += offset[1] * M_PI / 180.0;
      }
      sim_config.start = start;
      if (camera_stops_at >= 0) sim_config.camera_stops_at_s = camera_stops_at;
      ffi::sim::Simulation sim(world, sim_config);
      config.grid.robot_radius_m = world.robot.radius;
      config.grid.self_radius_m = world.robot.radius + 0.02;
      config.grid.lidar_x_m = world.lidar.mount_x;
      config.grid.lidar_y_m = world.lidar.mount_y;
      std::vector<ffi::sim::Vec2> repeated;
      double min_clearance = 1e9;
      hooks.telemetry = [&](const nlohmann::json& r) {
        nlohmann::json rec = r;
        const auto p = sim.truePose();
        rec["ground_truth"] = {{"x", p.x}, {"y", p.y}, {"theta", p.theta}};
        telemetry << rec.dump() << "\n";
        records.push_back(rec);
        repeated.push_back({p.x, p.y});
        min_clearance = std::min(min_clearance, sim.clearance());
      };
      ffi::repeat::RepeatLoop loop(keyframes, *extractor, config, sim.camera(), &sim.lidar(), sim.base(), sim.clock(), hooks);
      outcome = loop.run(&g_stop);
      sim.advanceTo(sim.time() + 1.0);  // let the robot come to rest
      const auto& last = keyframes.header(keyframes.size() - 1);
      const ffi::sim::Vec2 taught_end = last.ground_truth ? ffi::sim::Vec2{last.ground_truth->x, last.ground_truth->y} : world.teach_path.back();
      const auto p = sim.truePose();
      const double end_distance = std::hypot(p.x - taught_end.x, p.y - taught_end.y);
      summary["end_point_distance_m"] = end_distance;
      summary["collisions"] = sim.collisions();
      summary["min_clearance_m"] = min_clearance;
      summary["final_pose"] = {{"x", p.x}, {"y", p.y}, {"theta", p.theta}};
      // Taught (keyframe ground truth) against repeated (true poses), from above.
      auto view = ffi::sim::drawTopDown(sim.world(), sim.agentStates(), p);
      std::vector<ffi::sim::Vec2> taught;
      for (std::size_t i = 0; i < keyframes.size(); ++i) {
        if (const auto& g = keyframes.header(i).ground_truth) taught.push_back({g->x, g->y});
      }
      ffi::sim::drawPath(view, taught, cv::Scalar(200, 120, 30), 3);
      ffi::sim::drawPath(view, repeated, cv::Scalar(30, 30, 220), 2);
      cv::putText(view.image, "blue: taught (keyframes)   red: repeated", {8, 46}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
      cv::imwrite(path("trajectory.png"), view.image);
      std::printf("end-point distance: %.3f m (collisions %d, min clearance %.2f m)\n", end_distance, sim.collisions(), min_clearance);
    } else {
      ffi::drivers::SessionReplay session(replay, {replay_rate});
      ffi::repeat::RepeatLoop loop(keyframes, *extractor, config, session.camera(), &session.lidar(), session.base(), session.clock(),
                                   hooks, /*shadow=*/true);
      outcome = loop.run(&g_stop);
      summary["shadow"] = true;
      summary["commands_ignored"] = session.commandsIgnored();
    }
    cv::imwrite(path("telemetry.png"), ffi::toolkit::drawTelemetry(records));
    summary["status"] = ffi::repeat::toString(outcome.status);
    summary["frames"] = outcome.frames;
    summary["duration_s"] = outcome.duration_s;
    summary["final_keyframe"] = outcome.final_keyframe;
    summary["safety_stops"] = outcome.safety_stops;
    std::ofstream(path("summary.json")) << summary.dump(2) << "\n";
    std::cout << "status: " << ffi::repeat::toString(outcome.status) << " after " << outcome.frames << " frames, " << outcome.duration_s
              << " s; tracked keyframe " << outcome.final_keyframe << " of " << keyframes.size() - 1 << "\nwrote " << out_dir
              << "/{summary.json, telemetry.jsonl, telemetry.png, config.yaml, repeat.log" << (world_file.empty() ? "" : ", trajectory.png") << "}\n";
    return outcome.status == ffi::repeat::RepeatStatus::Arrived || !replay.empty() ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "ffi-repeat: " << e.what() << "\n";
    return 2;
  }
}
