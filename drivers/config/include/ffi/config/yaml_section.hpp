#pragma once
// Reading configuration structs from YAML with errors that name the key, and refusing unknown keys
// (a typo in a parameter name must not silently fall back to the default).

#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

namespace ffi::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class YamlSection {
 public:
  // `where` names the source for messages: a file name plus the key path, e.g. "repeat.yaml: vision.xfeat".
  YamlSection(YAML::Node node, std::string where);

  // Overwrites `value` when `key` is present; keeps the default otherwise.
  template <class T>
  YamlSection& read(const std::string& key, T& value) {
    seen_.insert(key);
    if (!node_.IsMap() || !node_[key]) return *this;
    const YAML::Node child = node_[key];
    if (child.IsNull()) return *this;
    try {
      value = child.as<T>();
    } catch (const YAML::Exception&) {
      throw ConfigError(where_ + "." + key + ": cannot read '" + YAML::Dump(child) + "' as the expected type");
    }
    return *this;
  }

  // For enums: `names` maps the YAML spelling to the value.
  template <class E>
  YamlSection& readEnum(const std::string& key, E& value, const std::map<std::string, E>& names) {
    std::string text;
    const bool present = node_.IsMap() && node_[key] && !node_[key].IsNull();
    read(key, text);
    if (!present) return *this;
    const auto it = names.find(text);
    if (it == names.end()) {
      std::string allowed;
      for (const auto& [name, _] : names) allowed += (allowed.empty() ? "" : ", ") + name;
      throw ConfigError(where_ + "." + key + ": '" + text + "' is not one of " + allowed);
    }
    value = it->second;
    return *this;
  }

  // Marks `key` as known without reading it (the caller parses that node itself: a list, a mapping).
  YamlSection& consumed(const std::string& key) {
    seen_.insert(key);
    return *this;
  }

  // A nested mapping; an absent key gives an empty section (all defaults).
  YamlSection child(const std::string& key);

  // Throws ConfigError listing keys that were never read.
  void finish() const;

 private:
  YAML::Node node_;
  std::string where_;
  std::set<std::string> seen_;
};

// Loads a YAML file; throws ConfigError naming the file on a missing file or a syntax error.
YAML::Node loadYamlFile(const std::string& path);

// The sections a configuration file may hold (one file may serve every command: build, vision, repeat).
// Throws ConfigError naming any other top-level key (a misspelled `repaet:` would otherwise be skipped
// and every repeat parameter silently left at its default) or a document that is not a mapping.
void refuseUnknownSections(const YAML::Node& root, const std::string& source);

// A number as the short decimal people write (0.05, not 0.0500000007), for writing YAML.
std::string shortDecimal(double value);

// Reverse lookup for writing enums.
template <class E>
std::string enumName(E value, const std::map<std::string, E>& names) {
  for (const auto& [name, v] : names) {
    if (v == value) return name;
  }
  return "?";
}

}  // namespace ffi::config
