#pragma once
// Every vision parameter in one struct, loadable from and writable to YAML (section `vision:`). One field
// table per struct (vision_config.cpp) gives the reader, the writer, the range check and the rows of
// docs/configuration.md.

#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>

#include "ffi/config/yaml_section.hpp"
#include "ffi/vision/feature_extractor.hpp"
#include "ffi/vision/flow_estimator.hpp"
#include "ffi/vision/orb_extractor.hpp"
#include "ffi/vision/xfeat_extractor.hpp"

namespace ffi::vision {

enum class Backend {
  Auto,   // XFeat when its model file is found, ORB otherwise
  XFeat,
  Orb,
};

struct VisionConfig {
  Backend backend = Backend::Auto;
  XFeatConfig xfeat;
  OrbConfig orb;
  FlowEstimatorConfig estimator;
};

VisionConfig visionConfigFromYaml(config::YamlSection section);  // throws config::ConfigError
YAML::Node toYaml(const VisionConfig& config);
// Throws config::ConfigError naming the first key outside its range (NaN is outside every range).
void validate(const VisionConfig& config);
// The rows of docs/configuration.md for `vision.*`, from the field tables.
std::string visionConfigMarkdown();

// The extractor the configuration asks for. Backend::Auto falls back to ORB when no model is found;
// an explicit XFeat backend with a missing or bad model throws VisionError.
std::unique_ptr<FeatureExtractor> makeExtractor(const VisionConfig& config);

// For ORB the matcher settings that make sense differ (Hamming); this returns `config` with the
// estimator adjusted to the backend actually built, so a map records what was used.
Backend resolvedBackend(const VisionConfig& config);
const char* toString(Backend backend);

}  // namespace ffi::vision
