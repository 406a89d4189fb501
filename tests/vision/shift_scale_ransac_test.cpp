// The shift-scale consensus (u_r = s u_q + t) against hand computation, and as the verifier's model and
// pre-filter.

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <algorithm>
#include <limits>

#include "ffi/vision/geometric_verifier.hpp"
#include "ffi/vision/shift_scale_ransac.hpp"
#include "ffi/vision/vision_config.hpp"

using namespace ffi::vision;

namespace {

struct Pairs {
  std::vector<cv::Point2f> q, r;
  std::vector<FeatureMatch> matches;
  std::vector<int> truth;  // indices of the matches that follow the model
};

// `n` matches on a 640x480 image; every index i with i % 5 < inlier_fifths follows r = s q + t, the
// others are displaced by 60 to 200 px from where the model puts them (never within a threshold).
Pairs makePairs(int n, int inlier_fifths, double s, cv::Point2d t, unsigned seed = 3) {
  Pairs p;
  cv::RNG rng(seed);
  for (int i = 0; i < n; ++i) {
    const cv::Point2f q(static_cast<float>(rng.uniform(20.0, 620.0)), static_cast<float>(rng.uniform(20.0, 460.0)));
    cv::Point2f r(static_cast<float>(s * q.x + t.x), static_cast<float>(s * q.y + t.y));
    if (i % 5 < inlier_fifths) {
      p.truth.push_back(i);
    } else {
      const double angle = rng.uniform(0.0, 2 * CV_PI), d = rng.uniform(60.0, 200.0);
      r += cv::Point2f(static_cast<float>(d * std::cos(angle)), static_cast<float>(d * std::sin(angle)));
    }
    p.q.push_back(q);
    p.r.push_back(r);
    p.matches.push_back({i, i, 0.9f});
  }
  return p;
}

}  // namespace

// Two matches, by hand: q = (0,0), (10,0); r = (5,5), (25,5). Centred: q~ = (-5,0), (5,0); r~ = (-10,0),
// (10,0); s = (50 + 50) / (25 + 25) = 2; t = mean(r) - s mean(q) = (15,5) - 2 (5,0) = (5,5).
TEST(ShiftScaleRansac, LeastSquaresOfTwoMatchesByHand) {
  const std::vector<cv::Point2f> q{{0, 0}, {10, 0}}, r{{5, 5}, {25, 5}};
  const std::vector<FeatureMatch> m{{0, 0, 1}, {1, 1, 1}};
  const ShiftScaleFit fit = fitShiftScaleLeastSquares(q, r, m, {0, 1});
  ASSERT_TRUE(fit.found);
  EXPECT_DOUBLE_EQ(fit.model.scale, 2.0);
  EXPECT_DOUBLE_EQ(fit.model.shift.x, 5.0);
  EXPECT_DOUBLE_EQ(fit.model.shift.y, 5.0);
  EXPECT_FALSE(fitShiftScaleLeastSquares(q, r, m, {0}).found);  // one match: no scale
  const std::vector<cv::Point2f> same{{3, 3}, {3, 3}};
  EXPECT_FALSE(fitShiftScaleLeastSquares(same, r, m, {0, 1}).found);  // both at one point: no scale either
}

// 60 % outliers (the inlier ratio of seasonal change): the model and exactly the true matches, in far
// fewer draws than the cap, and the same answer on a second call.
TEST(ShiftScaleRansac, FindsTheModelAmong60PercentOutliers) {
  const Pairs p = makePairs(500, 2, 1.08, {-37.5, 4.0});
  const ShiftScaleFit fit = fitShiftScaleRansac(p.q, p.r, p.matches, ShiftScaleConfig{});
  ASSERT_TRUE(fit.found);
  EXPECT_NEAR(fit.model.scale, 1.08, 1e-5);
  EXPECT_NEAR(fit.model.shift.x, -37.5, 1e-3);
  EXPECT_NEAR(fit.model.shift.y, 4.0, 1e-3);
  EXPECT_EQ(fit.inliers, p.truth);
  // At 40 % inliers log(1 - 0.999) / log(1 - 0.16) = 40 draws reach 99.9 % confidence (a few more for
  // draws refused as too close together).
  EXPECT_LT(fit.draws, 100);
  const ShiftScaleFit again = fitShiftScaleRansac(p.q, p.r, p.matches, ShiftScaleConfig{});
  EXPECT_EQ(again.inliers, fit.inliers);
}

TEST(ShiftScaleRansac, TooFewMatchesOrAScaleOutsideTheBoundsFindNothing) {
  const Pairs one = makePairs(1, 5, 1.0, {0, 0});
  EXPECT_FALSE(fitShiftScaleRansac(one.q, one.r, one.matches, ShiftScaleConfig{}).found);
  const Pairs none;
  EXPECT_FALSE(fitShiftScaleRansac(none.q, none.r, none.matches, ShiftScaleConfig{}).found);
  // Everything scaled by 3: no hypothesis within [0.6, 1/0.6] is scored, so no consensus at all.
  const Pairs tripled = makePairs(100, 5, 3.0, {-600, -400});
  const ShiftScaleFit fit = fitShiftScaleRansac(tripled.q, tripled.r, tripled.matches, ShiftScaleConfig{});
  EXPECT_FALSE(fit.found);
  EXPECT_TRUE(fit.inliers.empty());
}

// As the verifier: model shift_scale returns the consensus; the pre-filter before a homography returns
// indices into the original matches (a shift and scale is a homography, so all of the consensus).
TEST(ShiftScaleRansac, AsTheVerifiersModelAndPreFilter) {
  const Pairs p = makePairs(300, 2, 0.95, {12.0, -2.0});
  VerifierConfig v;
  v.model = GeometricModel::ShiftScale;
  EXPECT_EQ(verifyMatches(p.q, p.r, p.matches, v), p.truth);
  v.model = GeometricModel::Homography;
  v.shift_scale_prefilter = true;
  EXPECT_EQ(verifyMatches(p.q, p.r, p.matches, v), p.truth);
  v.model = GeometricModel::ShiftScale;
  const Pairs one = makePairs(1, 5, 1.0, {0, 0});
  EXPECT_TRUE(verifyMatches(one.q, one.r, one.matches, v).empty());
}

// The pre-filter decides what a homography is fitted to: 60 % of the matches follow a 10-degree
// rotation about the image centre (a homography, not a shift and scale), 40 % a shift and scale. A
// homography alone takes the larger, rotated set; after the pre-filter, only the shift-scale set.
TEST(ShiftScaleRansac, ThePreFilterKeepsOnlyTheShiftScaleConsensusForTheHomography) {
  Pairs p = makePairs(300, 2, 1.05, {-20.0, 3.0});
  std::vector<int> rotated;
  const double c = std::cos(10.0 * CV_PI / 180.0), s = std::sin(10.0 * CV_PI / 180.0);
  for (int i = 0; i < 300; ++i) {
    if (i % 5 < 2) continue;
    const cv::Point2f d = p.q[static_cast<std::size_t>(i)] - cv::Point2f(320, 240);
    p.r[static_cast<std::size_t>(i)] = cv::Point2f(static_cast<float>(320 + c * d.x - s * d.y), static_cast<float>(240 + s * d.x + c * d.y));
    rotated.push_back(i);
  }
  // How many of `wanted` the inliers hold, and how many others (where the two motions meet, near the
  // one point they map alike, a few matches fit both).
  const auto split = [](const std::vector<int>& inliers, const std::vector<int>& wanted) {
    std::pair<int, int> in_other{0, 0};
    for (const int i : inliers) ++(std::binary_search(wanted.begin(), wanted.end(), i) ? in_other.first : in_other.second);
    return in_other;
  };
  VerifierConfig v;
  v.model = GeometricModel::Homography;
  const auto alone = split(verifyMatches(p.q, p.r, p.matches, v), rotated);
  EXPECT_EQ(alone.first, 180);
  EXPECT_LE(alone.second, 5);
  v.shift_scale_prefilter = true;
  const auto filtered = split(verifyMatches(p.q, p.r, p.matches, v), p.truth);
  EXPECT_EQ(filtered.first, 120);
  EXPECT_LE(filtered.second, 5);
}

// Non-finite coordinates are outliers, never part of a model, and do not spoil the scoring of the rest.
TEST(ShiftScaleRansac, NonFinitePointsAreOutliers) {
  Pairs p = makePairs(200, 3, 0.97, {8.0, -1.0});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<int> truth;
  for (const int i : p.truth) {
    if (i % 10 == 0) {
      p.q[static_cast<std::size_t>(i)].x = nan;
    } else {
      truth.push_back(i);
    }
  }
  p.r[1].y = std::numeric_limits<float>::infinity();  // index 1 follows the model: now it does not
  truth.erase(std::find(truth.begin(), truth.end(), 1));
  const ShiftScaleFit fit = fitShiftScaleRansac(p.q, p.r, p.matches, ShiftScaleConfig{});
  ASSERT_TRUE(fit.found);
  EXPECT_NEAR(fit.model.scale, 0.97, 1e-5);
  EXPECT_EQ(fit.inliers, truth);
  EXPECT_FALSE(fitShiftScaleLeastSquares(p.q, p.r, p.matches, {0, 3}).found);  // 0 has a NaN point
}

TEST(ShiftScaleRansac, ItsKeysLoadFromYamlAndBadValuesAreRefused) {
  using ffi::config::YamlSection;
  const auto c = visionConfigFromYaml(YamlSection(
      YAML::Load("verifier: {model: shift_scale, shift_scale_threshold_px: 24, shift_scale_min_scale: 0.8, shift_scale_prefilter: true}"), "test"));
  EXPECT_EQ(c.estimator.verifier.model, GeometricModel::ShiftScale);
  EXPECT_EQ(c.estimator.verifier.shift_scale_threshold_px, 24.0);
  EXPECT_EQ(c.estimator.verifier.shift_scale_min_scale, 0.8);
  EXPECT_TRUE(c.estimator.verifier.shift_scale_prefilter);
  for (const std::string bad : {"verifier: {shift_scale_threshold_px: 0}", "verifier: {shift_scale_min_scale: 1.5}",
                                "verifier: {shift_scale_threshold_px: .nan}"}) {
    EXPECT_THROW(visionConfigFromYaml(YamlSection(YAML::Load(bad), "cfg.yaml: vision")), ffi::config::ConfigError) << bad;
  }
}
