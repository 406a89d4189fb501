#pragma once
// RANSAC on the matched point pairs: the inliers are what the feature flow is computed from.

#include <opencv2/core.hpp>

#include <vector>

#include "ffi/vision/feature_matcher.hpp"

namespace ffi::vision {

enum class GeometricModel {
  Fundamental,  // epipolar geometry: any static scene, any motion
  Homography,   // plane or pure rotation: stricter, fewer inliers on deep scenes
  None,         // keep every mutual match
};

enum class RansacMethod {
  Ransac,  // OpenCV's classic RANSAC: every hypothesis scored on every match
  Usac,    // OpenCV's USAC (USAC_FAST): SPRT drops bad hypotheses after a few matches, local optimisation
};

struct VerifierConfig {
  GeometricModel model = GeometricModel::Fundamental;
  RansacMethod method = RansacMethod::Ransac;
  double ransac_threshold_px = 3.0;  // maximum reprojection / epipolar distance of an inlier (pixels)
  double confidence = 0.999;         // RANSAC confidence
  int max_iterations = 2000;         // RANSAC iterations
};

// Returns the indices (into `matches`) of the inliers. Fewer matches than the model needs (8 for a
// fundamental matrix, 4 for a homography) gives no inliers.
std::vector<int> verifyMatches(const std::vector<cv::Point2f>& query_points, const std::vector<cv::Point2f>& reference_points,
                               const std::vector<FeatureMatch>& matches, const VerifierConfig& config);

}  // namespace ffi::vision
