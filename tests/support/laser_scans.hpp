#pragma once
// Hand-made 2D LiDAR scans for the repeat tests: 360 beams, one per degree from -180 degrees.

#include <cmath>
#include <limits>

#include "ffi/messages/laser_scan.hpp"

namespace ffi::test {

// `range(angle)` per beam (radians, robot frame); +inf is "nothing within range" (REP-117).
template <class F>
msg::LaserScan makeScan(F range) {
  msg::LaserScan s;
  s.angle_min = -M_PI;
  s.angle_increment = M_PI / 180.0;
  s.range_min = 0.05;
  s.range_max = 20.0;
  for (int i = 0; i < 360; ++i) s.ranges.push_back(static_cast<float>(range(s.angle_min + i * s.angle_increment)));
  return s;
}

inline msg::LaserScan openScan() { return makeScan([](double) { return std::numeric_limits<double>::infinity(); }); }

}  // namespace ffi::test
