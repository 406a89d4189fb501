// The matcher keeps exactly the mutual nearest neighbours above the threshold, for both descriptor kinds.

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "ffi/vision/feature_matcher.hpp"
#include "ffi/vision/feature_set_codec.hpp"
#include "ffi/vision/vision_error.hpp"

using namespace ffi::vision;

namespace {

ImageFeatures randomFloat(int n, unsigned seed) {
  ImageFeatures f;
  f.kind = DescriptorKind::Float;
  f.descriptors.create(n, 64, CV_32F);
  cv::RNG rng(seed);
  rng.fill(f.descriptors, cv::RNG::NORMAL, 0, 1);
  for (int i = 0; i < n; ++i) {
    cv::normalize(f.descriptors.row(i), f.descriptors.row(i));
    f.keypoints.emplace_back(static_cast<float>(i), 0.f);
    f.scores.push_back(1.f);
  }
  return f;
}

// Nested-loop reference implementation.
std::vector<std::pair<int, int>> bruteForceMutual(const ImageFeatures& q, const ImageFeatures& r, float min_cosine) {
  std::vector<std::pair<int, int>> out;
  for (int i = 0; i < q.descriptors.rows; ++i) {
    int best = -1;
    double best_s = -2;
    for (int j = 0; j < r.descriptors.rows; ++j) {
      const double s = q.descriptors.row(i).dot(r.descriptors.row(j));
      if (s > best_s) best_s = s, best = j;
    }
    int back = -1;
    double back_s = -2;
    for (int k = 0; k < q.descriptors.rows; ++k) {
      const double s = q.descriptors.row(k).dot(r.descriptors.row(best));
      if (s > back_s) back_s = s, back = k;
    }
    if (back == i && best_s > min_cosine) out.emplace_back(i, best);
  }
  return out;
}

// The default matcher's matches of q against r, checked pair by pair against the nested-loop reference.
std::vector<FeatureMatch> matchesAsTheNestedLoopsDo(const ImageFeatures& q, const ImageFeatures& r) {
  const FeatureMatcher matcher;
  const auto matches = matcher.match(q, r);
  const auto expected = bruteForceMutual(q, r, matcher.config().min_cosine);
  EXPECT_EQ(matches.size(), expected.size());
  for (std::size_t k = 0; k < std::min(matches.size(), expected.size()); ++k) {
    EXPECT_EQ(matches[k].query, expected[k].first) << "match " << k;
    EXPECT_EQ(matches[k].reference, expected[k].second) << "match " << k;
  }
  return matches;
}

}  // namespace

TEST(FeatureMatcher, FloatMatchesEqualTheBruteForceMutualNearestNeighbours) {
  ImageFeatures q = randomFloat(300, 1);
  ImageFeatures r = randomFloat(250, 2);
  // Plant 100 true correspondences: r row j = noisy copy of q row j + 50.
  cv::RNG rng(3);
  for (int j = 0; j < 100; ++j) {
    cv::Mat noise(1, 64, CV_32F);
    rng.fill(noise, cv::RNG::NORMAL, 0, 0.05);
    cv::Mat row = q.descriptors.row(j + 50) + noise;
    cv::normalize(row, row);
    row.copyTo(r.descriptors.row(j));
  }
  const auto matches = matchesAsTheNestedLoopsDo(q, r);
  EXPECT_GE(matches.size(), 95u);  // the planted pairs are found
  EXPECT_LE(matches.size(), 100u); // random 64-d unit vectors stay far below the threshold
}

// Exact ties (one-hot descriptors, scores exactly 0 or 1; rows repeated on both sides): the first of
// equal scores wins in both directions, as in the nested-loop reference. 37 and 45 rows: not multiples
// of the matcher's vector width, so its tail loops are exercised too.
TEST(FeatureMatcher, FloatTiesGoToTheFirstOfEqualScores) {
  const auto oneHot = [](const std::vector<int>& dims) {
    ImageFeatures f;
    f.kind = DescriptorKind::Float;
    f.descriptors = cv::Mat::zeros(static_cast<int>(dims.size()), 64, CV_32F);
    for (std::size_t i = 0; i < dims.size(); ++i) {
      f.descriptors.at<float>(static_cast<int>(i), dims[i]) = 1.f;
      f.keypoints.emplace_back(static_cast<float>(i), 0.f);
      f.scores.push_back(1.f);
    }
    return f;
  };
  std::vector<int> q_dims, r_dims;
  for (int i = 0; i < 37; ++i) q_dims.push_back((i * 7) % 23);  // dims 0 to 22, some twice
  for (int j = 0; j < 45; ++j) r_dims.push_back((j * 5) % 29);  // dims 0 to 28, some twice
  const ImageFeatures q = oneHot(q_dims), r = oneHot(r_dims);
  const auto matches = matchesAsTheNestedLoopsDo(q, r);
  EXPECT_EQ(matches.size(), 23u);  // every dimension of q has a partner in r: its first rows on both sides
}

TEST(FeatureMatcher, BinaryUsesHammingWithCrossCheckAndThreshold) {
  ImageFeatures q, r;
  q.kind = r.kind = DescriptorKind::Binary;
  q.descriptors = cv::Mat(3, 32, CV_8U, cv::Scalar(0));
  r.descriptors = cv::Mat(3, 32, CV_8U, cv::Scalar(0));
  q.descriptors.row(1).setTo(255);
  r.descriptors.row(2).setTo(255);
  r.descriptors.at<uchar>(2, 0) = 0;                    // 8 bits from q row 1
  r.descriptors.row(0).colRange(0, 16).setTo(255);       // 128 bits from q rows 0 and 2
  for (int i = 0; i < 3; ++i) {
    q.keypoints.emplace_back(0.f, 0.f);
    r.keypoints.emplace_back(0.f, 0.f);
  }
  const auto matches = FeatureMatcher().match(q, r);
  // q1 <-> r2 (distance 8); q0 and q2 tie for r1 (distance 0): q0 wins the tie, q2 has no mutual partner.
  ASSERT_EQ(matches.size(), 2u);
  EXPECT_EQ(matches[0].query, 0);
  EXPECT_EQ(matches[0].reference, 1);
  EXPECT_EQ(matches[1].query, 1);
  EXPECT_EQ(matches[1].reference, 2);
  EXPECT_FLOAT_EQ(matches[1].score, 8.f);
}

TEST(FeatureMatcher, RefusesToMatchDifferentDescriptorKinds) {
  ImageFeatures q = randomFloat(5, 1), r;
  r.kind = DescriptorKind::Binary;
  r.descriptors = cv::Mat(5, 32, CV_8U, cv::Scalar(1));
  r.keypoints.resize(5);
  EXPECT_THROW(FeatureMatcher().match(q, r), VisionError);
  EXPECT_TRUE(FeatureMatcher().match(q, ImageFeatures{}).empty());
}

TEST(FeatureSetCodec, Float16RoundTripKeepsMatchingQuality) {
  const ImageFeatures f = randomFloat(200, 9);
  const auto stored = toFeatureSet(f);
  EXPECT_EQ(stored.encoding, ffi::mapformat::DescriptorEncoding::Float16);
  EXPECT_EQ(stored.descriptors.size(), 200u * 64u * 2u);
  const ImageFeatures back = fromFeatureSet(stored, {640, 480});
  EXPECT_LT(cv::norm(f.descriptors, back.descriptors, cv::NORM_INF), 1e-3);
  EXPECT_EQ(FeatureMatcher().match(back, f).size(), 200u);  // every descriptor still finds itself
}

TEST(FeatureSetCodec, Int8KeepsEachDescriptorsDirectionAndMatching) {
  const ImageFeatures f = randomFloat(200, 11);
  const auto stored = toFeatureSet(f, ffi::mapformat::DescriptorEncoding::Int8);
  EXPECT_EQ(stored.encoding, ffi::mapformat::DescriptorEncoding::Int8);
  EXPECT_EQ(stored.descriptors.size(), 200u * 64u);  // one byte per value: a quarter of float32
  // Each row's largest |value| is stored as 127 (the whole int8 range is used).
  const cv::Mat bytes(200, 64, CV_8S, const_cast<std::uint8_t*>(stored.descriptors.data()));
  double lowest = 0, highest = 0;
  cv::minMaxLoc(cv::abs(bytes.row(17)), &lowest, &highest);
  EXPECT_EQ(highest, 127.0);
  const ImageFeatures back = fromFeatureSet(stored, {640, 480});
  for (int r = 0; r < 200; ++r) {
    EXPECT_NEAR(cv::norm(back.descriptors.row(r)), 1.0, 1e-5);      // read back as unit vectors
    EXPECT_GT(back.descriptors.row(r).dot(f.descriptors.row(r)), 0.9998);  // along the original
  }
  EXPECT_EQ(FeatureMatcher().match(back, f).size(), 200u);
}

TEST(FeatureSetCodec, Int8RefusesNonFiniteDescriptorsAndKeepsZeroRows) {
  ImageFeatures f = randomFloat(3, 12);
  f.descriptors.row(0).setTo(0.f);
  const ImageFeatures back = fromFeatureSet(toFeatureSet(f, ffi::mapformat::DescriptorEncoding::Int8), {640, 480});
  EXPECT_EQ(cv::norm(back.descriptors.row(0)), 0.0);  // no division by zero
  f.descriptors.at<float>(1, 5) = std::numeric_limits<float>::quiet_NaN();
  try {
    (void)toFeatureSet(f, ffi::mapformat::DescriptorEncoding::Int8);
    FAIL() << "a NaN value was quantised";
  } catch (const VisionError& e) {
    EXPECT_NE(std::string(e.what()).find("descriptor 1"), std::string::npos) << e.what();
  }
}
