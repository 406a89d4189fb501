#pragma once
// OpenCV ORB: the fallback extractor that needs no model file.

#include <opencv2/features2d.hpp>

#include "ffi/vision/feature_extractor.hpp"

namespace ffi::vision {

struct OrbConfig {
  int max_features = 1000;    // keypoint budget
  float scale_factor = 1.2f;  // pyramid decimation ratio
  int levels = 8;             // pyramid levels
  int edge_threshold = 31;    // border (pixels) without features
  int fast_threshold = 20;    // FAST corner threshold (grey levels)
};

class OrbExtractor final : public FeatureExtractor {
 public:
  explicit OrbExtractor(OrbConfig config = {});
  ImageFeatures detectAndCompute(const cv::Mat& image) override;
  ExtractorIdentity identity() const override;

 private:
  OrbConfig config_;
  cv::Ptr<cv::ORB> orb_;
};

}  // namespace ffi::vision
