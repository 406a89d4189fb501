// The bail-out RANSAC for the fundamental matrix against a scene of known geometry: the true inliers
// exactly (as OpenCV's classic RANSAC finds them), at a fraction of the scoring, the same answer twice,
// and nothing (never a crash) from too few, identical or non-finite points.

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "ffi/vision/fundamental_ransac.hpp"
#include "ffi/vision/geometric_verifier.hpp"

using namespace ffi::vision;

namespace {

struct Scene {
  std::vector<cv::Point2f> q, r;
  std::vector<FeatureMatch> matches;
  std::vector<int> truth;  // indices of the matches that are projections of one 3D point
  cv::Matx33d F;           // the true fundamental matrix: q^T F r = 0
};

// `n` points 3 to 30 m in front of a 640x480 camera (fx = fy = 500); the query view is 0.4 m ahead of
// the reference view and 0.1 m to its side, turned 6 degrees. Every match i with i % 10 <
// inlier_tenths is the true projection; the others move their query point 20 to 200 px across its
// true epipolar line (never within a 3 px threshold of it).
Scene makeScene(int n, int inlier_tenths, unsigned seed = 11) {
  const cv::Matx33d K(500, 0, 320, 0, 500, 240, 0, 0, 1);
  const double a = 6.0 * CV_PI / 180.0;
  const cv::Matx33d R(std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a));  // reference -> query
  const cv::Vec3d t(0.1, 0.0, -0.4);
  const cv::Matx33d tx(0, -t[2], t[1], t[2], 0, -t[0], -t[1], t[0], 0);
  Scene s;
  s.F = K.inv().t() * tx * R * K.inv();
  cv::RNG rng(seed);
  while (static_cast<int>(s.matches.size()) < n) {
    const cv::Vec3d X(rng.uniform(-8.0, 8.0), rng.uniform(-3.0, 3.0), rng.uniform(3.0, 30.0));  // reference frame
    const cv::Vec3d Y = R * X + t;
    const cv::Vec3d pr = K * X, pq = K * Y;
    const cv::Point2d r(pr[0] / pr[2], pr[1] / pr[2]), q(pq[0] / pq[2], pq[1] / pq[2]);
    if (r.x < 0 || r.x > 640 || r.y < 0 || r.y > 480 || q.x < 0 || q.x > 640 || q.y < 0 || q.y > 480) continue;
    const int i = static_cast<int>(s.matches.size());
    cv::Point2d shown = q;
    if (i % 10 < inlier_tenths) {
      s.truth.push_back(i);
    } else {
      const cv::Vec3d line = s.F * cv::Vec3d(r.x, r.y, 1.0);  // through q, in the query image
      const double norm = std::hypot(line[0], line[1]);
      const double d = rng.uniform(20.0, 200.0) * (rng.uniform(0, 2) == 0 ? -1.0 : 1.0);
      shown += cv::Point2d(d * line[0] / norm, d * line[1] / norm);
    }
    s.q.emplace_back(static_cast<float>(shown.x), static_cast<float>(shown.y));
    s.r.emplace_back(static_cast<float>(r.x), static_cast<float>(r.y));
    s.matches.push_back({i, i, 0.9f});
  }
  return s;
}

// Distance of q from the epipolar line F r, in pixels.
double epipolarDistance(const cv::Matx33d& F, const cv::Point2f& q, const cv::Point2f& r) {
  const cv::Vec3d line = F * cv::Vec3d(r.x, r.y, 1.0);
  return std::abs(line[0] * q.x + line[1] * q.y + line[2]) / std::hypot(line[0], line[1]);
}

}  // namespace

// Half the matches wrong: the true matches, as OpenCV's classic RANSAC finds them. (At 50 % inliers 500
// draws hold an all-inlier sample of 7 with probability 1 - (1 - 0.5^7)^500 = 98 %; at 40 %, 56 %.)
// Not exactly the true set: with the camera moving forward the epipolar lines fan out from an epipole
// inside the image, and a slightly wrong matrix through one outlier can hold a few more matches within
// 3 px than the true one (302 here, of which a few outliers), for OpenCV as for this RANSAC: both count
// inliers, neither scores how close they lie.
TEST(FundamentalRansac, FindsTheTrueInliersAmongHalfOutliersAsOpenCVDoes) {
  const Scene s = makeScene(600, 5);
  const auto judge = [&](const std::vector<int>& inliers) {
    int true_found = 0;
    for (const int i : inliers) true_found += std::binary_search(s.truth.begin(), s.truth.end(), i) ? 1 : 0;
    return std::pair<int, int>{true_found, static_cast<int>(inliers.size()) - true_found};
  };
  const FundamentalFit fit = fitFundamentalRansac(s.q, s.r, s.matches, FundamentalRansacConfig{});
  ASSERT_TRUE(fit.found);
  const auto [true_found, false_found] = judge(fit.inliers);
  EXPECT_GE(true_found, 297);  // of 300
  EXPECT_LE(false_found, 3);   // of 300
  for (std::size_t k = 1; k < fit.inliers.size(); ++k) EXPECT_LT(fit.inliers[k - 1], fit.inliers[k]);  // ascending

  VerifierConfig classic;
  classic.method = RansacMethod::Ransac;  // OpenCV's classic RANSAC (the default is the bail-out one)
  const auto [cv_true, cv_false] = judge(verifyMatches(s.q, s.r, s.matches, classic));
  EXPECT_GE(cv_true, 297);
  EXPECT_LE(cv_false, 3);
  VerifierConfig bailout;
  bailout.method = RansacMethod::Bailout;
  EXPECT_EQ(verifyMatches(s.q, s.r, s.matches, bailout), fit.inliers);
}

// The bail-out test is what saves the time: without it every hypothesis is scored on most matches;
// with it the same draws find the same inliers for a part of the scoring. (60 % inliers: a sample of
// 7 inliers comes once in 36 draws; until it does, the best so far is a wrong model with a few
// percent of inliers and both score nearly every match.)
TEST(FundamentalRansac, TheBailOutScoresAFractionOfTheMatchesForTheSameInliers) {
  const Scene s = makeScene(800, 6);
  FundamentalRansacConfig full;
  full.bailout_sigmas = 0.0;
  const FundamentalFit slow = fitFundamentalRansac(s.q, s.r, s.matches, full);
  const FundamentalFit fast = fitFundamentalRansac(s.q, s.r, s.matches, FundamentalRansacConfig{});
  ASSERT_TRUE(slow.found);
  ASSERT_TRUE(fast.found);
  EXPECT_EQ(fast.inliers, slow.inliers);
  EXPECT_GE(fast.inliers.size(), s.truth.size() - 5);
  EXPECT_EQ(fast.draws, slow.draws);  // the same hypotheses won: the same adaptive stop
  EXPECT_GT(slow.scored, static_cast<long long>(slow.draws) * 800 / 3);
  EXPECT_LT(fast.scored * 2, slow.scored);
  // The same input, the same answer.
  const FundamentalFit again = fitFundamentalRansac(s.q, s.r, s.matches, FundamentalRansacConfig{});
  EXPECT_EQ(again.inliers, fast.inliers);
  EXPECT_EQ(again.scored, fast.scored);
}

// Clean matches: the adaptive stop ends after a few draws.
TEST(FundamentalRansac, CleanMatchesStopAfterAFewDraws) {
  const Scene s = makeScene(300, 10);
  const FundamentalFit fit = fitFundamentalRansac(s.q, s.r, s.matches, FundamentalRansacConfig{});
  ASSERT_TRUE(fit.found);
  EXPECT_EQ(fit.inliers, s.truth);
  EXPECT_LT(fit.draws, 10);
  double worst = 0;
  for (const int i : s.truth) worst = std::max(worst, epipolarDistance(fit.F, s.q[static_cast<std::size_t>(i)], s.r[static_cast<std::size_t>(i)]));
  EXPECT_LT(worst, 0.05);
}

TEST(FundamentalRansac, TooFewIdenticalOrNonFinitePointsGiveNothingOrOnlyWhatFits) {
  const Scene seven = makeScene(7, 10);
  EXPECT_FALSE(fitFundamentalRansac(seven.q, seven.r, seven.matches, FundamentalRansacConfig{}).found);
  const Scene none;
  EXPECT_FALSE(fitFundamentalRansac(none.q, none.r, none.matches, FundamentalRansacConfig{}).found);

  // An image against itself (every query point equal to its reference point): every match fits (a
  // pure translation's F), as with OpenCV's classic RANSAC.
  Scene self = makeScene(200, 10);
  self.q = self.r;
  const FundamentalFit same = fitFundamentalRansac(self.q, self.r, self.matches, FundamentalRansacConfig{});
  ASSERT_TRUE(same.found);
  EXPECT_EQ(same.inliers.size(), self.matches.size());

  // Every match at one pixel: nothing to normalise by, no crash.
  Scene point = makeScene(50, 10);
  for (auto& p : point.q) p = {100, 100};
  for (auto& p : point.r) p = {100, 100};
  (void)fitFundamentalRansac(point.q, point.r, point.matches, FundamentalRansacConfig{});

  // A few non-finite points among good matches: never inliers, the rest found.
  Scene nan = makeScene(300, 10);
  nan.q[3] = {std::numeric_limits<float>::quiet_NaN(), 10.0f};
  nan.r[7] = {std::numeric_limits<float>::infinity(), 10.0f};
  const FundamentalFit fit = fitFundamentalRansac(nan.q, nan.r, nan.matches, FundamentalRansacConfig{});
  ASSERT_TRUE(fit.found);
  EXPECT_EQ(fit.inliers.size(), nan.matches.size() - 2);
  EXPECT_EQ(std::count(fit.inliers.begin(), fit.inliers.end(), 3), 0);
  EXPECT_EQ(std::count(fit.inliers.begin(), fit.inliers.end(), 7), 0);
}
