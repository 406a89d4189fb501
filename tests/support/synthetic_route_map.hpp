#pragma once
// A one-segment map file whose keyframes are the given images (features from `extractor`), for the
// keyframe tracker's tests. Keyframe i's taught odometry is i x `step` (x m, y m, theta rad): 0.2 m
// straight ahead by default.

#include <opencv2/core.hpp>

#include <filesystem>
#include <vector>

#include "ffi/mapformat/map_store.hpp"
#include "ffi/vision/feature_extractor.hpp"
#include "ffi/vision/feature_set_codec.hpp"
#include "fixtures.hpp"

namespace ffi::test {

inline void writeRouteMap(const std::filesystem::path& file, const std::vector<cv::Mat>& images, vision::FeatureExtractor& extractor,
                          cv::Vec3d step = {0.2, 0.0, 0.0}) {
  auto map = mapformat::MapStore::create(file, sampleMapInfo());
  const auto seg = map.addSegment({0, "s", "", ""});
  for (std::size_t i = 0; i < images.size(); ++i) {
    mapformat::Keyframe kf;
    kf.header.segment_id = seg;
    kf.header.seq = static_cast<int>(i);
    kf.header.image_width = 640;
    kf.header.image_height = 480;
    const double n = static_cast<double>(i);
    kf.header.odom = {step[0] * n, step[1] * n, step[2] * n};
    kf.features = vision::toFeatureSet(extractor.detectAndCompute(images[i]));
    map.addKeyframe(kf);
  }
}

}  // namespace ffi::test
