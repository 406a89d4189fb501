#include "ffi/repeat/map_vision.hpp"

#include "ffi/config/yaml_section.hpp"

namespace ffi::repeat {

namespace {

constexpr const char* kDescriptorKeys[][2] = {
    {"xfeat", "top_k"},      {"xfeat", "detection_threshold"}, {"xfeat", "nms_size"},   {"xfeat", "fit"},
    {"xfeat", "padding_margin_px"}, {"orb", "max_features"},   {"orb", "scale_factor"}, {"orb", "levels"},
    {"orb", "edge_threshold"},      {"orb", "fast_threshold"}};

bool sameScalar(const YAML::Node& a, const YAML::Node& b) {
  if (!a.IsScalar() || !b.IsScalar()) return false;
  try {
    return std::abs(a.as<double>() - b.as<double>()) <= 1e-6 * std::max(1.0, std::abs(b.as<double>()));
  } catch (const YAML::Exception&) {
    return a.Scalar() == b.Scalar();
  }
}

}  // namespace

vision::VisionConfig visionForMap(const vision::VisionConfig& configured, const YAML::Node& user_root, const mapformat::MapInfo& map,
                                  const std::string& map_file) {
  vision::VisionConfig out = configured;
  if (map.features.name != "xfeat" && map.features.name != "orb") {
    throw config::ConfigError(map_file + ": the map's features are '" + map.features.name +
                              "', which this build cannot extract (xfeat or orb); rebuild the map from its sessions with ffi-map build");
  }
  out.backend = map.features.name == "xfeat" ? vision::Backend::XFeat : vision::Backend::Orb;
  if (map.build_parameters_yaml.empty()) return out;  // an old or hand-made map: the defaults
  YAML::Node stored;
  try {
    stored = YAML::Load(map.build_parameters_yaml);
  } catch (const YAML::Exception& e) {
    throw config::ConfigError(map_file + ": the stored build parameters are not readable YAML (" + e.what() + "); rebuild the map");
  }
  const vision::VisionConfig from_map = vision::visionConfigFromYaml(config::YamlSection(stored["vision"], map_file + " (build_parameters): vision"));
  const YAML::Node map_yaml = vision::toYaml(from_map);
  const YAML::Node user_vision = user_root && user_root.IsMap() ? user_root["vision"] : YAML::Node();
  for (const auto& [section, key] : kDescriptorKeys) {
    if (!user_vision || !user_vision.IsMap() || !user_vision[section] || !user_vision[section].IsMap()) continue;
    const YAML::Node set = user_vision[section][key];
    if (!set || set.IsNull()) continue;
    const YAML::Node want = map_yaml[section][key];
    if (!sameScalar(set, want)) {
      throw config::ConfigError(std::string("vision.") + section + "." + key + " = " + YAML::Dump(set) + " differs from the map's " +
                                YAML::Dump(want) + " (" + map_file + "): it defines the descriptors, so live features would not match the map's; "
                                "remove it from the configuration or rebuild the map with it");
    }
  }
  // Settings that do not change a feature stay this machine's: where the model is, and how it runs.
  const vision::XFeatConfig local = out.xfeat;
  out.xfeat = from_map.xfeat;
  out.xfeat.model_path = local.model_path;
  out.xfeat.threads = local.threads;
  out.xfeat.unfold_as_convolution = local.unfold_as_convolution;
  out.xfeat.engine = local.engine;
  out.orb = from_map.orb;
  return out;
}

void checkExtractorForMap(const vision::ExtractorIdentity& live, const mapformat::MapInfo& map, const std::string& map_file) {
  if (live.name != map.features.name) {
    throw config::ConfigError(map_file + ": the map's features are " + map.features.name + ", the extractor is " + live.name);
  }
  if (!map.features.model_sha256.empty() && live.model_sha256 != map.features.model_sha256) {
    throw config::ConfigError(map_file + ": the map was built with the XFeat model " + map.features.model_sha256.substr(0, 12) +
                              "..., this model is " + (live.model_sha256.empty() ? std::string("unknown") : live.model_sha256.substr(0, 12) + "...") +
                              ": descriptors of different models do not match; give the map's model (--config vision.xfeat.model_path, "
                              "FFI_XFEAT_MODEL) or rebuild the map with this one");
  }
}

}  // namespace ffi::repeat
