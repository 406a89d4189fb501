// docs/configuration.md lists exactly the keys the configuration writes.

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "ffi/repeat/repeat_config.hpp"
#include "ffi/toolkit/map_build_config.hpp"

namespace {

void collectKeys(const YAML::Node& node, const std::string& prefix, std::set<std::string>& out) {
  for (const auto& entry : node) {
    const std::string key = prefix.empty() ? entry.first.as<std::string>() : prefix + "." + entry.first.as<std::string>();
    if (entry.second.IsMap()) {
      collectKeys(entry.second, key, out);
    } else {
      out.insert(key);
    }
  }
}

}  // namespace

TEST(ConfigurationDocs, EveryKeyIsDocumentedAndEveryDocumentedKeyExists) {
  std::set<std::string> code;
  collectKeys(ffi::toolkit::toYaml(ffi::toolkit::MapBuildConfig{}), "", code);
  collectKeys(ffi::repeat::toYaml(ffi::repeat::RepeatConfig{}), "", code);
  std::ifstream in(std::string(FFI_SOURCE_DIR) + "/docs/configuration.md");
  std::set<std::string> documented;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| `", 0) != 0) continue;
    const auto end = line.find('`', 3);
    documented.insert(line.substr(3, end - 3));
  }
  for (const auto& key : code) EXPECT_TRUE(documented.count(key)) << key << " is not in docs/configuration.md";
  for (const auto& key : documented) EXPECT_TRUE(code.count(key)) << "docs/configuration.md lists " << key << ", which the code does not have";
  EXPECT_GT(code.size(), 25u);
}

// The build, vision and repeat rows are the field tables' own text: default, unit, range and meaning
// (`ffi-repeat --config-reference` prints them).
TEST(ConfigurationDocs, BuildRepeatAndVisionRowsAreGeneratedFromTheFieldTables) {
  std::ifstream in(std::string(FFI_SOURCE_DIR) + "/docs/configuration.md");
  std::map<std::string, std::string> documented;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| `repeat.", 0) != 0 && line.rfind("| `vision.", 0) != 0 && line.rfind("| `build.", 0) != 0) continue;
    documented[line.substr(3, line.find('`', 3) - 3)] = line;
  }
  std::istringstream generated(ffi::toolkit::buildConfigMarkdown() + ffi::vision::visionConfigMarkdown() + ffi::repeat::repeatConfigMarkdown());
  int rows = 0;
  for (std::string line; std::getline(generated, line); ++rows) {
    const std::string key = line.substr(3, line.find('`', 3) - 3);
    ASSERT_TRUE(documented.count(key)) << key << " is missing; its row: " << line;
    EXPECT_EQ(documented[key], line) << "docs/configuration.md's row for " << key << " differs from the field table (run ffi-repeat --config-reference)";
  }
  EXPECT_EQ(rows, static_cast<int>(documented.size()));
}

TEST(ConfigurationDocs, WrittenConfigurationReadsBackTheSame) {
  ffi::toolkit::MapBuildConfig c;
  c.keyframes.min_inliers = 99;
  c.vision.xfeat.fit = ffi::vision::FitMode::Tiles;
  const YAML::Node yaml = YAML::Load(YAML::Dump(ffi::toolkit::toYaml(c)));
  const auto back = ffi::toolkit::mapBuildConfigFromYaml(yaml, "test");
  EXPECT_EQ(back.keyframes.min_inliers, 99);
  EXPECT_EQ(back.vision.xfeat.fit, ffi::vision::FitMode::Tiles);
  EXPECT_EQ(YAML::Dump(ffi::toolkit::toYaml(back)), YAML::Dump(ffi::toolkit::toYaml(c)));
}
