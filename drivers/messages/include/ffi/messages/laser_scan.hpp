#pragma once
// One 2D LiDAR sweep. Beam i points at angle_min + i * angle_increment (radians, robot frame, counter-
// clockwise from x). Non-finite ranges follow REP-117: +inf (or above range_max) is no return within
// range, NaN a failed measurement, -inf (or below range_min) too close to measure.

#include <vector>

#include "ffi/messages/time.hpp"

namespace ffi::msg {

struct LaserScan {
  Nanoseconds stamp_ns = 0;
  double angle_min = 0.0;        // rad
  double angle_increment = 0.0;  // rad
  double range_min = 0.0;        // m
  double range_max = 0.0;        // m
  std::vector<float> ranges;     // m
};

}  // namespace ffi::msg
