#include "build_command.hpp"

#include <iostream>
#include <nlohmann/json.hpp>

#include "command_support.hpp"
#include "ffi/config/yaml_section.hpp"
#include "ffi/mapformat/errors.hpp"
#include "ffi/toolkit/map_builder.hpp"
#include "ffi/vision/vision_error.hpp"
#include "progress_bar.hpp"

namespace ffi::toolkit {

namespace {

struct BuildOptions {
  std::vector<std::string> sessions;
  std::string output;
  bool force = false, json = false;
  VisionOptions vision;
};

MapBuildConfig loadConfig(const BuildOptions& o) {
  MapBuildConfig config;
  try {
    if (!o.vision.config_file.empty()) {
      config = mapBuildConfigFromYaml(config::loadYamlFile(o.vision.config_file), o.vision.config_file);
    }
  } catch (const config::ConfigError& e) {
    throw CommandFailure(kExitError, e.what());
  }
  const vision::VisionConfig overrides = o.vision.load();  // --features / --model on top of the file
  config.vision.backend = overrides.backend;
  config.vision.xfeat.model_path = overrides.xfeat.model_path;
  return config;
}

nlohmann::json toJson(const MapBuildReport& r) {
  nlohmann::json j;
  j["output"] = r.output.string();
  j["backend"] = r.backend;
  j["keyframes"] = r.keyframes();
  for (const auto& s : r.segments) {
    j["segments"].push_back({{"session", s.session_path},        {"segment", s.segment_name},
                             {"frames", s.frames},                {"unusable_frames", s.unusable_frames},
                             {"keyframes", s.keyframes},          {"gaps", s.gaps},
                             {"length_m", s.length_m},            {"mean_spacing_m", s.mean_spacing_m},
                             {"mean_abs_flow_px", s.mean_abs_flow_px}, {"max_abs_flow_px", s.max_abs_flow_px},
                             {"mean_inliers", s.mean_inliers},    {"warnings", s.warnings}});
  }
  return j;
}

void printSummary(const MapBuildReport& r) {
  std::printf("built %s with %s features: %d keyframes in %zu segment(s)\n", r.output.c_str(), r.backend.c_str(),
              r.keyframes(), r.segments.size());
  for (const auto& s : r.segments) {
    std::printf("  segment '%s' from %s\n", s.segment_name.c_str(), s.session_path.c_str());
    std::printf("    %d frames (%d unusable) -> %d keyframes, %.2f m long, mean spacing %.2f m\n", s.frames,
                s.unusable_frames, s.keyframes, s.length_m, s.mean_spacing_m);
    std::printf("    edge flow |f|: mean %.1f px, max %.1f px; mean inliers %.0f; gaps %d\n", s.mean_abs_flow_px,
                s.max_abs_flow_px, s.mean_inliers, s.gaps);
    for (const auto& w : s.warnings) std::printf("    warning: %s\n", w.c_str());
  }
}

int runBuild(const BuildOptions& o) {
  const MapBuildConfig config = loadConfig(o);
  ProgressBar bar;
  MapBuilder builder(config, [&bar](const BuildProgress& p) {
    bar.update(std::filesystem::path(p.session).filename().string(), p.frame, p.frames,
               std::to_string(p.keyframes) + " keyframes");
  });
  std::vector<std::filesystem::path> sessions(o.sessions.begin(), o.sessions.end());
  MapBuildReport report;
  try {
    report = builder.build(sessions, o.output, o.force);
  } catch (const BuildError& e) {
    throw CommandFailure(kExitError, e.what());
  } catch (const vision::VisionError& e) {
    throw CommandFailure(kExitError, e.what());
  } catch (const mapformat::MapFormatError& e) {
    throw CommandFailure(kExitError, e.what());
  }
  bar.done();
  if (o.json) {
    std::cout << toJson(report).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else {
    printSummary(report);
  }
  return kExitOk;
}

}  // namespace

void addBuildCommand(CLI::App& app) {
  auto o = std::make_shared<BuildOptions>();
  CLI::App* cmd = app.add_subcommand("build", "Build a keyframe-graph map from one or more recorded sessions");
  cmd->add_option("sessions", o->sessions, "recorded sessions (.ffisession); one segment each")->required();
  cmd->add_option("-o,--output", o->output, "map file to write (.ffimap)")->required();
  cmd->add_flag("--force", o->force, "replace an existing map file");
  cmd->add_flag("--json", o->json, "print the build summary as JSON");
  o->vision.add(*cmd);
  cmd->footer("The configuration file may hold `build:` (keyframe selection, workers, ...) and `vision:` "
              "sections; docs/configuration.md lists every key. The effective configuration is stored in the map.");
  cmd->callback([o] { runBuild(*o); });
}

}  // namespace ffi::toolkit
