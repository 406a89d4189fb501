#pragma once
// A time series of 2D poses, interpolated at any stamp (linear in x, y; shortest way in theta).

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "ffi/mapformat/map_records.hpp"
#include "ffi/messages/angles.hpp"

namespace ffi::toolkit {

class PoseTrack {
 public:
  void add(mapformat::Nanoseconds stamp, mapformat::Pose2D pose) { samples_.push_back({stamp, pose}); }
  void sort() {
    std::stable_sort(samples_.begin(), samples_.end(), [](const auto& a, const auto& b) { return a.stamp < b.stamp; });
  }
  bool empty() const { return samples_.empty(); }

  // Pose at `stamp`; clamps to the ends; nullopt when empty.
  std::optional<mapformat::Pose2D> at(mapformat::Nanoseconds stamp) const {
    if (samples_.empty()) return std::nullopt;
    const auto after = std::lower_bound(samples_.begin(), samples_.end(), stamp,
                                        [](const Sample& s, mapformat::Nanoseconds t) { return s.stamp < t; });
    if (after == samples_.begin()) return after->pose;
    if (after == samples_.end()) return samples_.back().pose;
    const Sample& a = *(after - 1);
    const Sample& b = *after;
    const double u = static_cast<double>(stamp - a.stamp) / static_cast<double>(std::max<mapformat::Nanoseconds>(b.stamp - a.stamp, 1));
    const double dtheta = msg::wrapAngle(b.pose.theta - a.pose.theta);
    return mapformat::Pose2D{a.pose.x + u * (b.pose.x - a.pose.x), a.pose.y + u * (b.pose.y - a.pose.y),
                             msg::wrapAngle(a.pose.theta + u * dtheta)};
  }

 private:
  struct Sample {
    mapformat::Nanoseconds stamp;
    mapformat::Pose2D pose;
  };
  std::vector<Sample> samples_;
};

}  // namespace ffi::toolkit
