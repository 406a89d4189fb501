// Cost of the repeat loop (docs/benchmarks.md):
//   1. per-stage latency of one repeat cycle, p50 and p95 (extract, match, verify, track, grid,
//      candidates, total) and decisions per second, from a whole closed-loop repeat of the office route
//      in the simulator, every camera frame processed;
//   2. resident memory of the repeat runtime on a map of 2 000 keyframes against the same run on the
//      route's own map, each measured in a child process (peak RSS, VmHWM).
//
//   repeat_benchmark [--work DIR] [--map MAP --world WORLD [--scenario S]] [--config repeat.yaml]
//                    [--long-keyframes 2000] [--memory-seconds 30] [--skip-memory]
//
// Without --map it teaches the office route (10 Hz) and builds its map in DIR first (XFeat where the
// model is found, ORB otherwise), which takes about two minutes.
#include <CLI/CLI.hpp>
#include <opencv2/core/utils/logger.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>

#include "ffi/config/yaml_section.hpp"
#include "ffi/mapformat/map_store.hpp"
#include "ffi/repeat/map_vision.hpp"
#include "ffi/repeat/repeat_config.hpp"
#include "ffi/repeat/repeat_loop.hpp"
#include "ffi/repeat/route_keyframes.hpp"
#include "ffi/robot/robot_factory.hpp"
#include "ffi/toolkit/map_builder.hpp"
#include "ffi/toolkit/telemetry_log.hpp"
#include "shared_data.hpp"
#include "sim_session.hpp"

namespace fs = std::filesystem;

namespace {

// kB from /proc/self/status ("VmHWM" peak resident set, "VmRSS" current).
long procStatusKb(const std::string& key) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key + ":", 0) == 0) return std::stol(line.substr(key.size() + 1));
  }
  return -1;
}

struct RepeatRun {
  ffi::repeat::RepeatOutcome outcome;
  std::vector<ffi::repeat::CycleRecord> records;
  double wall_s = 0.0;
};

struct RunRequest {
  fs::path map_file, world_file, config_file;  // config_file: a repeat YAML as ffi-repeat --config reads it ("": defaults)
  std::string scenario = "static";
  double max_duration_s = 600.0;                // unless the config file sets repeat.max_duration_s
  bool frozen_time = false;
};

// One closed-loop repeat, wired as ffi-repeat wires it (the robot factory; the compute time charged to
// simulated time unless `frozen_time`).
RepeatRun repeatInSimulator(const RunRequest& request) {
  ffi::repeat::RepeatConfig config;
  config.max_duration_s = request.max_duration_s;
  YAML::Node user_yaml;
  if (!request.config_file.empty()) {
    user_yaml = ffi::config::loadYamlFile(request.config_file);
    config = ffi::repeat::repeatConfigFromYaml(user_yaml, request.config_file.string());
  }
  const fs::path& map_file = request.map_file;
  const auto map = ffi::mapformat::MapStore::open(map_file);
  config.vision = ffi::repeat::visionForMap(config.vision, user_yaml, map.info(), map_file.string());
  auto extractor = ffi::vision::makeExtractor(config.vision);
  ffi::repeat::RouteKeyframes keyframes(map, "");
  ffi::robot::SimulatorRobot spec;
  spec.world = request.world_file;
  spec.scenario = request.scenario;
  spec.charge_compute_time = !request.frozen_time;
  if (const auto& g = keyframes.header(0).ground_truth) spec.start = ffi::sim::Pose{g->x, g->y, g->theta};
  auto robot = ffi::robot::openRobot(spec);
  const auto g = *robot->geometry();
  config.grid.robot_radius_m = g.radius_m;
  config.grid.lidar_x_m = g.lidar_x_m;
  config.grid.lidar_y_m = g.lidar_y_m;
  config.candidates.max_accel = g.max_accel;
  config.candidates.max_turn_accel = g.max_turn_accel;
  RepeatRun run;
  ffi::repeat::RepeatHooks hooks;
  hooks.telemetry = [&](const ffi::repeat::CycleRecord& r) {
    if (r.frame) run.records.push_back(r);
  };
  ffi::repeat::RepeatLoop loop(keyframes, *extractor, config, {robot->camera(), robot->lidar(), *robot->base(), robot->clock()}, hooks);
  const auto t0 = std::chrono::steady_clock::now();
  run.outcome = loop.run();
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

// The office keyframes repeated (one segment, no images) until the map holds `count` keyframes.
void writeLongMap(const fs::path& short_map, const fs::path& long_map, int count) {
  const auto src = ffi::mapformat::MapStore::open(short_map);
  auto info = src.info();
  info.map_id.clear();
  auto dst = ffi::mapformat::MapStore::create(long_map, info, /*overwrite=*/true);
  const auto segment = src.segments().front();
  const auto headers = src.keyframeHeaders(segment.id);
  dst.transaction([&] {
    const auto segment_id = dst.addSegment({0, "long", segment.source_session, ""});
    for (int i = 0; i < count; ++i) {
      auto kf = src.loadKeyframe(headers[static_cast<std::size_t>(i) % headers.size()].id);
      kf.header.segment_id = segment_id;
      kf.header.seq = i;
      kf.image.clear();
      kf.image_encoding.clear();
      dst.addKeyframe(kf);
    }
  });
}

// Runs this program as a child measuring memory on `map`; returns its "key value" lines.
std::map<std::string, double> childMemoryRun(const fs::path& map, const fs::path& world, double seconds) {
  const std::string cmd = "/proc/" + std::to_string(::getpid()) + "/exe --memory-run '" + map.string() + "' --world '" + world.string() +
                          "' --memory-seconds " + std::to_string(seconds);
  std::map<std::string, double> out;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return out;
  char key[64];
  double value = 0;
  while (std::fscanf(pipe, "%63s %lf", key, &value) == 2) out[key] = value;
  ::pclose(pipe);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  CLI::App app{"repeat_benchmark: per-stage latency, decisions per second and memory of the repeat loop"};
  fs::path work = fs::temp_directory_path() / "ffi-repeat-benchmark", map_file, world_file, memory_run, config_file;
  std::string scenario = "static";
  int long_keyframes = 2000;
  double memory_seconds = 30.0;
  bool frozen_time = false, skip_memory = false;
  app.add_option("--work", work, "folder for the taught session and the maps")->capture_default_str();
  app.add_option("--map", map_file, "an existing map of --world's route (default: teach and build the office route)");
  app.add_option("--world", world_file, "simulator world of --map");
  app.add_option("--scenario", scenario, "the world's scenario to repeat in (e.g. winter on michigan_park.yaml)")->capture_default_str();
  app.add_option("--config", config_file, "repeat configuration YAML, as ffi-repeat --config reads it")->check(CLI::ExistingFile);
  app.add_flag("--skip-memory", skip_memory, "only the closed-loop run, not the two memory runs");
  app.add_option("--long-keyframes", long_keyframes, "keyframes of the long map for the memory measurement")->capture_default_str();
  app.add_option("--memory-seconds", memory_seconds, "simulated seconds of repeat in each memory run")->capture_default_str();
  app.add_option("--memory-run", memory_run, "(internal) repeat MAP for --memory-seconds and print peak memory");
  app.add_flag("--frozen-time", frozen_time, "do not charge the loop's compute time to simulated time (every frame is processed)");
  CLI11_PARSE(app, argc, argv);
  try {
    if (!memory_run.empty()) {
      const long before = procStatusKb("VmRSS");
      const auto run = repeatInSimulator({memory_run, world_file, {}, "static", memory_seconds, frozen_time});
      std::printf("rss_before_kb %ld\nrss_after_kb %ld\npeak_rss_kb %ld\nframes %d\nfinal_keyframe %zu\n", before, procStatusKb("VmRSS"),
                  procStatusKb("VmHWM"), run.outcome.frames, run.outcome.final_keyframe);
      return 0;
    }
    if (map_file.empty()) {
      world_file = fs::path(FFI_SOURCE_DIR) / "samples/worlds/office.yaml";
      fs::create_directories(work);
      map_file = work / "office.ffimap";
      if (!fs::exists(map_file)) {
        std::cout << "teaching the office route in the simulator (10 Hz) ..." << std::endl;
        ffi::test::SimSessionRequest request{world_file.string(), "static", {}, 10.0, 1};
        ffi::test::recordSimSession(request, work / "office.ffisession");
        std::cout << "building its map ..." << std::endl;
        ffi::toolkit::MapBuildConfig build;
        ffi::toolkit::MapBuilder(build).build({work / "office.ffisession"}, map_file, true);
      }
    } else if (world_file.empty()) {
      std::cerr << "repeat_benchmark: --map needs --world\n";
      return 2;
    }

    std::cout << "repeating " << map_file.string() << " in closed loop (scenario " << scenario << ")"
              << (frozen_time ? ", every frame (frozen time)" : ", compute time charged to simulated time") << " ..." << std::endl;
    const auto run = repeatInSimulator({map_file, world_file, config_file, scenario, 600.0, frozen_time});
    const auto map = ffi::mapformat::MapStore::open(map_file);
    const auto summary = ffi::toolkit::summarizeTelemetry(run.records);
    std::size_t matched = 0;
    for (const auto& r : run.records) matched += r.matched.size();
    std::printf("\nfeatures %s, %d frames (%lld dropped while busy) in %.1f s of simulated time, status %s, %.2f keyframes matched per frame\n",
                map.info().features.name.c_str(), run.outcome.frames, static_cast<long long>(run.outcome.frames_dropped), run.outcome.duration_s,
                ffi::repeat::toString(run.outcome.status),
                run.records.empty() ? 0.0 : static_cast<double>(matched) / static_cast<double>(run.records.size()));
    std::printf("%-11s %8s %8s %8s %8s\n", "stage", "p50 ms", "p95 ms", "mean ms", "max ms");
    for (const auto& stage : ffi::toolkit::kStageOrder) {
      const auto it = summary.timings.find(stage);
      if (it == summary.timings.end()) continue;
      const auto& t = it->second;
      std::printf("%-11s %8.2f %8.2f %8.2f %8.2f\n", stage.c_str(), t.p50_ms, t.p95_ms, t.mean_ms, t.max_ms);
    }
    std::printf("decisions per second: %.1f (mean cycle), %.1f at the p95 cycle; %.1f per simulated second (what the robot saw); "
                "whole loop with the simulator's rendering and physics: %.1f frames/s of wall time\n",
                summary.decisions_per_s, 1000.0 / summary.timings.at("total").p95_ms,
                run.outcome.duration_s > 0 ? run.outcome.frames / run.outcome.duration_s : 0.0, static_cast<double>(run.outcome.frames) / run.wall_s);

    if (skip_memory) return 0;
    const fs::path long_map = work / "long.ffimap";
    std::cout << "\nwriting a map of " << long_keyframes << " keyframes ..." << std::endl;
    writeLongMap(map_file, long_map, long_keyframes);
    const auto short_mem = childMemoryRun(map_file, world_file, memory_seconds);
    const auto long_mem = childMemoryRun(long_map, world_file, memory_seconds);
    const auto kf = [](const fs::path& p) { return ffi::mapformat::MapStore::open(p).keyframeCount(); };
    std::printf("memory over %.0f s of repeat (%g frames): peak RSS %.1f MB with %lld keyframes, %.1f MB with %lld keyframes (map file %.0f MB)\n",
                memory_seconds, long_mem.count("frames") ? long_mem.at("frames") : 0.0,
                short_mem.count("peak_rss_kb") ? short_mem.at("peak_rss_kb") / 1024.0 : -1.0, static_cast<long long>(kf(map_file)),
                long_mem.count("peak_rss_kb") ? long_mem.at("peak_rss_kb") / 1024.0 : -1.0, static_cast<long long>(kf(long_map)),
                static_cast<double>(fs::file_size(long_map)) / 1e6);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "repeat_benchmark: " << e.what() << "\n";
    return 2;
  }
}
