#include "ffi/vision/geometric_verifier.hpp"

#include <opencv2/calib3d.hpp>

#include <numeric>

namespace ffi::vision {

std::vector<int> verifyMatches(const std::vector<cv::Point2f>& query_points, const std::vector<cv::Point2f>& reference_points,
                               const std::vector<FeatureMatch>& matches, const VerifierConfig& config) {
  std::vector<int> inliers;
  if (config.model == GeometricModel::None) {
    inliers.resize(matches.size());
    std::iota(inliers.begin(), inliers.end(), 0);
    return inliers;
  }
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
    const int method = config.model == GeometricModel::Fundamental ? (usac ? int(cv::USAC_FAST) : int(cv::FM_RANSAC))
                                                                   : (usac ? int(cv::USAC_FAST) : int(cv::RANSAC));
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

}  // namespace ffi::vision
