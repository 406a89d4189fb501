#include "ffi/vision/feature_extractor.hpp"

#include <opencv2/imgproc.hpp>

namespace ffi::vision {

cv::Mat toGrey8(const cv::Mat& image) {
  cv::Mat grey;
  switch (image.channels()) {
    case 1: grey = image; break;
    case 3: cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY); break;
    case 4: cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY); break;
    default: return {};
  }
  if (grey.depth() == CV_8U) return grey;
  cv::Mat scaled;
  const double scale = grey.depth() == CV_16U ? 1.0 / 257.0 : (grey.depth() == CV_32F || grey.depth() == CV_64F ? 255.0 : 1.0);
  grey.convertTo(scaled, CV_8U, scale);
  return scaled;
}

bool isFeaturelessImage(const cv::Mat& image) {
  if (image.empty() || image.cols < 16 || image.rows < 16) return true;
  const cv::Mat grey = toGrey8(image);
  if (grey.empty()) return true;
  cv::Scalar mean, stddev;
  cv::meanStdDev(grey, mean, stddev);
  return stddev[0] < 1.0;
}

}  // namespace ffi::vision
