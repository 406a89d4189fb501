#pragma once
// Fitting an image of any size into a fixed network input, and mapping points between the two.

#include <opencv2/core.hpp>

#include <vector>

namespace ffi::vision {

enum class FitMode {
  Letterbox,  // keep the aspect ratio, scale to fit, centre, pad with the image's mean grey
  Stretch,    // scale x and y independently to fill the input (distorts the aspect ratio)
  Tiles,      // keep the aspect ratio and, for images wider than the input, cover them with overlapping
              // input-sized tiles at up to full resolution (one network run per tile)
};

struct ImageFit {
  cv::Size image_size;
  cv::Size input_size;
  double scale_x = 1.0, scale_y = 1.0;  // input pixels per image pixel
  cv::Point2d offset;                   // where the image's origin lands in the input
  cv::Rect content;                     // the part of the input covered by the image
  // Tiles: the band of image x coordinates this tile owns (keypoints elsewhere belong to a neighbour).
  float own_x_min = -1e30f, own_x_max = 1e30f;

  cv::Point2f toInput(cv::Point2f p) const {
    return {static_cast<float>(p.x * scale_x + offset.x), static_cast<float>(p.y * scale_y + offset.y)};
  }
  cv::Point2f toImage(cv::Point2f p) const {
    return {static_cast<float>((p.x - offset.x) / scale_x), static_cast<float>((p.y - offset.y) / scale_y)};
  }
};

ImageFit computeFit(cv::Size image_size, cv::Size input_size, FitMode mode);
// Tiles mode: one fit per tile (a single letterbox fit when the image is not wider than the input).
std::vector<ImageFit> computeTiles(cv::Size image_size, cv::Size input_size);
// Resizes (area interpolation when shrinking) an 8-bit grey image, places it (or, for a tile, its part)
// in the input and fills the rest with the image's mean grey.
cv::Mat applyFit(const cv::Mat& grey, const ImageFit& fit);

}  // namespace ffi::vision
