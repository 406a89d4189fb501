#pragma once
// RANSAC over the image motion of a level camera on a ground robot between two nearby views: the
// reference points are the query points scaled about some point and shifted,
//
//     u_r = s * u_q + t        (3 degrees of freedom: s, t_x, t_y)
//
// A heading change shows as a shift (t_x ~ fx tan(theta)); driving towards or away from the scene as a
// scale (s > 1: the reference view is closer to the scene than the query). The camera does not roll,
// so there is no rotation term. Near objects move more than the far scene (parallax) and fall outside
// the threshold: the consensus is the part of the scene the feature flow is meant to measure.
//
// Why not the fundamental matrix: an epipolar constraint accepts any match whose point lies within
// `threshold` of a line, a band across the whole image, so on two unrelated images a random match
// passes with probability about 2 * threshold / height and RANSAC's best hypothesis collects dozens
// of them. Here a random match must land within a disc of radius `threshold` around its predicted
// point (probability about pi threshold^2 / area). A hypothesis needs 2 matches instead of 7 or 8, so
// at 40 % inliers log(1 - 0.999) / log(1 - 0.4^2) = 40 draws suffice, against thousands.
//
// Each hypothesis is the least-squares fit to its 2 matches (centred: s = sum(q~ . r~) / sum |q~|^2,
// t = mean(r) - s mean(q)), scored MSAC-style (sum of min(d^2, threshold^2) over all matches: lowest
// wins); the best one is refitted to its inliers while the score improves.
// Draws use their own generator with a fixed seed: the same input gives the same inliers.

#include <opencv2/core/types.hpp>

#include <vector>

#include "ffi/vision/feature_matcher.hpp"

namespace ffi::vision {

struct ShiftScaleConfig {
  double threshold_px = 8.0;    // (px, (0, 100]) largest distance of an inlier from its predicted point
  double min_scale = 0.6;       // (ratio, (0, 1]) hypotheses outside [min_scale, 1 / min_scale] are not scored
  double min_sample_px = 8.0;   // (px, >= 0) a sample's two query points closer than this: drawn again
  double confidence = 0.999;    // (probability, (0.5, 1)) adaptive stopping
  int max_iterations = 500;     // (draws, >= 1) cap on the draws
};

struct ShiftScaleModel {
  double scale = 1.0;
  cv::Point2d shift{0.0, 0.0};
  cv::Point2d apply(const cv::Point2f& q) const { return {scale * q.x + shift.x, scale * q.y + shift.y}; }
};

struct ShiftScaleFit {
  bool found = false;         // false: fewer than 2 usable matches, or no hypothesis within the scale bounds
  ShiftScaleModel model;
  std::vector<int> inliers;   // indices into the matches, ascending
  int draws = 0;              // hypotheses drawn
};

// Least-squares shift and scale mapping query[i] onto reference[i] for the listed matches (at least 2,
// not all at the same query point; otherwise found = false).
ShiftScaleFit fitShiftScaleLeastSquares(const std::vector<cv::Point2f>& query_points, const std::vector<cv::Point2f>& reference_points,
                                        const std::vector<FeatureMatch>& matches, const std::vector<int>& subset);

ShiftScaleFit fitShiftScaleRansac(const std::vector<cv::Point2f>& query_points, const std::vector<cv::Point2f>& reference_points,
                                  const std::vector<FeatureMatch>& matches, const ShiftScaleConfig& config);

}  // namespace ffi::vision
