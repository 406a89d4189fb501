#include "ffi/vision/orb_extractor.hpp"

#include "ffi/vision/vision_error.hpp"

namespace ffi::vision {

OrbExtractor::OrbExtractor(OrbConfig config) : config_(config) {
  if (config_.max_features < 1 || config_.levels < 1 || config_.scale_factor <= 1.f) {
    throw VisionError("orb configuration: max_features and levels must be >= 1 and scale_factor > 1");
  }
  orb_ = cv::ORB::create(config_.max_features, config_.scale_factor, config_.levels, config_.edge_threshold, 0, 2,
                         cv::ORB::HARRIS_SCORE, config_.edge_threshold, config_.fast_threshold);
}

ImageFeatures OrbExtractor::detectAndCompute(const cv::Mat& image) {
  ImageFeatures features;
  features.kind = DescriptorKind::Binary;
  features.image_size = image.size();
  features.descriptors.create(0, 32, CV_8U);
  if (isFeaturelessImage(image)) return features;
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  orb_->detectAndCompute(toGrey8(image), cv::noArray(), keypoints, descriptors);
  if (keypoints.empty() || descriptors.empty()) return features;
  features.keypoints.reserve(keypoints.size());
  for (const cv::KeyPoint& k : keypoints) {
    features.keypoints.push_back(k.pt);
    features.scores.push_back(k.response);
  }
  features.descriptors = descriptors;
  return features;
}

ExtractorIdentity OrbExtractor::identity() const { return {"orb", "", {0, 0}, config_.max_features}; }

}  // namespace ffi::vision
