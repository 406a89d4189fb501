#pragma once
// 2D LiDAR by ray casting the same surfaces at the sensor's height: range noise and dropouts (NaN).

#include <random>

#include "ffi/messages/laser_scan.hpp"
#include "ffi/sim/scene.hpp"

namespace ffi::sim {

struct LidarPose {
  double x = 0.0, y = 0.0, z = 0.3, yaw = 0.0;
};

class LidarSimulator {
 public:
  explicit LidarSimulator(const LidarSpec& spec) : spec_(spec) {}
  // Beam i points at angle_min + i * increment in the sensor frame; ranges in metres, NaN = no return.
  msg::LaserScan scan(const Scene& scene, const LidarPose& pose, std::mt19937& rng) const;

 private:
  LidarSpec spec_;
};

}  // namespace ffi::sim
