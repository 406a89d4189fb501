#pragma once
// The live features must be made exactly as the map's were: the backend and the extractor parameters
// that define the descriptors (XFeat: top_k, detection_threshold, nms_size, fit, padding_margin_px; ORB:
// all of its parameters) come from the map's stored build parameters. A configuration that sets one of
// them to another value is refused, naming the key, both values and the map.

#include <yaml-cpp/yaml.h>

#include "ffi/mapformat/map_records.hpp"
#include "ffi/vision/feature_extractor.hpp"
#include "ffi/vision/vision_config.hpp"

namespace ffi::repeat {

// `user_root`: the user's YAML (may be null: nothing set). `configured`: the vision configuration read
// from it. Returns `configured` with the descriptor-defining values and the backend taken from the map.
// Throws config::ConfigError for a conflicting override or unreadable build parameters.
// A map whose features are neither xfeat nor orb is refused.
vision::VisionConfig visionForMap(const vision::VisionConfig& configured, const YAML::Node& user_root, const mapformat::MapInfo& map,
                                  const std::string& map_file);

// The extractor made for the repeat against what the map records: the same backend and, where the map
// recorded one, the same model file (SHA-256): descriptors of another XFeat model match nothing. Throws
// config::ConfigError naming both.
void checkExtractorForMap(const vision::ExtractorIdentity& live, const mapformat::MapInfo& map, const std::string& map_file);

}  // namespace ffi::repeat
