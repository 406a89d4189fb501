#pragma once
// What the repeat components need of a route's keyframes: how many there are, where each was taught
// (its odometry pose, in its segment's frame) and its features. RouteKeyframes reads them from a map
// file; tests give keyframes from memory.

#include <cstddef>
#include <cstdint>
#include <memory>

#include "ffi/vision/image_features.hpp"

namespace ffi::repeat {

struct TaughtPose {
  std::int64_t segment_id = 0;           // poses of different segments are in different odometry frames
  double x = 0.0, y = 0.0, theta = 0.0;  // m, m, rad (odometry at teach time)
  std::int64_t stamp_ns = 0;             // capture time at teach time (0: unknown)
};

class KeyframeSource {
 public:
  virtual ~KeyframeSource() = default;
  virtual std::size_t size() const = 0;
  virtual TaughtPose taughtPose(std::size_t i) const = 0;
  // May load on demand; the caller shares ownership, so the features outlive any cache eviction (and
  // may be read from other threads). Throws on a damaged keyframe.
  virtual std::shared_ptr<const vision::ImageFeatures> features(std::size_t i) = 0;
};

}  // namespace ffi::repeat
