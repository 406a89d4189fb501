#pragma once
// Parameters of `ffi-map build`, loadable from YAML (sections `build:` and `vision:`), and written in full
// into every map's meta table (build_parameters).

#include <yaml-cpp/yaml.h>

#include <string>

#include "ffi/toolkit/keyframe_selector.hpp"
#include "ffi/vision/vision_config.hpp"

namespace ffi::toolkit {

// How a keyframe's image is stored in the map: as JPEG (re-encoded unless the session's frame already is
// JPEG), as lossless PNG, or with the session's encoding as it is.
enum class KeyframeImageEncoding { Jpeg, Png, Source };

// How a keyframe's descriptors are stored: float16, float32 or int8 (round(127 x) of unit-length
// descriptors; binary descriptors are always stored as they are).
enum class StoredDescriptors { Float16, Float32, Int8 };

struct MapBuildConfig {
  KeyframeSelectionConfig keyframes;
  vision::VisionConfig vision;
  bool store_images = true;  // keep each keyframe's encoded image in the map (reports, thumbnails)
  KeyframeImageEncoding image_encoding = KeyframeImageEncoding::Jpeg;
  int image_quality = 85;    // JPEG quality of re-encoded keyframe images (1..100)
  StoredDescriptors descriptors = StoredDescriptors::Int8;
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
