#include "ffi/toolkit/map_build_config.hpp"

#include <sstream>

#include "ffi/config/field_table.hpp"

namespace ffi::toolkit {

namespace {

using config::enumMember;
using config::FieldTable;

const std::map<std::string, KeyframeImageEncoding> kImageEncodings{
    {"jpeg", KeyframeImageEncoding::Jpeg}, {"png", KeyframeImageEncoding::Png}, {"source", KeyframeImageEncoding::Source}};
const std::map<std::string, StoredDescriptors> kDescriptorEncodings{
    {"f16", StoredDescriptors::Float16}, {"f32", StoredDescriptors::Float32}, {"i8", StoredDescriptors::Int8}};

const FieldTable<MapBuildConfig> kBuild{
    {"store_images", &MapBuildConfig::store_images, "", 0, 0, "keep each keyframe's encoded image in the map (reports, thumbnails, re-extraction)"},
    {"image_encoding", enumMember(&MapBuildConfig::image_encoding, kImageEncodings), "", 0, 0,
     "stored keyframe images: JPEG (re-encoded where the session's frame is not JPEG; 83 to 92 kB for a simulated 640x480 frame at quality 85), lossless PNG (about 600 kB), or the session's encoding as it is"},
    {"image_quality", &MapBuildConfig::image_quality, "", 1, 100, "JPEG quality of stored keyframe images that are re-encoded"},
    {"descriptors", enumMember(&MapBuildConfig::descriptors, kDescriptorEncodings), "", 0, 0,
     "stored float descriptors: int8 (each row's direction in signed bytes, 64 B per XFeat keypoint), float16 (128 B) or float32 (256 B); binary ones (ORB) as they are"},
    {"workers", &MapBuildConfig::workers, "threads", 1, 64, "frames decoded and featurised in parallel (one extractor each)"},
    {"max_gap_s", &MapBuildConfig::max_gap_s, "s", 0.001, 3600, "a longer pause between consecutive usable frames is reported as a warning"},
    {"min_features", &MapBuildConfig::min_features, "features", 1, 100000, "frames with fewer features are unusable (too dark, blurred, lens covered)"},
};
const FieldTable<KeyframeSelectionConfig> kKeyframes{
    {"min_displacement_px", &KeyframeSelectionConfig::min_displacement_px, "px", 0.5, 10000,
     "mean 2D displacement of the verified matches since the last keyframe that starts a new one (the authors' code: 5 px at 1280x720; larger here, for 640x480 and fewer keyframes)"},
    {"max_flow_px", &KeyframeSelectionConfig::max_flow_px, "px", 0.5, 10000, "absolute x-flow since the last keyframe that starts a new one (turns)"},
    {"min_inliers", &KeyframeSelectionConfig::min_inliers, "matches", 8, 100000,
     "below this many verified matches with the last keyframe the overlap counts as lost: the previous frame becomes a keyframe"},
};

// Every section of `build:` with its struct and table, in file order.
template <class Config, class Visitor>
void forEachSection(Config& c, Visitor&& visit) {
  visit("", c, kBuild);
  visit("keyframes", c.keyframes, kKeyframes);
}

std::string prefixed(const std::string& section) { return section.empty() ? "build" : "build." + section; }

}  // namespace

MapBuildConfig mapBuildConfigFromYaml(const YAML::Node& root, const std::string& source) {
  config::refuseUnknownSections(root, source);
  MapBuildConfig c;
  config::YamlSection build(root["build"], source + ": build");
  forEachSection(c, [&](const std::string& name, auto& part, const auto& table) {
    if (name.empty()) {
      config::readFields(build, part, table);
      return;
    }
    auto child = build.child(name);
    config::readFields(child, part, table);
    child.finish();
  });
  build.finish();
  c.vision = vision::visionConfigFromYaml(config::YamlSection(root["vision"], source + ": vision"));
  validate(c);  // a value outside its range is refused where it is read
  return c;
}

YAML::Node toYaml(const MapBuildConfig& c) {
  YAML::Node n;
  forEachSection(c, [&](const std::string& name, const auto& part, const auto& table) {
    config::writeFields(name.empty() ? n["build"] : n["build"][name], part, table);
  });
  n["vision"] = vision::toYaml(c.vision);
  return n;
}

void validate(const MapBuildConfig& c) {
  vision::validate(c.vision);
  forEachSection(c, [&](const std::string& name, const auto& part, const auto& table) { config::validateFields(part, table, prefixed(name)); });
}

std::string buildConfigMarkdown() {
  const MapBuildConfig defaults;
  std::ostringstream out;
  forEachSection(defaults, [&](const std::string& name, const auto& part, const auto& table) { out << config::markdownRows(part, table, prefixed(name)); });
  return out.str();
}

}  // namespace ffi::toolkit
