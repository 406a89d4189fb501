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
  // Ranges, from the field tables: zero would divide by zero in the flow histogram, NaN is in no range.
  expectError("flow: {histogram_bin_px: 0}", "vision.flow.histogram_bin_px = 0 is outside [0.1, 100] px");
  expectError("verifier: {ransac_threshold_px: .nan}", "vision.verifier.ransac_threshold_px = nan is outside");
  expectError("xfeat: {top_k: 0}", "vision.xfeat.top_k = 0 is outside [1, 20000] keypoints");
  expectError("orb: {scale_factor: 1.0}", "vision.orb.scale_factor = 1 is outside [1.01, 4]");
  expectError("xfeat: {nms_size: 4}", "vision.xfeat.nms_size = 4 is even");
  expectError("flow: {statistic: average}", "vision.flow.statistic: 'average' is not one of");
  // flow's two tables (FlowConfig and the estimator's statistic) are one section: unknown keys still refused.
  expectError("flow: {min_inliers: 9, statistc: mean}", "vision.flow: unknown key(s): statistc");
}

TEST(VisionConfig, TheFlowSectionReadsBothItsTables) {
  const auto c = visionConfigFromYaml(YamlSection(YAML::Load("flow: {min_inliers: 9, statistic: mean}"), "test"));
  EXPECT_EQ(c.estimator.flow.min_inliers, 9);
  EXPECT_EQ(c.estimator.statistic, FlowStatistic::Mean);
  EXPECT_EQ(toYaml(c)["flow"]["statistic"].as<std::string>(), "mean");
  EXPECT_EQ(toYaml(c)["flow"]["min_inliers"].as<int>(), 9);
}
