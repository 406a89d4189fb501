#pragma once
// A one-segment map file whose keyframes are the given images (features from `extractor`), for the
// keyframe tracker's tests, with the taught odometry of each keyframe given, or i x `step` (x m, y m,
// theta rad): 0.2 m straight ahead by default.

#include <opencv2/core.hpp>

#include <filesystem>
#include <vector>

#include "ffi/mapformat/map_store.hpp"
#include "ffi/vision/feature_extractor.hpp"
#include "ffi/vision/feature_set_codec.hpp"
#include "fixtures.hpp"

namespace ffi::test {

// Keyframe i's taught odometry is poses[i] (x m, y m, theta rad); as many poses as images.
inline void writeRouteMapAt(const std::filesystem::path& file, const std::vector<cv::Mat>& images, vision::FeatureExtractor& extractor,
                            const std::vector<cv::Vec3d>& poses) {
  auto map = mapformat::MapStore::create(file, sampleMapInfo());
  const auto seg = map.addSegment({0, "s", "", ""});
  for (std::size_t i = 0; i < images.size() && i < poses.size(); ++i) {
    mapformat::Keyframe kf;
    kf.header.segment_id = seg;
    kf.header.seq = static_cast<int>(i);
    kf.header.image_width = 640;
    kf.header.image_height = 480;
    kf.header.odom = {poses[i][0], poses[i][1], poses[i][2]};
    kf.features = vision::toFeatureSet(extractor.detectAndCompute(images[i]));
    map.addKeyframe(kf);
  }
}

inline void writeRouteMap(const std::filesystem::path& file, const std::vector<cv::Mat>& images, vision::FeatureExtractor& extractor,
                          cv::Vec3d step = {0.2, 0.0, 0.0}) {
  std::vector<cv::Vec3d> poses;
  for (std::size_t i = 0; i < images.size(); ++i) poses.push_back(step * static_cast<double>(i));
  writeRouteMapAt(file, images, extractor, poses);
}

}  // namespace ffi::test
