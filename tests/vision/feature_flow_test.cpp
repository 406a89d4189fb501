// Feature flow on synthetic images with known answers, for both backends.

#include <gtest/gtest.h>

#include "ffi/vision/flow_estimator.hpp"
#include "ffi/vision/orb_extractor.hpp"
#include "ffi/vision/xfeat_extractor.hpp"
#include "shared_data.hpp"
#include "synthetic_images.hpp"

using namespace ffi::vision;

namespace {

std::unique_ptr<FeatureExtractor> makeBackend(const std::string& name) {
  if (name == "orb") return std::make_unique<OrbExtractor>();
  XFeatConfig config;
  config.model_path = ffi::test::xfeatModelPath().string();
  return std::make_unique<XFeatExtractor>(config);
}

class FeatureFlowOnSyntheticImages : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (GetParam() == "xfeat" && !ffi::test::haveXFeatModel()) {
      GTEST_SKIP() << "XFeat model not found at " << ffi::test::xfeatModelPath();
    }
    extractor_ = makeBackend(GetParam());
    scene_ = ffi::test::texturedScene({900, 520}, 42);
  }
  PairFlow flow(const cv::Mat& query, const cv::Mat& reference) {
    return estimator_.estimate(extractor_->detectAndCompute(query), extractor_->detectAndCompute(reference));
  }
  std::unique_ptr<FeatureExtractor> extractor_;
  FlowEstimator estimator_;
  cv::Mat scene_;
};

}  // namespace

TEST_P(FeatureFlowOnSyntheticImages, HorizontalShiftGivesItsSizeWithTheDocumentedSign) {
  const cv::Mat reference = ffi::test::window(scene_, 100);
  for (int k : {-40, -12, 7, 25, 60}) {
    const PairFlow r = flow(ffi::test::window(scene_, 100 + k), reference);
    ASSERT_TRUE(r.flow.valid) << "shift " << k;
    // The query view moved right by k: scene points sit k px further left in it, so u_r.x - u_q.x = k.
    EXPECT_NEAR(r.flow.mean, k, 1.0) << "shift " << k;
    EXPECT_NEAR(r.flow.median, k, 1.0) << "shift " << k;
    EXPECT_NEAR(r.value, k, 1.0) << "shift " << k;
    EXPECT_GT(r.flow.inliers, 50);
    EXPECT_NEAR(r.flow.scale_ratio, 1.0, 0.02);
  }
}

TEST_P(FeatureFlowOnSyntheticImages, ZoomGivesNoFlowAndAScaleRatioAboveOne) {
  const cv::Mat reference = ffi::test::window(scene_, 130);
  const PairFlow r = flow(ffi::test::zoom(reference, 1.15), reference);
  ASSERT_TRUE(r.flow.valid);
  EXPECT_NEAR(r.flow.mean, 0.0, 2.0);
  EXPECT_NEAR(r.flow.median, 0.0, 2.0);
  EXPECT_GT(r.flow.scale_ratio, 1.08);
  const PairFlow back = flow(reference, ffi::test::zoom(reference, 1.15));
  ASSERT_TRUE(back.flow.valid);
  EXPECT_LT(back.flow.scale_ratio, 0.95);
}

TEST_P(FeatureFlowOnSyntheticImages, ImageAgainstItselfGivesZero) {
  const cv::Mat image = ffi::test::window(scene_, 50);
  const PairFlow r = flow(image, image);
  ASSERT_TRUE(r.flow.valid);
  EXPECT_DOUBLE_EQ(r.flow.mean, 0.0);
  EXPECT_DOUBLE_EQ(r.flow.median, 0.0);
  EXPECT_NEAR(r.flow.mode, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.flow.scale_ratio, 1.0);
}

TEST_P(FeatureFlowOnSyntheticImages, EmptyBlackAndTinyImagesGiveNoFeaturesAndNoCrash) {
  const cv::Mat textured = ffi::test::window(scene_, 0);
  const cv::Mat black = cv::Mat::zeros(480, 640, CV_8UC3);
  const cv::Mat white(480, 640, CV_8UC1, cv::Scalar(255));
  const cv::Mat tiny(2, 2, CV_8UC3, cv::Scalar(10, 200, 30));
  for (const cv::Mat& bad : {cv::Mat(), black, white, tiny}) {
    const ImageFeatures f = extractor_->detectAndCompute(bad);
    EXPECT_TRUE(f.empty());
    EXPECT_EQ(f.descriptors.rows, 0);
    const PairFlow r = flow(bad, textured);
    EXPECT_FALSE(r.flow.valid);
    EXPECT_EQ(r.flow.inliers, 0);
  }
}

TEST_P(FeatureFlowOnSyntheticImages, OtherSizesAndChannelsAreMappedBackToTheirPixels) {
  // A 1024x384 grey crop (the Michigan shape) and its shift by 30 px.
  const cv::Mat wide = ffi::test::texturedScene({1200, 400}, 7);
  cv::Mat grey;
  cv::cvtColor(wide, grey, cv::COLOR_BGR2GRAY);
  const cv::Mat reference = grey(cv::Rect(50, 8, 1024, 384)).clone();
  const cv::Mat query = grey(cv::Rect(80, 8, 1024, 384)).clone();
  const ImageFeatures f = extractor_->detectAndCompute(reference);
  ASSERT_FALSE(f.empty());
  for (const auto& p : f.keypoints) {
    EXPECT_GE(p.x, 0.f);
    EXPECT_LT(p.x, 1024.f);
    EXPECT_GE(p.y, 0.f);
    EXPECT_LT(p.y, 384.f);
  }
  const PairFlow r = flow(query, reference);
  ASSERT_TRUE(r.flow.valid);
  EXPECT_NEAR(r.flow.median, 30.0, 1.5);
}

TEST_P(FeatureFlowOnSyntheticImages, SameInputGivesTheSameOutput) {
  const cv::Mat a = ffi::test::window(scene_, 10), b = ffi::test::window(scene_, 33);
  const ImageFeatures fa1 = extractor_->detectAndCompute(a), fa2 = extractor_->detectAndCompute(a);
  ASSERT_EQ(fa1.size(), fa2.size());
  EXPECT_EQ(cv::norm(fa1.descriptors, fa2.descriptors, cv::NORM_INF), 0.0);
  const PairFlow r1 = flow(b, a), r2 = flow(b, a);
  EXPECT_EQ(r1.flow.inliers, r2.flow.inliers);
  EXPECT_DOUBLE_EQ(r1.flow.mean, r2.flow.mean);
}

INSTANTIATE_TEST_SUITE_P(Backends, FeatureFlowOnSyntheticImages, ::testing::Values("xfeat", "orb"),
                         [](const auto& param_info) { return param_info.param; });
