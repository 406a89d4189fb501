#include "ffi/sim/lidar_simulator.hpp"

#include <cmath>
#include <limits>

namespace ffi::sim {

msg::LaserScan LidarSimulator::scan(const Scene& scene, const LidarPose& pose, std::mt19937& rng) const {
  msg::LaserScan out;
  const bool full_circle = spec_.fov >= 2.0 * M_PI - 1e-9;
  out.angle_min = -spec_.fov / 2.0;
  out.angle_increment = spec_.beams > 1 ? spec_.fov / (full_circle ? spec_.beams : spec_.beams - 1) : 0.0;
  out.range_min = spec_.range_min;
  out.range_max = spec_.range_max;
  out.ranges.resize(static_cast<std::size_t>(spec_.beams));
  std::normal_distribution<double> noise(0.0, spec_.noise_sigma);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  // The sensor inside a person or a pillar (the simulator's people walk through the robot): every beam
  // is covered at zero range, "too close to measure", never the open space a ray from inside a circle
  // would report (found by the soak: the robot saw free all round while a person stood over its LiDAR).
  const bool covered = scene.insideSolid({pose.x, pose.y}, pose.z);
  for (int i = 0; i < spec_.beams; ++i) {
    if (covered) {
      out.ranges[static_cast<std::size_t>(i)] = -std::numeric_limits<float>::infinity();
      continue;
    }
    const double a = pose.yaw + out.angle_min + i * out.angle_increment;
    const auto hit = scene.castNearest({pose.x, pose.y}, {std::cos(a), std::sin(a)}, pose.z);
    // REP-117: +inf is "no return within range" (free along the beam), NaN a failed measurement.
    float r = std::numeric_limits<float>::infinity();
    if (hit) {
      const double range = hit->t + (spec_.noise_sigma > 0.0 ? noise(rng) : 0.0);
      if (range < spec_.range_min) {
        r = -std::numeric_limits<float>::infinity();  // too close to measure
      } else if (range <= spec_.range_max) {
        r = static_cast<float>(range);
      }
    }
    if (spec_.dropout > 0.0 && uniform(rng) < spec_.dropout) r = std::nanf("");
    out.ranges[static_cast<std::size_t>(i)] = r;
  }
  return out;
}

}  // namespace ffi::sim
