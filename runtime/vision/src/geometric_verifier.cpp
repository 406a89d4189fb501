#include "ffi/vision/geometric_verifier.hpp"

#include <opencv2/calib3d.hpp>

#include <numeric>

namespace ffi::vision {

namespace {

std::vector<int> ransacInliers(const std::vector<cv::Point2f>& query_points, const std::vector<cv::Point2f>& reference_points,
                               const std::vector<FeatureMatch>& matches, const VerifierConfig& config) {
  if (config.method == RansacMethod::Bailout && config.model == GeometricModel::Fundamental) {
    return fitFundamentalRansac(query_points, reference_points, matches, fundamentalRansacConfig(config)).inliers;
  }
  std::vector<int> inliers;
  const std::size_t needed = config.model == GeometricModel::Fundamental ? 8 : 4;
  if (matches.size() < needed) return inliers;
  std::vector<cv::Point2f> q, r;
  q.reserve(matches.size());
  r.reserve(matches.size());
  for (const FeatureMatch& m : matches) {
    q.push_back(query_points[static_cast<std::size_t>(m.query)]);
    r.push_back(reference_points[static_cast<std::size_t>(m.reference)]);
  }
  std::vector<uchar> mask;
  cv::Mat model;
  // OpenCV's RANSAC draws from the thread's global RNG; reseeding makes the same input give the same
  // inliers whatever ran before on this thread.
  cv::theRNG() = cv::RNG(0x5eed5eedULL);
  const auto fit = [&](bool usac) {
    const int classic = config.model == GeometricModel::Fundamental ? int(cv::FM_RANSAC) : int(cv::RANSAC);
    const int method = usac ? int(cv::USAC_FAST) : classic;
    try {
      if (config.model == GeometricModel::Fundamental) {
        model = cv::findFundamentalMat(r, q, method, config.ransac_threshold_px, config.confidence, config.max_iterations, mask);
      } else {
        model = cv::findHomography(r, q, method, config.ransac_threshold_px, mask, config.max_iterations, config.confidence);
      }
    } catch (const cv::Exception&) {
      model.release();  // degenerate configuration: no verified matches
    }
  };
  fit(config.method == RansacMethod::Usac);
  // USAC refuses degenerate sets that are still real matches (an image against itself: every point
  // pair identical); classic RANSAC accepts them.
  if (model.empty() && config.method == RansacMethod::Usac) fit(false);
  if (model.empty() || mask.size() != matches.size()) return inliers;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (mask[i]) inliers.push_back(static_cast<int>(i));
  }
  return inliers;
}

}  // namespace

FundamentalRansacConfig fundamentalRansacConfig(const VerifierConfig& config) {
  FundamentalRansacConfig f;
  f.threshold_px = config.ransac_threshold_px;
  f.confidence = config.confidence;
  f.max_iterations = config.max_iterations;
  f.bailout_sigmas = config.bailout_sigmas;
  return f;
}

ShiftScaleConfig shiftScaleConfig(const VerifierConfig& config) {
  ShiftScaleConfig s;
  s.threshold_px = config.shift_scale_threshold_px;
  s.min_scale = config.shift_scale_min_scale;
  s.confidence = config.confidence;
  s.max_iterations = config.max_iterations;
  return s;
}

std::vector<int> verifyMatches(const std::vector<cv::Point2f>& query_points, const std::vector<cv::Point2f>& reference_points,
                               const std::vector<FeatureMatch>& matches, const VerifierConfig& config) {
  if (config.model == GeometricModel::None) {
    std::vector<int> all(matches.size());
    std::iota(all.begin(), all.end(), 0);
    return all;
  }
  if (config.model == GeometricModel::ShiftScale) {
    return fitShiftScaleRansac(query_points, reference_points, matches, shiftScaleConfig(config)).inliers;
  }
  if (!config.shift_scale_prefilter) return ransacInliers(query_points, reference_points, matches, config);
  const ShiftScaleFit consensus = fitShiftScaleRansac(query_points, reference_points, matches, shiftScaleConfig(config));
  std::vector<FeatureMatch> kept;
  kept.reserve(consensus.inliers.size());
  for (const int i : consensus.inliers) kept.push_back(matches[static_cast<std::size_t>(i)]);
  std::vector<int> inliers = ransacInliers(query_points, reference_points, kept, config);
  for (int& i : inliers) i = consensus.inliers[static_cast<std::size_t>(i)];  // back to indices into `matches`
  return inliers;
}

}  // namespace ffi::vision
