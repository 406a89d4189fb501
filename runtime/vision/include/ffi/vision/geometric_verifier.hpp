#pragma once
// RANSAC on the matched point pairs: the inliers are what the feature flow is computed from.
// Models: the fundamental matrix (OpenCV, any static scene and motion), a homography (OpenCV), or the
// shift-and-scale of a level ground camera (shift_scale_ransac.hpp: 2 matches per hypothesis, a disc
// instead of an epipolar band, so cheap at low inlier ratios and strict on unrelated images). The
// shift-scale consensus can also pre-filter the matches of a fundamental / homography fit.

#include <opencv2/core.hpp>

#include <vector>

#include "ffi/vision/feature_matcher.hpp"
#include "ffi/vision/fundamental_ransac.hpp"
#include "ffi/vision/shift_scale_ransac.hpp"

namespace ffi::vision {

enum class GeometricModel {
  Fundamental,  // epipolar geometry: any static scene, any motion
  Homography,   // plane or pure rotation: stricter, fewer inliers on deep scenes
  ShiftScale,   // u_r = s u_q + t: a level camera turning and driving on the ground (far scene)
  None,         // keep every mutual match
};

enum class RansacMethod {
  Ransac,  // OpenCV's classic RANSAC: every hypothesis scored on every match
  Usac,    // OpenCV's USAC (USAC_FAST): SPRT drops bad hypotheses after a few matches, local optimisation
  Bailout, // the classic RANSAC's consensus, scoring that drops a hypothesis once it is clearly worse than the
           // best (fundamental_ransac.hpp; fundamental matrix only, a homography uses the classic RANSAC)
};

struct VerifierConfig {
  GeometricModel model = GeometricModel::Fundamental;
  // Bail-out by default since 2026-12-22: as accurate on the Michigan pairs over 8 keypoint orders,
  // the same false inliers on wrong pairs, 5 to 10 times cheaper at low inlier ratios; on the seasonal
  // route the loop's p95 cycle went from 13.9 to 18.2 decisions per second (docs/benchmarks.md).
  RansacMethod method = RansacMethod::Bailout;
  double ransac_threshold_px = 3.0;  // maximum reprojection / epipolar distance of an inlier (pixels)
  double confidence = 0.999;         // RANSAC confidence
  // RANSAC draws at most (adaptive stopping ends sooner on clean pairs). 500, not OpenCV's 2000: on the
  // 330 Michigan seasonal pairs the flow lands within 15 px as often (290 at 500 and at 2000; 287 to
  // 290 anywhere from 300 up), different places keep fewer false inliers (15 of 240 pairs reach the
  // tracker's 30 instead of 28), and a 40 %-inlier pair costs a quarter (docs/vision.md).
  int max_iterations = 500;
  // method bailout: a hypothesis this many standard deviations below the best's inlier rate is dropped
  // unscored (fundamental_ransac.hpp); 0: only when the matches left could not lift it above the best.
  double bailout_sigmas = 3.0;
  // Shift-scale consensus (model shift_scale, or the pre-filter): its own inlier distance, since it
  // tolerates the parallax the epipolar constraint absorbs.
  double shift_scale_threshold_px = 8.0;  // (px) largest distance of an inlier from its predicted point
  double shift_scale_min_scale = 0.6;     // hypotheses scaling by less than this or more than its inverse are not scored
  bool shift_scale_prefilter = false;     // fundamental / homography: fit only the shift-scale consensus
};

// The shift-scale part of a verifier config.
ShiftScaleConfig shiftScaleConfig(const VerifierConfig& config);
// The bail-out RANSAC part of a verifier config.
FundamentalRansacConfig fundamentalRansacConfig(const VerifierConfig& config);

// Returns the indices (into `matches`) of the inliers, ascending. Fewer matches than the model needs (8
// for a fundamental matrix, 4 for a homography, 2 for shift-scale) gives no inliers.
std::vector<int> verifyMatches(const std::vector<cv::Point2f>& query_points, const std::vector<cv::Point2f>& reference_points,
                               const std::vector<FeatureMatch>& matches, const VerifierConfig& config);

}  // namespace ffi::vision
