// Vision configuration: YAML round trip, defaults, and refusal of unknown keys and bad values.

#include <gtest/gtest.h>

#include "ffi/vision/vision_config.hpp"

using namespace ffi::vision;
using ffi::config::ConfigError;
using ffi::config::YamlSection;

TEST(VisionConfig, DefaultsRoundTripThroughYaml) {
  VisionConfig c;
  c.backend = Backend::Orb;
  c.xfeat.top_k = 777;
  c.estimator.verifier.model = GeometricModel::Homography;
  c.estimator.statistic = FlowStatistic::Median;
  const YAML::Node node = YAML::Load(YAML::Dump(toYaml(c)));
  const VisionConfig back = visionConfigFromYaml(YamlSection(node, "test"));
  EXPECT_EQ(back.backend, Backend::Orb);
  EXPECT_EQ(back.xfeat.top_k, 777);
  EXPECT_EQ(back.estimator.verifier.model, GeometricModel::Homography);
  EXPECT_EQ(back.estimator.statistic, FlowStatistic::Median);
  EXPECT_FLOAT_EQ(back.estimator.matcher.min_cosine, c.estimator.matcher.min_cosine);
}

TEST(VisionConfig, PartialYamlKeepsDefaults) {
  const auto c = visionConfigFromYaml(YamlSection(YAML::Load("xfeat: {top_k: 500}"), "test"));
  EXPECT_EQ(c.xfeat.top_k, 500);
  EXPECT_EQ(c.xfeat.nms_size, 5);
  EXPECT_EQ(c.backend, Backend::Auto);
}

TEST(VisionConfig, UnknownKeysAndBadValuesAreErrorsNamingTheKey) {
  auto expectError = [](const std::string& yaml, const std::string& words) {
    try {
      visionConfigFromYaml(YamlSection(YAML::Load(yaml), "cfg.yaml: vision"));
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  expectError("xfeat: {topk: 500}", "cfg.yaml: vision.xfeat: unknown key(s): topk");
  expectError("backend: sift", "vision.backend: 'sift' is not one of");
  expectError("xfeat: {top_k: many}", "vision.xfeat.top_k");
  expectError("verifier: 3", "vision.verifier: expected a mapping");
}
