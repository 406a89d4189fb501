#include "ffi/config/yaml_section.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace ffi::config {

YamlSection::YamlSection(YAML::Node node, std::string where) : where_(std::move(where)) {
  // A missing key's node (yaml-cpp's "zombie") throws on every query: treat it as an empty section.
  node_ = node.IsDefined() ? node : YAML::Node();
  if (!node_.IsNull() && !node_.IsMap()) {
    throw ConfigError(where_ + ": expected a mapping of keys to values");
  }
}

YamlSection YamlSection::child(const std::string& key) {
  seen_.insert(key);
  if (!node_.IsMap() || !node_[key]) return YamlSection(YAML::Node(), where_ + "." + key);
  return YamlSection(node_[key], where_ + "." + key);
}

void YamlSection::finish() const {
  if (!node_.IsMap()) return;
  std::string unknown;
  for (const auto& entry : node_) {
    const auto key = entry.first.as<std::string>();
    if (!seen_.count(key)) unknown += (unknown.empty() ? "" : ", ") + key;
  }
  if (!unknown.empty()) throw ConfigError(where_ + ": unknown key(s): " + unknown + " (check the spelling in docs/configuration.md)");
}

void refuseUnknownSections(const YAML::Node& root, const std::string& source) {
  static const std::set<std::string> kSections{"build", "repeat", "vision"};
  if (!root.IsDefined() || root.IsNull()) return;  // an empty file: every default
  if (!root.IsMap()) throw ConfigError(source + ": expected a mapping of sections (build:, vision:, repeat:)");
  std::string unknown;
  for (const auto& entry : root) {
    const auto key = entry.first.as<std::string>();
    if (!kSections.count(key)) unknown += (unknown.empty() ? "" : ", ") + key;
  }
  if (!unknown.empty()) {
    throw ConfigError(source + ": unknown section(s): " + unknown + " (a configuration file holds build:, vision: and repeat:; check the spelling in docs/configuration.md)");
  }
}

std::string shortDecimal(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.7g", value);
  return text;
}

YAML::Node loadYamlFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw ConfigError(path + ": configuration file not found");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": not valid YAML: " + e.what());
  }
}

}  // namespace ffi::config
