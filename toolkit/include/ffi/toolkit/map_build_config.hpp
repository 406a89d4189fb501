#pragma once
// Parameters of `ffi-map build`, loadable from YAML (sections `build:` and `vision:`), and written in full
// into every map's meta table (build_parameters).

#include <yaml-cpp/yaml.h>

#include <string>

#include "ffi/toolkit/keyframe_selector.hpp"
#include "ffi/vision/vision_config.hpp"

namespace ffi::toolkit {

struct MapBuildConfig {
  KeyframeSelectionConfig keyframes;
  vision::VisionConfig vision;
  bool store_images = true;  // keep each keyframe's encoded image in the map (reports, thumbnails)
  int workers = 2;           // frames decoded and featurised in parallel
  double max_gap_s = 1.0;    // a longer pause between consecutive frames is reported (seconds)
  int min_features = 30;     // frames with fewer features are unusable (too dark, blurred, covered)
  // Units, ranges and meanings: the field tables in map_build_config.cpp (docs/configuration.md).
};

// `root` is the whole YAML document; its `build:` and `vision:` sections are read and validated. Throws
// ConfigError naming the key (unknown keys, wrong types, values outside their range).
MapBuildConfig mapBuildConfigFromYaml(const YAML::Node& root, const std::string& source);
YAML::Node toYaml(const MapBuildConfig& config);  // {build: ..., vision: ...}
// Throws ConfigError for the first value outside its range (NaN and infinities included).
void validate(const MapBuildConfig& config);
// The rows of docs/configuration.md for `build:` (key, default, unit, range, meaning).
std::string buildConfigMarkdown();

}  // namespace ffi::toolkit
