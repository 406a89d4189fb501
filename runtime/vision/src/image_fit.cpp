#include "ffi/vision/image_fit.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace ffi::vision {

ImageFit computeFit(cv::Size image_size, cv::Size input_size, FitMode mode) {
  if (mode == FitMode::Tiles) return computeTiles(image_size, input_size).front();
  ImageFit fit;
  fit.image_size = image_size;
  fit.input_size = input_size;
  if (image_size.area() <= 0) return fit;
  if (mode == FitMode::Stretch) {
    fit.scale_x = static_cast<double>(input_size.width) / image_size.width;
    fit.scale_y = static_cast<double>(input_size.height) / image_size.height;
    fit.content = cv::Rect(0, 0, input_size.width, input_size.height);
    return fit;
  }
  const double s = std::min(static_cast<double>(input_size.width) / image_size.width,
                            static_cast<double>(input_size.height) / image_size.height);
  const int w = std::clamp(static_cast<int>(std::lround(image_size.width * s)), 1, input_size.width);
  const int h = std::clamp(static_cast<int>(std::lround(image_size.height * s)), 1, input_size.height);
  fit.scale_x = static_cast<double>(w) / image_size.width;
  fit.scale_y = static_cast<double>(h) / image_size.height;
  fit.content = cv::Rect((input_size.width - w) / 2, (input_size.height - h) / 2, w, h);
  fit.offset = cv::Point2d(fit.content.x, fit.content.y);
  return fit;
}

std::vector<ImageFit> computeTiles(cv::Size image_size, cv::Size input_size) {
  const double s = image_size.height > 0 ? std::min(1.0, static_cast<double>(input_size.height) / image_size.height) : 1.0;
  const int scaled_w = static_cast<int>(std::lround(image_size.width * s));
  const int scaled_h = static_cast<int>(std::lround(image_size.height * s));
  if (scaled_w <= input_size.width || image_size.area() <= 0) return {computeFit(image_size, input_size, FitMode::Letterbox)};
  const int n = (scaled_w + input_size.width - 1) / input_size.width;
  const double step = static_cast<double>(scaled_w - input_size.width) / (n - 1);
  std::vector<ImageFit> tiles;
  for (int i = 0; i < n; ++i) {
    ImageFit fit;
    fit.image_size = image_size;
    fit.input_size = input_size;
    fit.scale_x = fit.scale_y = s;
    const int x0 = static_cast<int>(std::lround(i * step));
    const int y0 = (input_size.height - scaled_h) / 2;
    fit.offset = cv::Point2d(-x0, y0);
    fit.content = cv::Rect(0, y0, input_size.width, scaled_h);
    // Each tile owns the image columns closer to its centre than to a neighbour's.
    const double centre = (x0 + input_size.width / 2.0) / s;
    const double half_step = step / 2.0 / s;
    if (i > 0) fit.own_x_min = static_cast<float>(centre - half_step);
    if (i + 1 < n) fit.own_x_max = static_cast<float>(centre + half_step);
    tiles.push_back(fit);
  }
  return tiles;
}

cv::Mat applyFit(const cv::Mat& grey, const ImageFit& fit) {
  const cv::Scalar fill = cv::mean(grey);
  cv::Mat input(fit.input_size, CV_8UC1, fill);
  const cv::Size scaled_size(static_cast<int>(std::lround(grey.cols * fit.scale_x)),
                             static_cast<int>(std::lround(grey.rows * fit.scale_y)));
  cv::Mat scaled;
  if (scaled_size == grey.size()) {
    scaled = grey;
  } else {
    const bool shrinking = scaled_size.width < grey.cols || scaled_size.height < grey.rows;
    cv::resize(grey, scaled, scaled_size, 0, 0, shrinking ? cv::INTER_AREA : cv::INTER_LINEAR);
  }
  // The part of the scaled image that lands inside the input.
  const cv::Point origin(static_cast<int>(std::lround(fit.offset.x)), static_cast<int>(std::lround(fit.offset.y)));
  const cv::Rect in_input = cv::Rect(origin, scaled.size()) & cv::Rect(cv::Point(), fit.input_size);
  if (in_input.area() > 0) scaled(in_input - origin).copyTo(input(in_input));
  return input;
}

}  // namespace ffi::vision
