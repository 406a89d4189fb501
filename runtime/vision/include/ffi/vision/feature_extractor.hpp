#pragma once
// The feature-extractor interface (after cv::Feature2D): one call turns an image into keypoints,
// scores and descriptors. Implementations: XFeatExtractor (ONNX network) and OrbExtractor (OpenCV ORB).

#include <opencv2/core.hpp>

#include <string>

#include "ffi/vision/image_features.hpp"

namespace ffi::vision {

// What a map records about the extractor that made its features.
struct ExtractorIdentity {
  std::string name;          // "xfeat" or "orb"
  std::string model_sha256;  // hex digest of the model file, empty when there is none
  cv::Size input_size;       // network input (0x0 when the extractor takes any size)
  int keypoint_budget = 0;
};

class FeatureExtractor {
 public:
  virtual ~FeatureExtractor() = default;

  // Any size, 1, 3 or 4 channels, 8-bit. Images that are empty, smaller than 16x16 pixels, or without
  // texture (intensity standard deviation below 1 grey level, e.g. all black) give no features.
  virtual ImageFeatures detectAndCompute(const cv::Mat& image) = 0;
  virtual ExtractorIdentity identity() const = 0;
  // How this machine computes the features, for logs and summaries (it does not change them): e.g.
  // "XFeat on oneDNN". `note`: a fallback the user should know of, or empty.
  struct Runtime {
    std::string engine;
    std::string note;
  };
  virtual Runtime runtime() const { return {}; }
};

// True when `image` cannot hold features (see detectAndCompute).
bool isFeaturelessImage(const cv::Mat& image);
// 8-bit grey copy of a 1-, 3- (BGR) or 4-channel (BGRA) image; 16-bit images are scaled to 8 bits.
cv::Mat toGrey8(const cv::Mat& image);

}  // namespace ffi::vision
