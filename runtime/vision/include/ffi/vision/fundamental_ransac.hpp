#pragma once
// RANSAC for the fundamental matrix whose scoring gives up early on bad hypotheses: the same
// consensus as OpenCV's classic RANSAC (7 matches per hypothesis, an inlier lies within `threshold_px`
// of its epipolar line in both images, the hypothesis with the most inliers wins, adaptive stopping at
// `confidence`), at a fraction of the cost when most matches are outliers.
//
// Why: at 40 % inliers a 7-match sample is all inliers with probability 0.4^7 = 0.16 %, so RANSAC runs
// to its draw cap, and OpenCV scores every one of up to 3 hypotheses per draw on every match (500 draws
// x 3 x 790 matches on vision_benchmark's pair: 12 ms). Almost all of those hypotheses are wrong and
// show it within the first few dozen matches.
//
// The bail-out test (D. Capel, "An effective bail-out test for RANSAC consensus scoring", BMVC 2005):
// the matches are scored in one random order, fixed per fit. A hypothesis as good as the best so far
// (inlier ratio e* = best / N) has, after n matches, about n e* inliers with standard deviation
// sqrt(n e* (1 - e*)); one with fewer than n e* - bailout_sigmas x that, checked every kCheckEvery
// matches, is dropped unscored (at 3 sigmas a hypothesis as good as the best is lost at fewer than
// 0.2 % of the checks; one better than the best even more rarely). It is also dropped as soon as the
// matches left could not lift it above the best (exact, always on). bailout_sigmas = 0: no statistical test.
//
// The seven-point algorithm (Hartley & Zisserman, Multiple View Geometry, 2nd ed., 11.1.2): on
// coordinates normalised per image (centroid at the origin, mean distance sqrt 2, from all matches),
// the 7 x 9 system q^T F r = 0 has a two-dimensional null space F1, F2 (the last two columns of Q in a
// QR decomposition of its transpose); det(a F1 + (1 - a) F2) = 0 is a cubic in a with one or three
// real roots, one hypothesis each. The distances are compared in normalised units (the threshold times
// each image's normalising scale), which is the same test as in pixels.
//
// Unlike OpenCV, which switches to LMedS below 15 matches and accepts a hypothesis with 7 inliers, this
// runs RANSAC from 8 matches on and needs 8 inliers (the tracker asks for 30 anyway).
// Draws use their own generator with a fixed seed: the same input gives the same inliers.

#include <opencv2/core/types.hpp>

#include <vector>

#include "ffi/vision/feature_matcher.hpp"

namespace ffi::vision {

struct FundamentalRansacConfig {
  double threshold_px = 3.0;    // (px, > 0) largest distance of an inlier from its epipolar line, in either image
  double confidence = 0.999;    // (probability, (0.5, 1)) adaptive stopping
  int max_iterations = 500;     // (draws, >= 1) cap on the draws
  double bailout_sigmas = 3.0;  // (standard deviations, >= 0) bail-out test; 0: every hypothesis scored on every match
};

struct FundamentalFit {
  bool found = false;           // false: fewer than 8 matches, or no hypothesis with 8 or more inliers
  cv::Matx33d F;                // q^T F r = 0 for an inlier (pixels; F of the reference -> query direction)
  std::vector<int> inliers;     // indices into the matches, ascending
  int draws = 0;                // samples drawn
  long long scored = 0;         // match evaluations over all hypotheses (at most hypotheses x matches)
};

FundamentalFit fitFundamentalRansac(const std::vector<cv::Point2f>& query_points, const std::vector<cv::Point2f>& reference_points,
                                    const std::vector<FeatureMatch>& matches, const FundamentalRansacConfig& config);

}  // namespace ffi::vision
