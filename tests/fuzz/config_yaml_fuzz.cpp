// Configuration files: every section (build:, vision:, repeat:) from one YAML document is loaded and
// validated or refused with an exception.
#include <yaml-cpp/yaml.h>

#include <exception>

#include "ffi/repeat/repeat_config.hpp"
#include "ffi/toolkit/map_build_config.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  YAML::Node root;
  try {
    root = YAML::Load(ffi::fuzz::inputText(data, size));
  } catch (const std::exception&) {
    return 0;
  }
  try {
    (void)ffi::toolkit::mapBuildConfigFromYaml(root, "fuzz.yaml");
  } catch (const std::exception&) {
  }
  try {
    (void)ffi::repeat::repeatConfigFromYaml(root, "fuzz.yaml");
  } catch (const std::exception&) {
  }
  return 0;
}
