#include "command_support.hpp"

#include "ffi/config/yaml_section.hpp"

namespace ffi::toolkit {

void VisionOptions::add(CLI::App& command) {
  command.add_option("--config", config_file, "YAML configuration file (its `vision:` section is used)")
      ->check(CLI::ExistingFile);
  command.add_option("--features", features, "feature backend: auto (XFeat when its model is found, else ORB), xfeat, orb")
      ->check(CLI::IsMember({"auto", "xfeat", "orb"}));
  command.add_option("--model", model, "XFeat ONNX model (default: $FFI_XFEAT_MODEL, then $FFI_SHARED_DIR/models/xfeat_480x640.onnx)");
}

vision::VisionConfig VisionOptions::load() const {
  vision::VisionConfig config;
  try {
    if (!config_file.empty()) {
      const YAML::Node root = config::loadYamlFile(config_file);
      config::refuseUnknownSections(root, config_file);
      config = vision::visionConfigFromYaml(config::YamlSection(root["vision"], config_file + ": vision"));
    }
  } catch (const config::ConfigError& e) {
    throw CommandFailure(kExitError, e.what());
  }
  if (features == "xfeat") config.backend = vision::Backend::XFeat;
  if (features == "orb") config.backend = vision::Backend::Orb;
  if (features == "auto") config.backend = vision::Backend::Auto;
  if (!model.empty()) config.xfeat.model_path = model;
  return config;
}

}  // namespace ffi::toolkit
