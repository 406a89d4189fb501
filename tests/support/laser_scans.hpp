#pragma once
// Hand-made 2D LiDAR scans for the repeat tests: 360 beams, one per degree from -180 degrees.

#include <cmath>
#include <limits>

#include "ffi/mapformat/session_records.hpp"

namespace ffi::test {

// `range(angle)` per beam (radians, robot frame); +inf is "nothing within range" (REP-117).
template <class F>
mapformat::LaserScan makeScan(F range) {
  mapformat::LaserScan s;
  s.angle_min = -M_PI;
  s.angle_increment = M_PI / 180.0;
  s.range_min = 0.05;
  s.range_max = 20.0;
  for (int i = 0; i < 360; ++i) s.ranges.push_back(static_cast<float>(range(s.angle_min + i * s.angle_increment)));
  return s;
}

inline mapformat::LaserScan openScan() { return makeScan([](double) { return std::numeric_limits<double>::infinity(); }); }

}  // namespace ffi::test
