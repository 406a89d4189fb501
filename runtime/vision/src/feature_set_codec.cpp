#include "ffi/vision/feature_set_codec.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "ffi/vision/vision_error.hpp"

namespace ffi::vision {

using mapformat::DescriptorEncoding;

namespace {

// Int8: each row scaled so that its largest |value| becomes 127, rounded; read back as the unit vector
// along the stored bytes. Matching compares directions (cosine), so the per-row scale need not be stored,
// and a row uses the whole int8 range (a fixed round(127 x) leaves 64-value unit vectors, whose values
// rarely pass 0.5, a third of it: 1.3 points of Michigan accuracy, docs/vision.md).
cv::Mat quantiseInt8(const cv::Mat& descriptors) {
  cv::Mat values;
  descriptors.convertTo(values, CV_32F);
  cv::Mat rows(values.rows, values.cols, CV_8S);
  for (int r = 0; r < values.rows; ++r) {
    double lowest = 0, highest = 0;
    cv::minMaxLoc(values.row(r), &lowest, &highest);
    if (!cv::checkRange(values.row(r)) || !std::isfinite(lowest) || !std::isfinite(highest)) {
      throw VisionError("descriptor " + std::to_string(r) + " has a non-finite value: it cannot be stored as int8");
    }
    const double largest = std::max(std::abs(lowest), std::abs(highest));
    values.row(r).convertTo(rows.row(r), CV_8S, largest > 0 ? 127.0 / largest : 0.0);  // rounds to nearest
  }
  return rows;
}

cv::Mat unitRows(const cv::Mat& stored) {
  cv::Mat rows;
  stored.convertTo(rows, CV_32F);
  for (int r = 0; r < rows.rows; ++r) {
    const double norm = cv::norm(rows.row(r));
    if (norm > 0) rows.row(r) /= norm;
  }
  return rows;
}

}  // namespace

mapformat::FeatureSet toFeatureSet(const ImageFeatures& f, DescriptorEncoding float_encoding) {
  mapformat::FeatureSet out;
  out.keypoints.reserve(f.size());
  for (const auto& p : f.keypoints) out.keypoints.push_back({p.x, p.y});
  out.scores = f.scores;
  out.scores.resize(f.size(), 0.f);
  cv::Mat rows;
  if (f.kind == DescriptorKind::Binary) {
    out.encoding = DescriptorEncoding::Binary;
    rows = f.descriptors;
  } else if (float_encoding == DescriptorEncoding::Int8) {
    out.encoding = DescriptorEncoding::Int8;
    rows = quantiseInt8(f.descriptors);
  } else {
    out.encoding = float_encoding == DescriptorEncoding::Float32 ? DescriptorEncoding::Float32 : DescriptorEncoding::Float16;
    f.descriptors.convertTo(rows, out.encoding == DescriptorEncoding::Float32 ? CV_32F : CV_16F);
  }
  out.descriptor_dim = f.descriptors.cols;
  if (!rows.isContinuous()) rows = rows.clone();
  const std::size_t bytes = rows.total() * rows.elemSize();
  out.descriptors.resize(bytes);
  if (bytes) std::memcpy(out.descriptors.data(), rows.data, bytes);
  return out;
}

ImageFeatures fromFeatureSet(const mapformat::FeatureSet& set, cv::Size image_size) {
  ImageFeatures f;
  f.image_size = image_size;
  const int n = static_cast<int>(set.keypoints.size());
  f.keypoints.reserve(set.keypoints.size());
  for (const auto& k : set.keypoints) f.keypoints.emplace_back(k.x, k.y);
  f.scores = set.scores;
  const int dim = set.descriptor_dim;
  if (dim <= 0 && n > 0) throw VisionError("stored features have descriptor dimension " + std::to_string(dim));
  cv::Mat stored;
  switch (set.encoding) {
    case DescriptorEncoding::Binary: stored = cv::Mat(n, dim, CV_8U); break;
    case DescriptorEncoding::Float16: stored = cv::Mat(n, dim, CV_16F); break;
    case DescriptorEncoding::Int8: stored = cv::Mat(n, dim, CV_8S); break;
    case DescriptorEncoding::Float32: stored = cv::Mat(n, dim, CV_32F); break;
  }
  if (set.descriptors.size() != stored.total() * stored.elemSize()) {
    throw VisionError("stored descriptors have " + std::to_string(set.descriptors.size()) + " bytes, expected " +
                      std::to_string(stored.total() * stored.elemSize()));
  }
  if (!set.descriptors.empty()) std::memcpy(stored.data, set.descriptors.data(), set.descriptors.size());
  if (set.encoding == DescriptorEncoding::Binary) {
    f.kind = DescriptorKind::Binary;
    f.descriptors = stored;
  } else {
    f.kind = DescriptorKind::Float;
    if (set.encoding == DescriptorEncoding::Int8) {
      f.descriptors = unitRows(stored);
    } else {
      stored.convertTo(f.descriptors, CV_32F);
    }
  }
  return f;
}

}  // namespace ffi::vision
