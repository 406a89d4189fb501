#pragma once
// Keypoints and descriptors of one image, in the image's own pixel coordinates.

#include <opencv2/core.hpp>

#include <vector>

namespace ffi::vision {

enum class DescriptorKind {
  Float,   // CV_32F rows, L2-normalised, compared by cosine similarity (XFeat: 64 values)
  Binary,  // CV_8U rows, bit strings compared by Hamming distance (ORB: 32 bytes)
};

struct ImageFeatures {
  cv::Size image_size;                 // size of the image the features came from
  std::vector<cv::Point2f> keypoints;  // pixels, origin at the top-left pixel's corner
  std::vector<float> scores;           // detector score per keypoint, higher is better
  cv::Mat descriptors;                 // one row per keypoint
  DescriptorKind kind = DescriptorKind::Float;

  std::size_t size() const { return keypoints.size(); }
  bool empty() const { return keypoints.empty(); }
};

}  // namespace ffi::vision
