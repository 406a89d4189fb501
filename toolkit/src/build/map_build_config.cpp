#include "ffi/toolkit/map_build_config.hpp"

namespace ffi::toolkit {

MapBuildConfig mapBuildConfigFromYaml(const YAML::Node& root, const std::string& source) {
  MapBuildConfig c;
  config::YamlSection build(root["build"], source + ": build");
  build.read("store_images", c.store_images).read("workers", c.workers).read("max_gap_s", c.max_gap_s);
  build.read("min_features", c.min_features);
  auto k = build.child("keyframes");
  k.read("min_displacement_px", c.keyframes.min_displacement_px).read("max_flow_px", c.keyframes.max_flow_px);
  k.read("min_inliers", c.keyframes.min_inliers);
  k.finish();
  build.finish();
  c.vision = vision::visionConfigFromYaml(config::YamlSection(root["vision"], source + ": vision"));
  if (c.workers < 1) throw config::ConfigError(source + ": build.workers must be >= 1");
  return c;
}

YAML::Node toYaml(const MapBuildConfig& c) {
  YAML::Node n;
  n["build"]["store_images"] = c.store_images;
  n["build"]["workers"] = c.workers;
  n["build"]["max_gap_s"] = c.max_gap_s;
  n["build"]["min_features"] = c.min_features;
  n["build"]["keyframes"]["min_displacement_px"] = c.keyframes.min_displacement_px;
  n["build"]["keyframes"]["max_flow_px"] = c.keyframes.max_flow_px;
  n["build"]["keyframes"]["min_inliers"] = c.keyframes.min_inliers;
  n["vision"] = vision::toYaml(c.vision);
  return n;
}

}  // namespace ffi::toolkit
