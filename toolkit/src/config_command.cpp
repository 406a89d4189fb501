#include "config_command.hpp"

#include <iostream>

#include "command_support.hpp"
#include "ffi/config/yaml_section.hpp"
#include "ffi/toolkit/map_build_config.hpp"

namespace ffi::toolkit {

void addConfigCommand(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "config", "Print the effective configuration (every key with its value): the defaults, overridden by --config FILE");
  cmd->add_option("--config", *file, "YAML configuration file to check and merge")->check(CLI::ExistingFile);
  auto reference = std::make_shared<bool>(false);
  cmd->add_flag("--reference", *reference, "print every build and vision parameter (default, unit, range, meaning) as Markdown instead");
  cmd->callback([file, reference] {
    if (*reference) {
      std::cout << "| key | default | unit | range | meaning |\n|---|---|---|---|---|\n" << buildConfigMarkdown() << vision::visionConfigMarkdown();
      return;
    }
    MapBuildConfig config;
    try {
      if (!file->empty()) config = mapBuildConfigFromYaml(config::loadYamlFile(*file), *file);
    } catch (const config::ConfigError& e) {
      throw CommandFailure(kExitError, e.what());
    }
    YAML::Emitter out;
    out << toYaml(config);
    std::cout << "# ffi-vtr configuration; docs/configuration.md explains every key\n" << out.c_str() << "\n";
  });
}

}  // namespace ffi::toolkit
