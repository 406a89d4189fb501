#pragma once
// A route of taught poses only, for tests of the repeat components that read the taught odometry and
// never an image (asking for features throws).

#include <stdexcept>
#include <utility>
#include <vector>

#include "ffi/repeat/keyframe_source.hpp"

namespace ffi::test {

class PoseOnlyKeyframes final : public repeat::KeyframeSource {
 public:
  explicit PoseOnlyKeyframes(std::vector<repeat::TaughtPose> poses) : poses_(std::move(poses)) {}
  std::size_t size() const override { return poses_.size(); }
  repeat::TaughtPose taughtPose(std::size_t i) const override { return poses_.at(i); }
  std::shared_ptr<const vision::ImageFeatures> features(std::size_t) override { throw std::logic_error("no features in this test"); }

 private:
  std::vector<repeat::TaughtPose> poses_;
};

}  // namespace ffi::test
