#pragma once
// XFeat post-processing (../shared/models/README.md, "sparse mode" of the reference detectAndCompute),
// as a pure function of the three network outputs, so it can be tested and timed without the network.

#include <opencv2/core.hpp>

#include <vector>

namespace ffi::vision {

struct XFeatDecodeConfig {
  int top_k = 1000;                   // keypoints kept, best scores first
  float detection_threshold = 0.05f;  // minimum keypoint probability S(p) after the softmax
  int nms_size = 5;                   // side of the non-maximum-suppression window (pixels)
  cv::Rect valid_region;              // keypoints must lie inside (input pixels); empty = whole input
};

struct XFeatKeypoints {
  std::vector<cv::Point2f> points;  // input pixels
  std::vector<float> scores;        // S(p) * H(p)
  cv::Mat descriptors;              // N x 64 CV_32F, L2-normalised rows
};

// feats: [1, 64, H/8, W/8]; keypoint_logits: [1, 65, H/8, W/8]; heatmap: [1, 1, H/8, W/8] (CV_32F blobs
// as cv::dnn returns them). `input_size` is the network input (W x H).
XFeatKeypoints decodeXFeat(const cv::Mat& feats, const cv::Mat& keypoint_logits, const cv::Mat& heatmap,
                           cv::Size input_size, const XFeatDecodeConfig& config);

}  // namespace ffi::vision
