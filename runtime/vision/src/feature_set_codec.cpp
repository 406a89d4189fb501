#include "ffi/vision/feature_set_codec.hpp"

#include <cstring>

#include "ffi/vision/vision_error.hpp"

namespace ffi::vision {

using mapformat::DescriptorEncoding;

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
    stored.convertTo(f.descriptors, CV_32F);
  }
  return f;
}

}  // namespace ffi::vision
