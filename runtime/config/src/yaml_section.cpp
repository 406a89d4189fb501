#include "ffi/config/yaml_section.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace ffi::config {

YamlSection::YamlSection(YAML::Node node, std::string where) : node_(std::move(node)), where_(std::move(where)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    throw ConfigError(where_ + ": expected a mapping of keys to values");
  }
}

YamlSection YamlSection::child(const std::string& key) {
  seen_.insert(key);
  const YAML::Node sub = node_[key];
  return YamlSection(sub.IsDefined() ? sub : YAML::Node(), where_ + "." + key);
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
